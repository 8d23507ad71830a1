// SPDX-License-Identifier: Apache-2.0
#include "mpar/runtime/subscription.hpp"

#include <exception>
#include <stdexcept>

#include <fastdds/rtps/common/InstanceHandle.h>

#include "companion_reader.hpp"
#include "dds_qos.hpp"
#include "mpar/runtime/discard.hpp"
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
  topic_entity_ = t;
  dds::StatusMask mask = dds::StatusMask::data_available() << dds::StatusMask::subscription_matched();
  // The companion is made when the first writer this request cannot match is discovered.
  if (qos_.needs_companion()) mask << dds::StatusMask::requested_incompatible_qos();
  {
    // A companion creation deferred by a callback during create_datareader waits for reader_.
    std::lock_guard<std::mutex> slot(companion_slot_->mutex);
    reader_ = context_->dds_subscriber(endpoints_)->create_datareader(t, to_reader_qos(qos_), this, mask);
    if (reader_) companion_slot_->owner = this;
  }
  if (!reader_) {
    std::lock_guard<std::mutex> lock(listener_mutex_);
    listening_ = false;
    throw std::runtime_error("DDS: cannot create a reader for '" + topic_ + "' (" + qos_.to_string() + ")");
  }
  if (endpoints_ == Endpoints::kTyped) context_->intra_process().add_sink(topic_, shared_from_this());
}

void SubscriptionBase::on_requested_incompatible_qos(dds::DataReader*, const dds::RequestedIncompatibleQosStatus&) {
  if (!qos_.needs_companion() || companion_requested_.exchange(true)) return;
  // Not from this DDS callback: creating a reader here can deadlock Fast DDS.
  context_->defer([slot = companion_slot_] {
    std::lock_guard<std::mutex> lock(slot->mutex);
    if (slot->owner) slot->owner->create_companion();
  });
}

void SubscriptionBase::create_companion() {
  std::lock_guard<std::mutex> lock(companion_mutex_);
  {
    std::lock_guard<std::mutex> gate(listener_mutex_);
    if (!listening_ || companion_.load() || !reader_) return;
  }
  const auto entity_id = companion_entity_id(reader_->guid());
  if (!entity_id) {
    logger_.warn("'%s': no entity id left for a best-effort companion reader; only writers offering %s are taken",
                 topic_.c_str(), qos_.to_string().c_str());
    return;
  }
  QoS companion_qos = qos_;
  companion_qos.reliability = QoS::Reliability::kBestEffort;
  companion_qos.durability = QoS::Durability::kVolatile;
  dds::DataReaderQos q = to_reader_qos(companion_qos);
  q.endpoint().entity_id = *entity_id;
  dds::DataReader* companion =
      context_->dds_subscriber(endpoints_)
          ->create_datareader(topic_entity_, q, &companion_listener_,
                              dds::StatusMask::data_available() << dds::StatusMask::subscription_matched());
  if (!companion) {
    logger_.error("'%s': cannot create the best-effort companion reader; best-effort writers are not taken",
                  topic_.c_str());
    return;
  }
  companion_.store(companion);
}

