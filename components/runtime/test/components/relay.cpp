// SPDX-License-Identifier: Apache-2.0
// Test component: relays `chatter` to `relayed` with x := gain * x + offset.
#include <mpar/msgs/geometry_msgs/PoseStamped.hpp>
#include <mpar/runtime/component.hpp>

namespace mpar::rt_test {

class Relay : public rt::Node {
 public:
  explicit Relay(const rt::NodeOptions& options) : rt::Node(options) {
    gain_ = declare_parameter<double>("gain", 2.0);
    offset_ = declare_parameter<double>("offset", 0.5);
    pub_ = create_publisher<geometry_msgs::msg::PoseStamped>("relayed", rt::QoS::transient_local().keep_last(100));
    sub_ = create_subscription<geometry_msgs::msg::PoseStamped>(
        "chatter", rt::QoS::transient_local().keep_last(100),
        [this](const std::shared_ptr<const geometry_msgs::msg::PoseStamped>& in) {
          auto out = std::make_unique<geometry_msgs::msg::PoseStamped>(*in);
          out->pose().position().x(gain_ * in->pose().position().x() + offset_);
          pub_->publish(std::move(out));
        });
  }

 private:
  double gain_ = 1.0;
  double offset_ = 0.0;
  std::shared_ptr<rt::Publisher<geometry_msgs::msg::PoseStamped>> pub_;
  std::shared_ptr<rt::Subscription<geometry_msgs::msg::PoseStamped>> sub_;
};

}  // namespace mpar::rt_test

MPAR_REGISTER_COMPONENT(mpar::rt_test::Relay)
