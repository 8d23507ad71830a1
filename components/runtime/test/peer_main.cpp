// SPDX-License-Identifier: Apache-2.0
// Test peer process: echoes every Image it receives on `image` as a Header on `echo`.
#include <cstdio>

#include <mpar/msgs/sensor_msgs/Image.hpp>
#include <mpar/msgs/std_msgs/Header.hpp>
#include <mpar/runtime/executor.hpp>

int main(int argc, char** argv) {
  mpar::rt::install_signal_handlers();
  auto options = mpar::rt::NodeOptions::from_arguments(argc, argv, "peer");
  auto node = std::make_shared<mpar::rt::Node>(options);
  auto echo = node->create_publisher<std_msgs::msg::Header>("echo", mpar::rt::QoS().keep_last(100));
  // Discovery is not symmetric in time: the test may see this writer before this writer sees the
  // test's reader, and an echo written in between would reach nobody. Subscribe to the images
  // only once the echo has its reader, so a test that sees our image reader can count on echoes.
  if (!echo->wait_for_subscriptions(1, std::chrono::seconds(30))) {
    std::fprintf(stderr, "peer: nobody subscribed to echo within 30 s\n");
    return 1;
  }
  auto sub = node->create_subscription<sensor_msgs::msg::Image>(
      "image", mpar::rt::QoS().keep_last(100),
      [&](const std::shared_ptr<const sensor_msgs::msg::Image>& m) { echo->publish(m->header()); });
  mpar::rt::Executor executor(1);
  executor.add_node(node);
  std::fprintf(stdout, "peer ready\n");
  std::fflush(stdout);
  executor.spin();
  return 0;
}
