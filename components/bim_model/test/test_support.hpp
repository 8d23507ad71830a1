// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <mpar/renderer/mesh.hpp>

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>

#include <Eigen/Core>

#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <optional>
#include <string>
#include <vector>

#include <unistd.h>

namespace mpar::bim::test {

/// A directory unique to the running test, removed afterwards.
class TempDir {
 public:
  TempDir() {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    path_ = std::filesystem::temp_directory_path() / ("mpar_bim_" + std::string(info->test_suite_name()) + "_" +
                                                      info->name() + "_" + std::to_string(::getpid()));
    std::filesystem::remove_all(path_);
    std::filesystem::create_directories(path_);
  }
  ~TempDir() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;

  std::string path(const std::string& name) const { return (path_ / name).string(); }
  std::string write(const std::string& name, const std::string& bytes) const {
    std::ofstream out(path_ / name, std::ios::binary);
    out << bytes;
    return path(name);
  }

 private:
  std::filesystem::path path_;
};

/// W×H texture whose texel (c, r) is BGR (10 + 40c, 20 + 100r, 200): every texel tells where it is.
inline cv::Mat coded_texture(int width, int height) {
  cv::Mat t(height, width, CV_8UC3);
  for (int r = 0; r < height; ++r) {
    for (int c = 0; c < width; ++c) t.at<cv::Vec3b>(r, c) = cv::Vec3b(10 + 40 * c, 20 + 100 * r, 200);
  }
  return t;
}

inline std::string png_bytes(const cv::Mat& bgr) {
  std::vector<unsigned char> buf;
  cv::imencode(".png", bgr, buf);
  return {buf.begin(), buf.end()};
}

inline std::string base64(const std::string& bytes) {
  static const char* k = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  std::size_t i = 0;
  for (; i + 2 < bytes.size(); i += 3) {
    const auto n = (std::uint32_t(std::uint8_t(bytes[i])) << 16) | (std::uint32_t(std::uint8_t(bytes[i + 1])) << 8) |
                   std::uint8_t(bytes[i + 2]);
    for (int s = 18; s >= 0; s -= 6) out += k[(n >> s) & 63];
  }
  if (i < bytes.size()) {
    std::uint32_t n = std::uint32_t(std::uint8_t(bytes[i])) << 16;
    if (i + 1 < bytes.size()) n |= std::uint32_t(std::uint8_t(bytes[i + 1])) << 8;
    out += k[(n >> 18) & 63];
    out += k[(n >> 12) & 63];
    out += i + 1 < bytes.size() ? k[(n >> 6) & 63] : '=';
    out += '=';
  }
  return out;
}

template <typename T>
void append_raw(std::string& buf, const T& v) {
  char b[sizeof(T)];
  std::memcpy(b, &v, sizeof(T));
  buf.append(b, sizeof(T));
}

/// Barycentric uv of a world point lying on one of the mesh's triangles (nullopt if on none).
inline std::optional<Eigen::Vector2f> uv_at(const render::Mesh& m, const Eigen::Vector3d& p, double tol = 1e-6) {
  for (std::size_t t = 0; t + 2 < m.indices.size(); t += 3) {
    const Eigen::Vector3d a = m.positions_m[m.indices[t]].cast<double>();
    const Eigen::Vector3d b = m.positions_m[m.indices[t + 1]].cast<double>();
    const Eigen::Vector3d c = m.positions_m[m.indices[t + 2]].cast<double>();
    const Eigen::Vector3d n = (b - a).cross(c - a);
    if (std::abs(n.normalized().dot(p - a)) > tol) continue;
    const double area = n.squaredNorm();
    const double wa = (c - b).cross(p - b).dot(n) / area;
    const double wb = (a - c).cross(p - c).dot(n) / area;
    const double wc = 1.0 - wa - wb;
    if (wa < -1e-9 || wb < -1e-9 || wc < -1e-9) continue;
    return (wa * m.uvs[m.indices[t]].cast<double>() + wb * m.uvs[m.indices[t + 1]].cast<double>() +
            wc * m.uvs[m.indices[t + 2]].cast<double>())
        .cast<float>();
  }
  return std::nullopt;
}

/// The texel a uv falls in (t = 0 is the top row).
inline cv::Vec3b texel_at(const cv::Mat& tex, const Eigen::Vector2f& uv) {
  const int c = std::min(tex.cols - 1, std::max(0, static_cast<int>(std::floor(uv.x() * tex.cols))));
  const int r = std::min(tex.rows - 1, std::max(0, static_cast<int>(std::floor(uv.y() * tex.rows))));
  return tex.at<cv::Vec3b>(r, c);
}

/// Expects `fn` to throw E whose message contains every one of `parts`.
template <typename E, typename F>
void expect_throw_with(F&& fn, const std::vector<std::string>& parts) {
  try {
    fn();
    ADD_FAILURE() << "expected an exception";
  } catch (const E& e) {
    const std::string what = e.what();
    for (const std::string& p : parts) EXPECT_NE(what.find(p), std::string::npos) << "'" << p << "' not in: " << what;
  } catch (const std::exception& e) {
    ADD_FAILURE() << "wrong exception type: " << e.what();
  }
}

}  // namespace mpar::bim::test
