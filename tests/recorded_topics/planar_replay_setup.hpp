// SPDX-License-Identifier: Apache-2.0
#pragma once
// The planar pipeline (detector, planar pose, projection) as the recorded-topic tests replay a
// planar-wall bag into it: tests/data/planar_wall.mcap, or the same recording rewritten by an
// independent MCAP writer (test_foreign_bag).
#include "../support/replay.hpp"

namespace mpar_test {

inline ReplaySetup planar_replay_setup(const std::string& bag) {
  ReplaySetup s;
  s.bag = bag;
  s.params_file = std::string(MPAR_PARAMS_DIR) + "/sim_planar.yaml";
  s.pipeline = {
      {"mpar::apriltag::AprilTagDetectorComponent", "apriltag_detector", {}, {}},
      // 0.2 s between frames of the sweep: steps up to 0.32 m.
      {"mpar::planar_pose::PlanarPoseComponent", "planar_pose", {{"max_jump_m", "0.5"}, {"max_jump_rad", "0.5"}}, {}},
      // The bag has a frame every 0.2 s of sim time (as params/record_sim_bag.yaml).
      {"mpar::projection_planar::ProjectionPlanarComponent", "projection_planar", {{"max_pose_age_s", "0.3"}}, {}}};
  s.topics = {"camera/image_raw", "camera/camera_info", "projector/camera_info", "tf_static", "/clock"};
  s.wait_for = {"camera/image_raw", "camera/camera_info", "projector/camera_info", "tf_static"};
  return s;
}

/// Replays `bag` twice into the planar pipeline: every frame tracked and projected, poses within
/// 2 mm / 0.1 deg of the recorded ground truth, the rerun bit-identical.
inline void expect_planar_replay_matches_ground_truth(const std::string& bag) {
  setenv("MPAR_SHARE_DIR", MPAR_SHARE_DIR, 1);
  const auto truth = recorded_transforms(bag, "/mpar/tf", "camera_optical_frame_gt");
  const ReplayRun first = replay(planar_replay_setup(bag));
  ASSERT_GE(first.frames, 8U);
  ASSERT_EQ(first.poses.size(), first.frames) << "every recorded frame is tracked";
  for (const auto& [stamp, T] : first.poses) {
    EXPECT_TRUE(first.lit.count(stamp) && first.lit.at(stamp)) << "frame " << stamp << " was not projected";
  }
  const PoseErrors e = compare_poses(first.poses, truth);
  // The recorder closes the bag at its last camera frame; that frame's tf may come after.
  EXPECT_GE(e.compared, first.frames - 1);
  std::printf("replayed %zu frames of %s: camera position error max %.2f mm, rotation max %.3f deg\n", first.frames,
              bag.c_str(), e.worst_mm, e.worst_deg);
  // The refined tag pose at 0.9-1.4 m with camera noise on measured 0.57 mm / 0.035 deg at worst.
  EXPECT_LT(e.worst_mm, 2.0);
  EXPECT_LT(e.worst_deg, 0.1);
  expect_identical(first, replay(planar_replay_setup(bag)));
}

}  // namespace mpar_test
