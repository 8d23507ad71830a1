// SPDX-License-Identifier: Apache-2.0
// The sim_rig component in-process next to a listener: a live rate_hz change moves the period of
// camera/image_raw, restart-only settings (the scene, the renderer's) are refused.
#include <gtest/gtest.h>

#include <mpar_test/inbox.hpp>

#include <stdlib.h>

#include <chrono>
#include <cstdio>

#include <mpar/msgs/sensor_msgs/Image.hpp>
#include <mpar/runtime/component.hpp>
#include <mpar/runtime/executor.hpp>

using namespace mpar;
using namespace std::chrono_literals;

namespace {

// Relative parameter paths (params/...) resolve against the share directory: the source tree
// has the same layout. Set before any test (and any thread) runs.
const bool kShareDirSet = [] { return setenv("MPAR_SHARE_DIR", MPAR_SOURCE_DIR, 1) == 0; }();

double stamp_ns(const sensor_msgs::msg::Image& m) {
  return static_cast<double>(m.header().stamp().sec()) * 1e9 + static_cast<double>(m.header().stamp().nanosec());
}

// Mean period in ms between the stamps of images [first, last] (real time: stamped when stepped).
double mean_period_ms(const std::vector<std::shared_ptr<const sensor_msgs::msg::Image>>& images, std::size_t first,
                      std::size_t last) {
  return (stamp_ns(*images[last]) - stamp_ns(*images[first])) * 1e-6 / static_cast<double>(last - first);
}

TEST(SimRigNode, LiveRateChangesThePeriodAndRestartOnlySettingsAreRefused) {
  ASSERT_TRUE(kShareDirSet);
  rt::NodeOptions lo;
  lo.name = "listener";
  lo.namespace_ = "/sim_live_rate";
  auto listener = std::make_shared<rt::Node>(lo);
  mpar_test::Inbox<sensor_msgs::msg::Image> images;
  auto sub = listener->create_subscription<sensor_msgs::msg::Image>("camera/image_raw", rt::QoS().keep_last(100),
                                                                    [&](const auto& m) { images.push(m); });
  rt::load_component_library("mpar::sim_rig::SimRigComponent");
  rt::NodeOptions o;
  o.name = "sim_rig";
  o.namespace_ = "/sim_live_rate";
  o.parameter_overrides = {{"rate_hz", "5.0"}, {"publish_depth", "false"}, {"wait_for_subscribers", "1"}};
  auto sim = rt::make_component("mpar::sim_rig::SimRigComponent", o);
  rt::Executor executor(2);
  executor.add_node(listener);
  executor.add_node(sim);
  executor.start();

  constexpr std::size_t kBefore = 6;
  ASSERT_TRUE(images.wait_for(kBefore, 30s)) << images.size() << " images";
  // Restart-only: the scene and the renderer (its GL objects exist) stay as they were.
  EXPECT_FALSE(sim->try_set_parameter("scene_file", std::string("params/scene_corner.yaml")).successful);
  EXPECT_FALSE(sim->try_set_parameter("renderer.max_anisotropy", std::int64_t{1}).successful);
  EXPECT_EQ(sim->get_parameter<std::int64_t>("renderer.max_anisotropy"), 4);
  const auto r = sim->try_set_parameter("rate_hz", 12.5);
  ASSERT_TRUE(r.successful) << r.reason;
  const std::size_t changed_at = images.size();
  constexpr std::size_t kAfter = 10;
  ASSERT_TRUE(images.wait_for(changed_at + kAfter, 30s)) << images.size() << " images";
  executor.stop();
  const auto got = images.snapshot();
  // The first frame after the change may still be on the old timer; the next ones are not.
  const double before_ms = mean_period_ms(got, 1, kBefore - 1);
  const double after_ms = mean_period_ms(got, changed_at + 2, changed_at + kAfter - 1);
  std::printf("sim_rig period at 5 Hz: %.2f ms, after a live change to 12.5 Hz: %.2f ms\n", before_ms, after_ms);
  // Measured 199.76..201.21 / 79.47..80.62 ms over 3 runs (the timer keeps an absolute schedule;
  // a step that overruns it restarts it); 5 ms is ~4x the worst deviation, far from the other rate.
  EXPECT_NEAR(before_ms, 200.0, 5.0);
  EXPECT_NEAR(after_ms, 80.0, 5.0);
}

}  // namespace
