// SPDX-License-Identifier: Apache-2.0
// The sim_rig component in-process next to a listener: a live rate_hz change moves the period of
// camera/image_raw, restart-only settings (the scene, the renderer's) are refused.
#include <gtest/gtest.h>

#include <mpar_test/inbox.hpp>

#include <stdlib.h>

#include <algorithm>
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

// Median interval in ms between the stamps of consecutive images in [first, last]. Real time
// stamps a frame after rendering it, so a slow render (the first frames compile shaders) moves one
// stamp: the median ignores it where a mean over a few frames would not.
double median_period_ms(const std::vector<std::shared_ptr<const sensor_msgs::msg::Image>>& images, std::size_t first,
                        std::size_t last) {
  std::vector<double> dt;
  for (std::size_t i = first; i < last; ++i) dt.push_back((stamp_ns(*images[i + 1]) - stamp_ns(*images[i])) * 1e-6);
  std::nth_element(dt.begin(), dt.begin() + static_cast<std::ptrdiff_t>(dt.size() / 2), dt.end());
  return dt[dt.size() / 2];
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

  constexpr std::size_t kBefore = 9;
  ASSERT_TRUE(images.wait_for(kBefore, 30s)) << images.size() << " images";
  // Restart-only: the scene and the renderer (its GL objects exist) stay as they were.
  EXPECT_FALSE(sim->try_set_parameter("scene_file", std::string("params/scene_corner.yaml")).successful);
  EXPECT_FALSE(sim->try_set_parameter("renderer.max_anisotropy", std::int64_t{1}).successful);
  EXPECT_EQ(sim->get_parameter<std::int64_t>("renderer.max_anisotropy"), 4);
  const auto r = sim->try_set_parameter("rate_hz", 12.5);
  ASSERT_TRUE(r.successful) << r.reason;
  const std::size_t changed_at = images.size();
  constexpr std::size_t kAfter = 13;
  ASSERT_TRUE(images.wait_for(changed_at + kAfter, 30s)) << images.size() << " images";
  executor.stop();
  const auto got = images.snapshot();
  // The first frame after the change may still be on the old timer; the next ones are not.
  const double before_ms = median_period_ms(got, 2, kBefore - 1);
  const double after_ms = median_period_ms(got, changed_at + 2, changed_at + kAfter - 1);
  std::printf("sim_rig period at 5 Hz: %.2f ms, after a live change to 12.5 Hz: %.2f ms\n", before_ms, after_ms);
  // Median intervals measured 199.9..203.7 / 79.4..80.4 ms over 3 runs at load 2.2, and 215 ms once
  // at load ~4 (the timer keeps an absolute schedule, but a frame's stamp follows its render time,
  // which load stretches); 30 ms is 2x the worst deviation seen and still far from the other rate.
  EXPECT_NEAR(before_ms, 200.0, 30.0);
  EXPECT_NEAR(after_ms, 80.0, 30.0);
}

}  // namespace
