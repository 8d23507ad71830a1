// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <atomic>
#include <chrono>
#include <deque>
#include <memory>
#include <mutex>
#include <set>
#include <string>

#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/DataWriterListener.hpp>

#include "mpar/runtime/context.hpp"
#include "mpar/runtime/discard.hpp"
#include "mpar/runtime/qos.hpp"
#include "mpar/runtime/type_support.hpp"

namespace mpar::rt {

/// The type-independent part of a publisher: the DDS writer, the set of remote readers and the
/// intra-process registration.
class PublisherBase : public IntraProcessSource, private eprosima::fastdds::dds::DataWriterListener {
 public:
  /// Serialized publishers (`endpoints` kSerialized) write to DDS only: their messages are
  /// SerializedMessage objects that local typed subscriptions could not take.
  PublisherBase(std::shared_ptr<Context> context, std::string topic, std::string ros_type,
                eprosima::fastdds::dds::TypeSupport type, const QoS& qos, Endpoints endpoints = Endpoints::kTyped);
  ~PublisherBase() override;
  PublisherBase(const PublisherBase&) = delete;
  PublisherBase& operator=(const PublisherBase&) = delete;

  /// Resolved ROS topic name ("/robot1/camera/image_raw").
  const std::string& topic() const { return topic_; }
  const std::string& ros_type() const override { return ros_type_; }
  const QoS& qos() const override { return qos_; }
  /// Subscriptions in other processes (matched DDS readers) plus local ones.
  std::size_t remote_subscription_count() const;
  std::size_t local_subscription_count() const;
  std::size_t subscription_count() const { return remote_subscription_count() + local_subscription_count(); }
  /// Every reader of this process that this writer matched has matched it back.
  bool readers_in_process_matched() const;
  /// Waits until at least `n` subscriptions (local + remote) are matched and every matched
  /// reader of this process has matched this writer back.
  bool wait_for_subscriptions(std::size_t n, std::chrono::milliseconds timeout) const;
  std::uint64_t published_count() const { return published_.load(); }
  /// Waits until every matched remote reader has acknowledged what was written (reliable
  /// topics); false on timeout. A process about to exit calls it so in-flight samples arrive.
  bool wait_for_acknowledgments(std::chrono::milliseconds timeout) const;

  std::vector<std::shared_ptr<const void>> latched() const override;

 protected:
  /// Delivers to local subscriptions and, when someone outside this process listens (or the
  /// topic is transient local), writes to DDS.
  void publish_erased(const std::shared_ptr<const void>& msg, const void* raw);

 private:
  static std::size_t count_subscriptions(const std::set<eprosima::fastrtps::rtps::InstanceHandle_t>& readers);
  void on_publication_matched(eprosima::fastdds::dds::DataWriter* writer,
                              const eprosima::fastdds::dds::PublicationMatchedStatus& info) override;

  std::shared_ptr<Context> context_;
  std::string topic_;
  std::string ros_type_;
  QoS qos_;
  Endpoints endpoints_;
  eprosima::fastdds::dds::DataWriter* writer_ = nullptr;
  std::mutex listener_mutex_;  // held by DDS callbacks; the destructor closes the gate under it
  bool listening_ = true;
  mutable std::mutex mutex_;
  mutable std::condition_variable matched_cv_;
  std::set<eprosima::fastrtps::rtps::InstanceHandle_t> remote_readers_;
  std::atomic<std::size_t> remote_count_{0};          // matched remote readers: write to DDS when > 0
  std::atomic<std::size_t> remote_subscriptions_{0};  // the subscriptions behind them (companions folded)
  std::deque<std::shared_ptr<const void>> latched_;
  std::atomic<std::uint64_t> published_{0};
};

/// Typed publisher. Messages are shared and immutable once published: local subscribers get
/// the same object, remote ones get it over DDS.
template <class T>
class Publisher : public PublisherBase {
 public:
  Publisher(std::shared_ptr<Context> context, std::string topic, const QoS& qos)
      : PublisherBase(
            std::move(context), std::move(topic), TypeSupport<T>::ros_name(),
            eprosima::fastdds::dds::TypeSupport(new DiscardablePubSubType<typename TypeSupport<T>::PubSubType>()),
            qos) {}

  void publish(std::shared_ptr<const T> msg) { publish_erased(msg, msg.get()); }
  void publish(std::unique_ptr<T> msg) { publish(std::shared_ptr<const T>(std::move(msg))); }
  void publish(const T& msg) { publish(std::make_shared<const T>(msg)); }
};

}  // namespace mpar::rt
