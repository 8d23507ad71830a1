// SPDX-License-Identifier: Apache-2.0
// Recorded-topic test: tests/data/planar_wall.mcap (simulated rig, ground truth included) is
// played in lock-step into the planar pipeline (detector, pose, projection) composed in this
// process, with the sim's /clock as recorded. Every frame's T_world_camera is checked against the
// recorded ground truth, every frame gets a lit projector frame, and a second run gives
// bit-identical poses.
#include "planar_replay_setup.hpp"

TEST(PlanarReplay, PosesMatchTheRecordedGroundTruthAndRerunsAreIdentical) {
  mpar_test::expect_planar_replay_matches_ground_truth(std::string(MPAR_TEST_DATA_DIR) + "/planar_wall.mcap");
}
