// SPDX-License-Identifier: Apache-2.0
#include "mpar/runtime/publisher.hpp"

#include <stdexcept>

#include <fastdds/rtps/common/InstanceHandle.h>

#include "companion_reader.hpp"
#include "dds_qos.hpp"
#include "mpar/runtime/names.hpp"

namespace mpar::rt {
namespace dds = eprosima::fastdds::dds;

PublisherBase::PublisherBase(std::shared_ptr<Context> context, std::string topic, std::string ros_type,
                             dds::TypeSupport type, const QoS& qos, Endpoints endpoints)
    : context_(std::move(context)),
      topic_(std::move(topic)),
      ros_type_(std::move(ros_type)),
      qos_(qos),
      endpoints_(endpoints) {
  dds::Topic* t = context_->topic(dds_topic_name(topic_), type, endpoints_);
  writer_ = context_->dds_publisher(endpoints_)
                ->create_datawriter(t, to_writer_qos(qos_), this, dds::StatusMask::publication_matched());
  if (!writer_) throw std::runtime_error("DDS: cannot create a writer for '" + topic_ + "' (" + qos_.to_string() + ")");
  if (endpoints_ == Endpoints::kTyped) context_->intra_process().add_source(topic_, this);
}

PublisherBase::~PublisherBase() {
  if (endpoints_ == Endpoints::kTyped) context_->intra_process().remove_source(topic_, this);
  {
    std::lock_guard<std::mutex> lock(listener_mutex_);
    listening_ = false;
  }
  writer_->set_listener(nullptr);
  context_->forget_endpoint(writer_->guid());
  context_->dds_publisher(endpoints_)->delete_datawriter(writer_);
}

void PublisherBase::publish_erased(const std::shared_ptr<const void>& msg, const void* raw) {
  if (!msg) throw std::invalid_argument("publish on '" + topic_ + "': message is null");
  const bool latched = qos_.durability == QoS::Durability::kTransientLocal;
  if (latched) {
    std::lock_guard<std::mutex> lock(mutex_);
    latched_.push_back(msg);
    while (latched_.size() > std::max<std::size_t>(qos_.depth, 1)) latched_.pop_front();
  }
  if (endpoints_ == Endpoints::kTyped) {
    for (const auto& sink : context_->intra_process().sinks(topic_, ros_type_, qos_)) sink->deliver(msg);
  }
  // Serialising a 1080p image costs milliseconds: only do it when another process listens.
  // Transient-local samples are always written so that late remote readers get them.
  if (latched || remote_count_.load() > 0) {
    writer_->write(const_cast<void*>(raw));
  }
  published_.fetch_add(1);
}

void PublisherBase::on_publication_matched(dds::DataWriter* writer, const dds::PublicationMatchedStatus& info) {
  std::lock_guard<std::mutex> gate(listener_mutex_);
  if (!listening_) return;
  eprosima::fastrtps::rtps::GUID_t guid;
  eprosima::fastrtps::rtps::iHandle2GUID(guid, info.last_subscription_handle);
  // Readers of this process wait on this before they count us (asymmetric discovery).
  if (info.current_count_change != 0) context_->note_match(writer->guid(), guid, info.current_count_change > 0);
  if (guid.guidPrefix == context_->guid_prefix(endpoints_)) return;  // our own readers ignore us
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (info.current_count_change > 0) {
      remote_readers_.insert(info.last_subscription_handle);
    } else if (info.current_count_change < 0) {
      remote_readers_.erase(info.last_subscription_handle);
    }
    remote_count_.store(remote_readers_.size());
    remote_subscriptions_.store(count_subscriptions(remote_readers_));
  }
  matched_cv_.notify_all();
}

std::size_t PublisherBase::count_subscriptions(const std::set<eprosima::fastrtps::rtps::InstanceHandle_t>& readers) {
  // A subscription's best-effort companion reader is not a subscription of its own: it counts
  // only while its requested reader is not matched (this writer offers less than requested).
  std::set<eprosima::fastrtps::rtps::GUID_t> guids;
  for (const auto& h : readers) guids.insert(eprosima::fastrtps::rtps::iHandle2GUID(h));
  std::size_t n = 0;
  for (const auto& guid : guids) {
    const auto sibling = companion_sibling(guid);
    if (sibling && guids.count(*sibling) > 0) continue;
    ++n;
  }
  return n;
}

std::size_t PublisherBase::remote_subscription_count() const { return remote_subscriptions_.load(); }

bool PublisherBase::wait_for_acknowledgments(std::chrono::milliseconds timeout) const {
  const auto ns = std::chrono::duration_cast<std::chrono::nanoseconds>(timeout).count();
  const eprosima::fastrtps::Duration_t d(static_cast<std::int32_t>(ns / 1000000000),
                                         static_cast<std::uint32_t>(ns % 1000000000));
  return writer_->wait_for_acknowledgments(d) == eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK;
}

std::size_t PublisherBase::local_subscription_count() const {
  if (endpoints_ != Endpoints::kTyped) return 0;
  return context_->intra_process().sinks(topic_, ros_type_, qos_).size();
}

bool PublisherBase::readers_in_process_matched() const {
  std::vector<eprosima::fastrtps::rtps::InstanceHandle_t> readers;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    readers.assign(remote_readers_.begin(), remote_readers_.end());
  }
  const eprosima::fastrtps::rtps::GUID_t self = writer_->guid();
  for (const auto& h : readers) {
    eprosima::fastrtps::rtps::GUID_t reader;
    eprosima::fastrtps::rtps::iHandle2GUID(reader, h);
    if (!context_->endpoint_has_matched(reader, self)) return false;
  }
  return true;
}

bool PublisherBase::wait_for_subscriptions(std::size_t n, std::chrono::milliseconds timeout) const {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  // A reader of this process (on the other participant) must have matched us too, or it would
  // drop a best-effort first sample.
  while (subscription_count() < n || !readers_in_process_matched()) {
    const auto now = std::chrono::steady_clock::now();
    if (now >= deadline) return false;
    // Remote matches notify; local subscriptions are looked at again at each short wake-up.
    std::unique_lock<std::mutex> lock(mutex_);
    matched_cv_.wait_until(lock, std::min(deadline, now + std::chrono::milliseconds(20)));
  }
  return true;
}

std::vector<std::shared_ptr<const void>> PublisherBase::latched() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return {latched_.begin(), latched_.end()};
}

}  // namespace mpar::rt
