// SPDX-License-Identifier: Apache-2.0
// Placeholder: being written.
#include <mpar/runtime/component.hpp>
#include <mpar/runtime/node.hpp>
namespace mpar::projection_check {
class ProjectionCheckComponent : public rt::Node {
 public:
  explicit ProjectionCheckComponent(const rt::NodeOptions& options) : rt::Node(options) {}
};
}  // namespace mpar::projection_check
MPAR_REGISTER_COMPONENT(mpar::projection_check::ProjectionCheckComponent)
