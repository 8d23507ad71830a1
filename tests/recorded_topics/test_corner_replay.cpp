// SPDX-License-Identifier: Apache-2.0
// Recorded-topic test: tests/data/corner.mcap (simulated corner rig with depth, ground truth
// included) is played in lock-step into the non-planar pipeline composed in this process:
// detector -> planar pose on the corner's tag (remapped to tag/pose/*) -> ICP tracker on the depth
// points -> rendered projection. Every frame's ICP camera and projector poses are checked against
// the recorded ground truth, every frame gets a lit projector frame, and a rerun is bit-identical.
#include "../support/replay.hpp"

namespace {

mpar_test::ReplaySetup corner_setup() {
  mpar_test::ReplaySetup s;
  s.bag = std::string(MPAR_TEST_DATA_DIR) + "/corner.mcap";
  // The parameters the bag was recorded with (bringup/record_sim_bag_corner.launch.yaml).
  s.params_file = std::string(MPAR_PARAMS_DIR) + "/record_sim_bag_corner.yaml";
  s.pipeline = {{"mpar::apriltag::AprilTagDetectorComponent", "apriltag_detector", {}, {}},
                {"mpar::planar_pose::PlanarPoseComponent",
                 "planar_pose",
                 {},
                 {{"pose/tracking", "tag/pose/tracking"}, {"pose/camera", "tag/pose/camera"}, {"tf", "tag/tf"}}},
                {"mpar::icp::IcpTrackerComponent", "icp_tracker", {}, {}},
                {"mpar::projection_render::ProjectionRenderComponent", "projection_render", {}, {}}};
  s.topics = {"camera/image_raw",      "camera/camera_info", "camera/depth/points",
              "projector/camera_info", "tf_static",          "/clock"};
  s.wait_for = {"camera/image_raw", "camera/camera_info", "camera/depth/points", "projector/camera_info", "tf_static"};
  // One ICP pose, hence one projector frame, per depth frame.
  s.trigger_topic = "camera/depth/points";
  return s;
}

}  // namespace

TEST(CornerReplay, IcpPosesMatchTheRecordedGroundTruthAndRerunsAreIdentical) {
  setenv("MPAR_SHARE_DIR", MPAR_SHARE_DIR, 1);
  const mpar_test::ReplaySetup setup = corner_setup();
  ASSERT_EQ(mpar_test::recorded_count(setup.bag, "/mpar/camera/depth/points"),
            mpar_test::recorded_count(setup.bag, "/mpar/camera/image_raw"))
      << "a depth frame per camera frame";
  const auto camera_truth = mpar_test::recorded_transforms(setup.bag, "/mpar/tf", "camera_optical_frame_gt");
  const auto projector_truth = mpar_test::recorded_transforms(setup.bag, "/mpar/tf", "projector_optical_frame_gt");
  const mpar_test::ReplayRun first = mpar_test::replay(setup);
  ASSERT_GE(first.frames, 4U);
  // The first frame is initialised from its own tag pose (the tracker waits for it), the others
  // are tracked from the previous pose with the constant-velocity prediction.
  ASSERT_EQ(first.poses.size(), first.frames) << "every recorded depth frame is tracked";
  for (const auto& [stamp, T] : first.poses) {
    EXPECT_TRUE(first.lit.count(stamp) && first.lit.at(stamp)) << "frame " << stamp << " was not projected";
  }
  const auto camera = mpar_test::compare_poses(first.poses, camera_truth);
  const auto projector = mpar_test::compare_poses(first.projector_poses, projector_truth);
  EXPECT_EQ(camera.compared, first.frames);
  EXPECT_EQ(projector.compared, first.frames);
  std::printf("replayed %zu depth frames: ICP camera pose error max %.2f mm / %.3f deg, projector %.2f mm / %.3f deg\n",
              first.frames, camera.worst_mm, camera.worst_deg, projector.worst_mm, projector.worst_deg);
  // Measured on this bag: see tests/data/README.md. The limits leave room for another
  // compiler's floating point, not for a different registration.
  EXPECT_LT(camera.worst_mm, 3.0);
  EXPECT_LT(camera.worst_deg, 0.2);
  EXPECT_LT(projector.worst_mm, 3.0);
  EXPECT_LT(projector.worst_deg, 0.2);

  mpar_test::expect_identical(first, mpar_test::replay(setup));
}
