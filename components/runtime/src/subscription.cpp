#include "mpar/runtime/subscription.hpp"

#include <exception>
#include <stdexcept>

#include <fastdds/rtps/common/InstanceHandle.h>

#include "dds_qos.hpp"
#include "mpar/runtime/names.hpp"
#include "mpar/runtime/time.hpp"

namespace mpar::rt {
namespace dds = eprosima::fastdds::dds;

SubscriptionBase::SubscriptionBase(std::shared_ptr<Context> context, std::string topic, std::string ros_type,
                                   dds::TypeSupport type, const QoS& qos, Logger logger, Endpoints endpoints)
    : context_(std::move(context)),
      topic_(std::move(topic)),
      ros_type_(std::move(ros_type)),
      qos_(qos),
      logger_(std::move(logger)),
      type_(std::move(type)),
      endpoints_(endpoints) {}

void SubscriptionBase::start() {
  if (reader_) return;
  dds::Topic* t = context_->topic(dds_topic_name(topic_), type_, endpoints_);
  // The gate opens before the reader exists: a transient-local writer's history arrives right at
  // the match, possibly before create_datareader returns, and must not be refused.
  {
    std::lock_guard<std::mutex> lock(listener_mutex_);
    listening_ = true;
  }
  reader_ = context_->dds_subscriber(endpoints_)->create_datareader(
      t, to_reader_qos(qos_), this, dds::StatusMask::data_available() << dds::StatusMask::subscription_matched());
  if (!reader_) {
    std::lock_guard<std::mutex> lock(listener_mutex_);
    listening_ = false;
    throw std::runtime_error("DDS: cannot create a reader for '" + topic_ + "' (" + qos_.to_string() + ")");
  }
  if (endpoints_ == Endpoints::kTyped) context_->intra_process().add_sink(topic_, shared_from_this());
}

void SubscriptionBase::stop() {
  if (endpoints_ == Endpoints::kTyped) context_->intra_process().remove_sink(topic_, this);
  {
    std::lock_guard<std::mutex> lock(listener_mutex_);
    listening_ = false;
  }
  if (reader_) {
    reader_->set_listener(nullptr);
    context_->forget_endpoint(reader_->guid());
    context_->dds_subscriber(endpoints_)->delete_datareader(reader_);
    reader_ = nullptr;
  }
}

SubscriptionBase::~SubscriptionBase() { stop(); }

void SubscriptionBase::deliver(const std::shared_ptr<const void>& msg) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (qos_.history == QoS::History::kKeepLast && queue_.size() >= std::max<std::size_t>(qos_.depth, 1)) {
      queue_.pop_front();
      dropped_.fetch_add(1);
    }
    queue_.push_back(msg);
  }
  received_.fetch_add(1);
  context_->notifier()->notify();
}

bool SubscriptionBase::ready(std::int64_t, std::int64_t&) {
  std::lock_guard<std::mutex> lock(mutex_);
  return !queue_.empty();
}

void SubscriptionBase::execute() {
  std::shared_ptr<const void> msg;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (queue_.empty()) return;
    msg = std::move(queue_.front());
    queue_.pop_front();
  }
  try {
    invoke(msg);
  } catch (const std::exception& e) {
    failed_.fetch_add(1);
    logger_.error("callback on '%s' threw: %s (message dropped)", topic_.c_str(), e.what());
  } catch (...) {
    failed_.fetch_add(1);
    logger_.error("callback on '%s' threw a non-standard exception (message dropped)", topic_.c_str());
  }
}

void SubscriptionBase::on_data_available(dds::DataReader* reader) {
  std::lock_guard<std::mutex> gate(listener_mutex_);
  if (!listening_) return;
  dds::SampleInfo info;
  while (true) {
    std::shared_ptr<void> msg;
    try {
      msg = take_one(reader, info);
    } catch (const std::exception& e) {
      logger_.error("cannot decode a sample on '%s': %s", topic_.c_str(), e.what());
      continue;
    }
    if (!msg) break;
    if (!info.valid_data) continue;
    // This process's own typed samples were already delivered intra-process.
    if (endpoints_ == Endpoints::kTyped && info.sample_identity.writer_guid().guidPrefix == context_->guid_prefix()) continue;
    deliver(msg);
  }
}

void SubscriptionBase::on_subscription_matched(dds::DataReader* reader, const dds::SubscriptionMatchedStatus& info) {
  std::lock_guard<std::mutex> gate(listener_mutex_);
  if (!listening_) return;
  eprosima::fastrtps::rtps::GUID_t guid;
  eprosima::fastrtps::rtps::iHandle2GUID(guid, info.last_publication_handle);
  // Writers of this process wait on this before their first sample (asymmetric discovery).
  if (info.current_count_change != 0) context_->note_match(reader->guid(), guid, info.current_count_change > 0);
  if (endpoints_ == Endpoints::kTyped && guid.guidPrefix == context_->guid_prefix()) return;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (info.current_count_change > 0) remote_writers_.insert(guid);
    if (info.current_count_change < 0) remote_writers_.erase(guid);
  }
  matched_cv_.notify_all();
}

std::size_t SubscriptionBase::publisher_count() const {
  std::size_t remote;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    remote = remote_writers_.size();
  }
  if (endpoints_ != Endpoints::kTyped) return remote;
  return remote + context_->intra_process().source_count(topic_, ros_type_, qos_);
}

bool SubscriptionBase::wait_for_publishers(std::size_t n, std::chrono::milliseconds timeout) const {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  auto writers_matched_back = [this] {
    std::vector<eprosima::fastrtps::rtps::GUID_t> writers;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      writers.assign(remote_writers_.begin(), remote_writers_.end());
    }
    const eprosima::fastrtps::rtps::GUID_t self = reader_ ? reader_->guid() : eprosima::fastrtps::rtps::GUID_t();
    for (const auto& w : writers) {
      if (!context_->endpoint_has_matched(w, self)) return false;
    }
    return true;
  };
  // A writer of this process (on the other participant) that has not matched us yet would not
  // send us its samples.
  while (publisher_count() < n || !writers_matched_back()) {
    const auto now = std::chrono::steady_clock::now();
    if (now >= deadline) return false;
    std::unique_lock<std::mutex> lock(mutex_);
    matched_cv_.wait_until(lock, std::min(deadline, now + std::chrono::milliseconds(20)));
  }
  return true;
}

}  // namespace mpar::rt
