// SPDX-License-Identifier: Apache-2.0
#pragma once
// Publishers and subscriptions of serialized messages for any ROS 2 type, known at run time by
// name: what a recorder and a player need. They live on the context's serialized participant.

#include <functional>
#include <memory>
#include <string>

#include "mpar/runtime/publisher.hpp"
#include "mpar/runtime/serialized_message.hpp"
#include "mpar/runtime/subscription.hpp"

namespace mpar::rt {

class SerializedPublisher : public PublisherBase {
 public:
  /// Throws std::invalid_argument if `ros_type` is not "pkg/msg/Type".
  SerializedPublisher(std::shared_ptr<Context> context, std::string topic, const std::string& ros_type, const QoS& qos);

  /// The bytes must be a CDR encapsulation header and body of `ros_type()`; they are not checked.
  void publish(std::shared_ptr<const SerializedMessage> msg) { publish_erased(msg, msg.get()); }
};

class SerializedSubscription : public SubscriptionBase {
 public:
  using Callback = std::function<void(const std::shared_ptr<const SerializedMessage>&)>;

  SerializedSubscription(std::shared_ptr<Context> context, std::string topic, const std::string& ros_type,
                         const QoS& qos, Callback callback, Logger logger);
  ~SerializedSubscription() override { stop(); }

 protected:
  std::shared_ptr<void> take_one(eprosima::fastdds::dds::DataReader* reader,
                                 eprosima::fastdds::dds::SampleInfo& info) override;
  void invoke(const std::shared_ptr<const void>& msg) override {
    callback_(std::static_pointer_cast<const SerializedMessage>(msg));
  }

 private:
  Callback callback_;
};

}  // namespace mpar::rt
