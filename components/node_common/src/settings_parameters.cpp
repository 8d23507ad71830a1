// SPDX-License-Identifier: Apache-2.0
#include "mpar/node_common/settings_parameters.hpp"

namespace mpar::node_common {

rt::ParameterDescriptor descriptor_of(const params::Rule& rule) {
  rt::ParameterDescriptor d;
  d.description = rule.doc + (rule.unit.empty() ? "" : " [" + rule.unit + "]");
  d.read_only = rule.change != params::Change::live;
  d.min = rule.min;
  d.max = rule.max;
  d.choices = rule.choices;
  return d;
}

}  // namespace mpar::node_common
