// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <atomic>
#include <condition_variable>
#include <deque>
#include <functional>
#include <memory>
#include <mutex>
#include <set>
#include <string>

#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>

#include "mpar/runtime/context.hpp"
#include "mpar/runtime/discard.hpp"
#include "mpar/runtime/executable.hpp"
#include "mpar/runtime/logger.hpp"
#include "mpar/runtime/qos.hpp"
#include "mpar/runtime/type_support.hpp"

namespace mpar::rt {

/// The type-independent part of a subscription: a keep-last queue of shared messages fed by
/// local publishers and by a DDS reader (which ignores writers of this same process, so no
/// message arrives twice), drained by an executor. With QoS::accept_best_effort (the default) a
/// reliable or transient-local request gets a best-effort volatile companion reader for the
/// writers the requested reader cannot match, made when the first such writer is discovered (see
/// companion_reader.hpp); each sample is still delivered once.
class SubscriptionBase : public Executable,
                         public IntraProcessSink,
                         public std::enable_shared_from_this<SubscriptionBase>,
                         private eprosima::fastdds::dds::DataReaderListener {
 public:
  /// Serialized subscriptions (`endpoints` kSerialized) take from DDS only, including the
  /// samples of this process's typed publishers.
  SubscriptionBase(std::shared_ptr<Context> context, std::string topic, std::string ros_type,
                   eprosima::fastdds::dds::TypeSupport type, const QoS& qos, Logger logger,
                   Endpoints endpoints = Endpoints::kTyped);
  ~SubscriptionBase() override;
  SubscriptionBase(const SubscriptionBase&) = delete;
  SubscriptionBase& operator=(const SubscriptionBase&) = delete;

  /// Must be called once the object is owned by a shared_ptr (Node does it).
  void start();
  /// Detaches from DDS; no listener callback runs after it returns. Derived destructors call
  /// it, so that DDS never calls into a half-destroyed object.
  void stop();

  const std::string& topic() const { return topic_; }
  const std::string& ros_type() const override { return ros_type_; }
  const QoS& qos() const override { return qos_; }
  std::size_t publisher_count() const;
  /// Waits until at least `n` publishers (local + remote) are matched and every matched writer
  /// of this process writes to this reader (has matched it back).
  bool wait_for_publishers(std::size_t n, std::chrono::milliseconds timeout) const;
  std::uint64_t received_count() const { return received_.load(); }
  /// Messages dropped because the queue was full (keep-last) before the callback ran.
  std::uint64_t dropped_count() const { return dropped_.load(); }
  /// Callbacks that threw; the exception was logged and the message dropped.
  std::uint64_t failed_count() const { return failed_.load(); }
  /// Whether the best-effort companion reader exists (made once a writer that this request
  /// cannot match was discovered).
  bool has_companion() const { return companion_.load() != nullptr; }

  void deliver(const std::shared_ptr<const void>& msg) override;
  bool ready(std::int64_t now_ns, std::int64_t& next_deadline_ns) override;
  void execute() override;

 protected:
  /// For a deliver() override that consumes the message itself: counts it and wakes waiters.
  void count_delivery();
  /// Takes one sample from the reader into a new message; nullptr when none is left.
  virtual std::shared_ptr<void> take_one(eprosima::fastdds::dds::DataReader* reader,
                                         eprosima::fastdds::dds::SampleInfo& info) = 0;
  virtual void invoke(const std::shared_ptr<const void>& msg) = 0;

 private:
  void on_data_available(eprosima::fastdds::dds::DataReader* reader) override;
  void on_subscription_matched(eprosima::fastdds::dds::DataReader* reader,
                               const eprosima::fastdds::dds::SubscriptionMatchedStatus& info) override;

  /// The companion reader's listener: the same handling, told apart from the requested reader.
  class CompanionListener : public eprosima::fastdds::dds::DataReaderListener {
   public:
    explicit CompanionListener(SubscriptionBase& owner) : owner_(owner) {}
    void on_data_available(eprosima::fastdds::dds::DataReader* reader) override { owner_.take_all(reader, true); }
    void on_subscription_matched(eprosima::fastdds::dds::DataReader* reader,
                                 const eprosima::fastdds::dds::SubscriptionMatchedStatus& info) override {
      owner_.matched(reader, info, true);
    }

   private:
    SubscriptionBase& owner_;
  };

  void take_all(eprosima::fastdds::dds::DataReader* reader, bool companion);
  void matched(eprosima::fastdds::dds::DataReader* reader,
               const eprosima::fastdds::dds::SubscriptionMatchedStatus& info, bool companion);
  /// Whether a sample taken by one of the two readers is delivered (the other one has or will).
  bool first_delivery(const eprosima::fastrtps::rtps::SampleIdentity& id, bool companion);
  void on_requested_incompatible_qos(eprosima::fastdds::dds::DataReader* reader,
                                     const eprosima::fastdds::dds::RequestedIncompatibleQosStatus& status) override;
  /// Runs on the context's worker thread after a writer this request cannot match was found.
  void create_companion();
  /// A sample a typed publisher of this process wrote (already delivered intra-process).
  bool own_sample(const eprosima::fastdds::dds::SampleInfo& info) const;
  /// Whether the companion delivers this writer's samples (the requested reader has not matched it).
  bool companion_takes(const eprosima::fastrtps::rtps::GUID_t& writer) const;
  /// Matched writers outside this process's intra-process table, from both readers.
  std::set<eprosima::fastrtps::rtps::GUID_t> remote_writers() const;

  std::shared_ptr<Context> context_;
  std::string topic_;
  std::string ros_type_;
  QoS qos_;
  Logger logger_;
  eprosima::fastdds::dds::TypeSupport type_;
  Endpoints endpoints_;
  eprosima::fastdds::dds::DataReader* reader_ = nullptr;
  eprosima::fastdds::dds::Topic* topic_entity_ = nullptr;
  std::atomic<eprosima::fastdds::dds::DataReader*> companion_{nullptr};
  std::atomic<bool> companion_requested_{false};
  std::mutex companion_mutex_;  // creation vs stop()
  // What a deferred companion creation reaches the subscription through. It holds no ownership:
  // the worker thread must never be the one that destroys a subscription (or, through it, the
  // context) — at process exit it would race the DDS factory's teardown. stop() clears `owner`
  // under `mutex`, so it waits for a creation in progress.
  struct CompanionSlot {
    std::mutex mutex;
    SubscriptionBase* owner = nullptr;
  };
  std::shared_ptr<CompanionSlot> companion_slot_ = std::make_shared<CompanionSlot>();
  CompanionListener companion_listener_{*this};
  std::mutex listener_mutex_;  // held by DDS callbacks; stop() closes the gate under it
  bool listening_ = false;
  mutable std::mutex mutex_;
  mutable std::condition_variable matched_cv_;
  std::deque<std::shared_ptr<const void>> queue_;
  // Writers matched by the requested reader and by the companion (own-process typed writers
  // included: they matter for de-duplication, not for counting).
  std::set<eprosima::fastrtps::rtps::GUID_t> requested_writers_;
  std::set<eprosima::fastrtps::rtps::GUID_t> companion_writers_;
  // Samples the companion delivered from writers the requested reader had not matched (yet):
  // the requested reader skips them if they reach it too (a match racing a sample).
  std::set<eprosima::fastrtps::rtps::SampleIdentity> companion_delivered_;
  std::deque<eprosima::fastrtps::rtps::SampleIdentity> companion_delivered_order_;
  std::atomic<std::uint64_t> received_{0};
  std::atomic<std::uint64_t> dropped_{0};
  std::atomic<std::uint64_t> failed_{0};
};

template <class T>
class Subscription : public SubscriptionBase {
 public:
  using Callback = std::function<void(const std::shared_ptr<const T>&)>;

  Subscription(std::shared_ptr<Context> context, std::string topic, const QoS& qos, Callback callback, Logger logger)
      : SubscriptionBase(
            std::move(context), std::move(topic), TypeSupport<T>::ros_name(),
            eprosima::fastdds::dds::TypeSupport(new DiscardablePubSubType<typename TypeSupport<T>::PubSubType>()), qos,
            std::move(logger)),
        callback_(std::move(callback)) {}
  ~Subscription() override { stop(); }

 protected:
  std::shared_ptr<void> take_one(eprosima::fastdds::dds::DataReader* reader,
                                 eprosima::fastdds::dds::SampleInfo& info) override {
    auto msg = std::make_shared<T>();
    if (reader->take_next_sample(msg.get(), &info) != eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK)
      return nullptr;
    return msg;
  }
  void invoke(const std::shared_ptr<const void>& msg) override { callback_(std::static_pointer_cast<const T>(msg)); }

 private:
  Callback callback_;
};

}  // namespace mpar::rt
