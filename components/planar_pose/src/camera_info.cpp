// SPDX-License-Identifier: Apache-2.0
#include "mpar/planar_pose/camera_info.hpp"

#include <cmath>
#include <sstream>
#include <stdexcept>

#include "mpar/planar_pose/yaml_reader.hpp"

namespace mpar::planar_pose {
namespace {

std::size_t expected_coefficients(const std::string& model) {
  if (model == "plumb_bob") return 5;
  if (model == "rational_polynomial") return 8;
  if (model == "equidistant") return 4;
  return 0;
}

bool all_finite(const Eigen::MatrixXd& m) { return m.allFinite(); }

}  // namespace

bool CameraInfo::has_distortion() const {
  for (double d : D) {
    if (d != 0.0) return true;
  }
  return false;
}

void CameraInfo::validate(const std::string& source) const {
  std::vector<std::string> errors;
  if (width_px <= 0) errors.push_back("image_width: must be > 0");
  if (height_px <= 0) errors.push_back("image_height: must be > 0");
  if (!all_finite(K)) {
    errors.push_back("camera_matrix: must be finite");
  } else {
    if (!(K(0, 0) > 0.0)) errors.push_back("camera_matrix: fx (data[0]) must be > 0");
    if (!(K(1, 1) > 0.0)) errors.push_back("camera_matrix: fy (data[4]) must be > 0");
    if (K(1, 0) != 0.0 || K(2, 0) != 0.0 || K(2, 1) != 0.0 || K(2, 2) != 1.0) {
      errors.push_back("camera_matrix: must be upper triangular with data[8] = 1");
    }
  }
  const std::size_t n = expected_coefficients(distortion_model);
  if (n == 0) {
    errors.push_back("distortion_model: '" + distortion_model +
                     "' is not plumb_bob, rational_polynomial or equidistant");
  } else if (!D.empty() && D.size() != n && !(distortion_model == "rational_polynomial" && D.size() == 5)) {
    errors.push_back("distortion_coefficients: " + distortion_model + " needs " + std::to_string(n) +
                     " coefficients, has " + std::to_string(D.size()));
  }
  for (double d : D) {
    if (!std::isfinite(d)) {
      errors.push_back("distortion_coefficients: must be finite");
      break;
    }
  }
  if (!all_finite(R)) errors.push_back("rectification_matrix: must be finite");
  if (!all_finite(P)) errors.push_back("projection_matrix: must be finite");
  if (errors.empty()) return;
  std::ostringstream out;
  out << source << ": ";
  for (std::size_t i = 0; i < errors.size(); ++i) out << (i ? "; " : "") << errors[i];
  throw std::invalid_argument(out.str());
}

namespace {

template <int Rows, int Cols>
bool read_matrix(detail::YamlReader& reader, const YAML::Node& root, const char* key,
                 Eigen::Matrix<double, Rows, Cols>& out, bool required) {
  if (!reader.has(root, key)) {
    if (required) reader.error(key, "required");
    return false;
  }
  const YAML::Node m = root[key];
  if (!reader.check_map(m, key, {"rows", "cols", "data"})) return false;
  const auto rows = reader.integer(m, key, "rows");
  const auto cols = reader.integer(m, key, "cols");
  const auto data = reader.numbers(m, key, "data", 0);
  if (!rows || !cols || !data) return false;
  if (*rows != Rows || *cols != Cols) {
    reader.error(std::string(key), "must be " + std::to_string(Rows) + "x" + std::to_string(Cols) + ", is " +
                                       std::to_string(*rows) + "x" + std::to_string(*cols));
    return false;
  }
  if (data->size() != static_cast<std::size_t>(Rows * Cols)) {
    reader.error(std::string(key) + ".data", "rows*cols = " + std::to_string(Rows * Cols) + " but data has " +
                                                 std::to_string(data->size()) + " elements");
    return false;
  }
  for (int r = 0; r < Rows; ++r)
    for (int c = 0; c < Cols; ++c) out(r, c) = (*data)[static_cast<std::size_t>(r * Cols + c)];
  return true;
}

}  // namespace

CameraInfo parse_camera_info(const std::string& yaml_text, const std::string& source) {
  const YAML::Node root = detail::load_yaml_text(yaml_text, source);
  detail::YamlReader reader(source);
  CameraInfo info;
  if (reader.check_map(root, "",
                       {"image_width", "image_height", "camera_name", "camera_matrix", "distortion_model",
                        "distortion_coefficients", "rectification_matrix", "projection_matrix"})) {
    if (auto v = reader.integer(root, "", "image_width")) info.width_px = *v;
    if (auto v = reader.integer(root, "", "image_height")) info.height_px = *v;
    if (auto v = reader.text(root, "", "camera_name", false)) info.camera_name = *v;
    read_matrix<3, 3>(reader, root, "camera_matrix", info.K, true);
    if (auto v = reader.text(root, "", "distortion_model", false)) info.distortion_model = *v;
    if (reader.has(root, "distortion_coefficients")) {
      const YAML::Node d = root["distortion_coefficients"];
      if (reader.check_map(d, "distortion_coefficients", {"rows", "cols", "data"})) {
        const auto rows = reader.integer(d, "distortion_coefficients", "rows");
        const auto cols = reader.integer(d, "distortion_coefficients", "cols");
        const auto data = reader.numbers(d, "distortion_coefficients", "data", 0);
        if (rows && cols && data) {
          if (static_cast<std::size_t>(*rows) * static_cast<std::size_t>(*cols) != data->size() || *rows < 0 ||
              *cols < 0) {
            reader.error("distortion_coefficients.data", "rows*cols = " + std::to_string(*rows * *cols) +
                                                             " but data has " + std::to_string(data->size()) +
                                                             " elements");
          } else {
            info.D = *data;
          }
        }
      }
    }
    read_matrix<3, 3>(reader, root, "rectification_matrix", info.R, false);
    info.P.leftCols<3>() = info.K;
    read_matrix<3, 4>(reader, root, "projection_matrix", info.P, false);
  }
  reader.finish();
  info.validate(source);
  return info;
}

CameraInfo load_camera_info(const std::string& path) { return parse_camera_info(detail::read_text_file(path), path); }

}  // namespace mpar::planar_pose
