// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <mpar/sim_rig/rig.hpp>
#include <mpar_test/error_message.hpp>

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <stdexcept>
#include <string>
#include <vector>

#include <unistd.h>

namespace mpar::sim_rig::test {

inline std::string params_file(const std::string& name) { return std::string(MPAR_PARAMS_DIR) + "/" + name; }

inline std::string read_text(const std::string& file) {
  std::ifstream in(file);
  if (!in) throw std::runtime_error("cannot read " + file);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

/// A scratch directory unique to the running test, removed at destruction.
class TempDir {
 public:
  TempDir() {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    path_ = std::filesystem::temp_directory_path() / ("mpar_sim_rig_" + std::string(info->test_suite_name()) + "_" +
                                                      info->name() + "_" + std::to_string(::getpid()));
    std::filesystem::create_directories(path_);
  }
  ~TempDir() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  std::string write(const std::string& name, const std::string& text) const {
    const auto p = path_ / name;
    std::ofstream(p) << text;
    return p.string();
  }
  const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
};

/// Replaces the first occurrence of `from` (which must exist) with `to`.
inline std::string replaced(std::string text, const std::string& from, const std::string& to) {
  const auto pos = text.find(from);
  if (pos == std::string::npos) throw std::runtime_error("test fixture: '" + from + "' not in text");
  return text.replace(pos, from.size(), to);
}

using mpar_test::invalid_argument_message;

/// The shipped rig with image noise, blur and depth noise switched off.
inline RigDescription noise_free_rig() {
  RigDescription rig = load_rig(params_file("sim_rig.yaml"));
  rig.image_noise.blur_sigma_px = 0.0;
  rig.image_noise.gaussian_sigma = 0.0;
  rig.depth_noise = DepthNoise{};
  return rig;
}

/// Replaces the rig's trajectory by fixed poses (one per second) of `anchor`.
inline RigDescription with_fixed_poses(RigDescription rig, TrajectoryAnchor anchor,
                                       const std::vector<Eigen::Isometry3d>& T_world_anchor) {
  rig.trajectory.type = TrajectoryType::fixed;
  rig.trajectory.anchor = anchor;
  rig.trajectory.fixed.T_world_anchor = T_world_anchor;
  rig.trajectory.fixed.dwell_s = 1.0;
  return rig;
}

}  // namespace mpar::sim_rig::test
