// SPDX-License-Identifier: Apache-2.0
#include "mpar/node_common/limited_log.hpp"

#include <mpar/runtime/time.hpp>

namespace mpar::node_common {

void LimitedLog::warn(const std::string& key, const std::string& text) {
  const std::int64_t t = rt::steady_now_ns();
  auto& [last_ns, suppressed] = last_[key];
  if (last_ns != 0 && t - last_ns < 1'000'000'000) {
    ++suppressed;
    return;
  }
  if (suppressed > 0) {
    logger_.warn("%s (%llu more like it in the last second)", text.c_str(),
                 static_cast<unsigned long long>(suppressed));
  } else {
    logger_.warn("%s", text.c_str());
  }
  last_ns = t;
  suppressed = 0;
}

}  // namespace mpar::node_common
