// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <fastdds/dds/publisher/qos/DataWriterQos.hpp>
#include <fastdds/dds/subscriber/qos/DataReaderQos.hpp>

#include "mpar/runtime/qos.hpp"

namespace mpar::rt {

eprosima::fastdds::dds::DataWriterQos to_writer_qos(const QoS& qos);
eprosima::fastdds::dds::DataReaderQos to_reader_qos(const QoS& qos);

}  // namespace mpar::rt
