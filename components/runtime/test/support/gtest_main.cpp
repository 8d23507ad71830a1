// SPDX-License-Identifier: Apache-2.0
// main() of every MPAR GoogleTest executable. ctest sets loopback-only discovery and a domain per
// test; a test binary started by hand gets loopback-only discovery too, so no test ever sends
// DDS traffic to another interface.
#include <cstdlib>

#include <gtest/gtest.h>

int main(int argc, char** argv) {
  setenv("ROS_AUTOMATIC_DISCOVERY_RANGE", "LOCALHOST", 0);
  setenv("ROS_LOCALHOST_ONLY", "1", 0);
  ::testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