void SubscriptionBase::stop() {
  if (endpoints_ == Endpoints::kTyped) context_->intra_process().remove_sink(topic_, this);
  {
    std::lock_guard<std::mutex> lock(listener_mutex_);
    listening_ = false;
  }
  {
    // Waits for a deferred companion creation in progress; none starts after this.
    std::lock_guard<std::mutex> lock(companion_slot_->mutex);
    companion_slot_->owner = nullptr;
  }
  auto remove = [this](dds::DataReader* r) {
    r->set_listener(nullptr);
    context_->forget_endpoint(r->guid());
    context_->dds_subscriber(endpoints_)->delete_datareader(r);
  };
  {
    std::lock_guard<std::mutex> lock(companion_mutex_);
    if (dds::DataReader* companion = companion_.exchange(nullptr)) remove(companion);
  }
  if (reader_) {
    remove(reader_);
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
  count_delivery();
}

void SubscriptionBase::count_delivery() {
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

void SubscriptionBase::on_data_available(dds::DataReader* reader) { take_all(reader, false); }

bool& discarding_sample() {
  thread_local bool discarding = false;
  return discarding;
}

void SubscriptionBase::take_all(dds::DataReader* reader, bool companion) {
  std::lock_guard<std::mutex> gate(listener_mutex_);
  if (!listening_) return;
  dds::SampleInfo info;
  while (true) {
    // The companion looks at the writer before it takes: a sample that the requested reader
    // delivers (or this process delivered intra-process) is taken without being decoded.
    bool discard = false;
    if (companion) {
      if (reader->get_first_untaken_info(&info) != eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK) break;
      discard = own_sample(info) || !companion_takes(info.sample_identity.writer_guid());
    }
    std::shared_ptr<void> msg;
    try {
      if (discard) {
        DiscardScope scope;
        msg = take_one(reader, info);
      } else {
        msg = take_one(reader, info);
      }
    } catch (const std::exception& e) {
      logger_.error("cannot decode a sample on '%s': %s", topic_.c_str(), e.what());
      continue;
    }
    if (!msg) break;
    if (discard || !info.valid_data) continue;
    // This process's own typed samples were already delivered intra-process.
    if (own_sample(info)) continue;
    if (!first_delivery(info.sample_identity, companion)) continue;
    deliver(msg);
  }
}

bool SubscriptionBase::own_sample(const dds::SampleInfo& info) const {
  return endpoints_ == Endpoints::kTyped && info.sample_identity.writer_guid().guidPrefix == context_->guid_prefix();
}

bool SubscriptionBase::companion_takes(const eprosima::fastrtps::rtps::GUID_t& writer) const {
  std::lock_guard<std::mutex> lock(mutex_);
  return requested_writers_.count(writer) == 0;
}

bool SubscriptionBase::first_delivery(const eprosima::fastrtps::rtps::SampleIdentity& id, bool companion) {
  if (!qos_.needs_companion()) return true;
  // Bounded: only samples of writers that the requested reader had not matched when they came,
  // and only the newest of those can still race a match.
  constexpr std::size_t kRemembered = 256;
  std::lock_guard<std::mutex> lock(mutex_);
  if (!companion) {
    if (companion_delivered_.erase(id) > 0) return false;
    return true;
  }
  if (requested_writers_.count(id.writer_guid()) > 0) return false;  // the requested reader takes it
  if (companion_delivered_.insert(id).second) {
    companion_delivered_order_.push_back(id);
    if (companion_delivered_order_.size() > kRemembered) {
      companion_delivered_.erase(companion_delivered_order_.front());
      companion_delivered_order_.pop_front();
    }
  }
  return true;
}

void SubscriptionBase::on_subscription_matched(dds::DataReader* reader, const dds::SubscriptionMatchedStatus& info) {
  matched(reader, info, false);
}

void SubscriptionBase::matched(dds::DataReader* reader, const dds::SubscriptionMatchedStatus& info, bool companion) {
  std::lock_guard<std::mutex> gate(listener_mutex_);
  if (!listening_) return;
  eprosima::fastrtps::rtps::GUID_t guid;
  eprosima::fastrtps::rtps::iHandle2GUID(guid, info.last_publication_handle);
  // Writers of this process wait on this before their first sample (asymmetric discovery).
  if (info.current_count_change != 0) context_->note_match(reader->guid(), guid, info.current_count_change > 0);
  {
    std::lock_guard<std::mutex> lock(mutex_);
    auto& writers = companion ? companion_writers_ : requested_writers_;
    if (info.current_count_change > 0) writers.insert(guid);
    if (info.current_count_change < 0) writers.erase(guid);
  }
  matched_cv_.notify_all();
}

std::set<eprosima::fastrtps::rtps::GUID_t> SubscriptionBase::remote_writers() const {
  std::set<eprosima::fastrtps::rtps::GUID_t> out;
  std::lock_guard<std::mutex> lock(mutex_);
  for (const auto* writers : {&requested_writers_, &companion_writers_}) {
    for (const auto& w : *writers) {
      // Typed writers of this process are counted through the intra-process table.
      if (endpoints_ == Endpoints::kTyped && w.guidPrefix == context_->guid_prefix()) continue;
      out.insert(w);
    }
  }
  return out;
}

std::size_t SubscriptionBase::publisher_count() const {
  const std::size_t remote = remote_writers().size();
  if (endpoints_ != Endpoints::kTyped) return remote;
  return remote + context_->intra_process().source_count(topic_, ros_type_, qos_);
}

bool SubscriptionBase::wait_for_publishers(std::size_t n, std::chrono::milliseconds timeout) const {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  // A writer of this process (on the other participant) that has not matched us yet would not
  // send us its samples: the reader that takes it (requested, else companion) must be matched.
  auto writers_matched_back = [this] {
    for (const auto& w : remote_writers()) {
      bool by_requested;
      {
        std::lock_guard<std::mutex> lock(mutex_);
        by_requested = requested_writers_.count(w) > 0;
      }
      const dds::DataReader* taker = by_requested ? reader_ : companion_.load();
      if (!taker || !context_->endpoint_has_matched(w, taker->guid())) return false;
    }
    return true;
  };
  while (publisher_count() < n || !writers_matched_back()) {
    const auto now = std::chrono::steady_clock::now();
    if (now >= deadline) return false;
    std::unique_lock<std::mutex> lock(mutex_);
    matched_cv_.wait_until(lock, std::min(deadline, now + std::chrono::milliseconds(20)));
  }
  return true;
}

}  // namespace mpar::rt
