// SPDX-License-Identifier: Apache-2.0
#include "dds_qos.hpp"

#include <sstream>

namespace mpar::rt {
namespace dds = eprosima::fastdds::dds;

namespace {

template <class Q>
void apply_common(const QoS& qos, Q& q) {
  q.reliability().kind =
      qos.reliability == QoS::Reliability::kReliable ? dds::RELIABLE_RELIABILITY_QOS : dds::BEST_EFFORT_RELIABILITY_QOS;
  q.durability().kind = qos.durability == QoS::Durability::kTransientLocal ? dds::TRANSIENT_LOCAL_DURABILITY_QOS
                                                                           : dds::VOLATILE_DURABILITY_QOS;
  q.history().kind = qos.history == QoS::History::kKeepLast ? dds::KEEP_LAST_HISTORY_QOS : dds::KEEP_ALL_HISTORY_QOS;
  q.history().depth = static_cast<int32_t>(qos.depth);
  // Samples are unbounded (images, clouds): allocate per sample and reuse, as rmw_fastrtps does.
  q.endpoint().history_memory_policy = eprosima::fastrtps::rtps::DYNAMIC_REUSABLE_MEMORY_MODE;
}

}  // namespace

dds::DataWriterQos to_writer_qos(const QoS& qos) {
  dds::DataWriterQos q = dds::DATAWRITER_QOS_DEFAULT;
  apply_common(qos, q);
  return q;
}

dds::DataReaderQos to_reader_qos(const QoS& qos) {
  dds::DataReaderQos q = dds::DATAREADER_QOS_DEFAULT;
  apply_common(qos, q);
  return q;
}

std::string QoS::to_string() const {
  std::ostringstream s;
  s << (reliability == Reliability::kReliable ? "reliable" : "best_effort") << ", "
    << (durability == Durability::kTransientLocal ? "transient_local" : "volatile") << ", "
    << (history == History::kKeepLast ? "keep_last " + std::to_string(depth) : std::string("keep_all"));
  return s.str();
}

}  // namespace mpar::rt
