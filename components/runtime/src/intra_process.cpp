// SPDX-License-Identifier: Apache-2.0
#include "mpar/runtime/intra_process.hpp"

#include <algorithm>

namespace mpar::rt {

void IntraProcess::add_sink(const std::string& topic, const std::shared_ptr<IntraProcessSink>& sink) {
  std::vector<const IntraProcessSource*> sources;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    sinks_[topic].push_back(sink);
    sources = sources_[topic];
  }
  // Late-joining local subscribers of a transient-local topic get the latched messages, as a
  // transient-local DDS reader would. Done outside the lock: sources lock themselves.
  if (sink->qos().durability != QoS::Durability::kTransientLocal) return;
  for (const auto* source : sources) {
    if (source->ros_type() != sink->ros_type() || !QoS::compatible(source->qos(), sink->qos())) continue;
    for (const auto& msg : source->latched()) sink->deliver(msg);
  }
}

void IntraProcess::remove_sink(const std::string& topic, const IntraProcessSink* sink) {
  std::lock_guard<std::mutex> lock(mutex_);
  auto it = sinks_.find(topic);
  if (it == sinks_.end()) return;
  auto& v = it->second;
  v.erase(std::remove_if(v.begin(), v.end(),
                         [&](const std::weak_ptr<IntraProcessSink>& w) {
                           auto s = w.lock();
                           return !s || s.get() == sink;
                         }),
          v.end());
}

void IntraProcess::add_source(const std::string& topic, const IntraProcessSource* source) {
  std::lock_guard<std::mutex> lock(mutex_);
  sources_[topic].push_back(source);
}

void IntraProcess::remove_source(const std::string& topic, const IntraProcessSource* source) {
  std::lock_guard<std::mutex> lock(mutex_);
  auto& v = sources_[topic];
  v.erase(std::remove(v.begin(), v.end(), source), v.end());
}

std::vector<std::shared_ptr<IntraProcessSink>> IntraProcess::sinks(const std::string& topic, const std::string& type,
                                                                   const QoS& offered) {
  std::vector<std::shared_ptr<IntraProcessSink>> out;
  std::lock_guard<std::mutex> lock(mutex_);
  auto it = sinks_.find(topic);
  if (it == sinks_.end()) return out;
  for (const auto& w : it->second) {
    auto s = w.lock();
    if (s && s->ros_type() == type && QoS::accepts(offered, s->qos())) out.push_back(std::move(s));
  }
  return out;
}

std::size_t IntraProcess::sink_count(const std::string& topic) {
  std::lock_guard<std::mutex> lock(mutex_);
  auto it = sinks_.find(topic);
  if (it == sinks_.end()) return 0;
  return static_cast<std::size_t>(
      std::count_if(it->second.begin(), it->second.end(), [](const auto& w) { return !w.expired(); }));
}

std::size_t IntraProcess::source_count(const std::string& topic, const std::string& type, const QoS& requested) {
  std::lock_guard<std::mutex> lock(mutex_);
  auto it = sources_.find(topic);
  if (it == sources_.end()) return 0;
  return static_cast<std::size_t>(std::count_if(it->second.begin(), it->second.end(), [&](const IntraProcessSource* s) {
    return s->ros_type() == type && QoS::accepts(s->qos(), requested);
  }));
}

}  // namespace mpar::rt
