// SPDX-License-Identifier: Apache-2.0
// Test component: fails at construction when `fail` is true, as a misconfigured component does.
#include <stdexcept>

#include <mpar/runtime/component.hpp>

namespace mpar::rt_test {

class Faulty : public rt::Node {
 public:
  explicit Faulty(const rt::NodeOptions& options) : rt::Node(options) {
    if (declare_parameter<bool>("fail", true)) {
      throw std::invalid_argument("faulty: refusing to start because parameter 'fail' is true");
    }
  }
};

}  // namespace mpar::rt_test

MPAR_REGISTER_COMPONENT(mpar::rt_test::Faulty)
