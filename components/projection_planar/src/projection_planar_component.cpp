// SPDX-License-Identifier: Apache-2.0
// projection_planar component: BIM content warped into the projector frame for the tracked
// projector pose (H_p^l = H_w^p H_l^w), with the fail-safe: a dark (or marked) frame whenever
// the pose is stale, lost or implausible.
#include <optional>

#include <mpar/node_common/projection_node.hpp>
#include <mpar/node_common/settings_parameters.hpp>
#include <mpar/projection_planar/generator.hpp>
#include <mpar/projection_planar/node_settings.hpp>
#include <mpar/runtime/component.hpp>

namespace mpar::projection_planar {

class ProjectionPlanarComponent : public node_common::ProjectionNode {
 public:
  explicit ProjectionPlanarComponent(const rt::NodeOptions& options)
      : ProjectionNode(options),
        node_settings_(*this, planar_node_parameters()),
        warp_settings_(*this, warp_parameters()),
        warp_(warp_settings_.current()) {
    content_ = load_content(rt::resolve_share_path(node_settings_.current().content_file));
    start_io();
  }

 private:
  void configure(const planar_pose::CameraInfo& projector) override {
    generator_.emplace(content_, projector, warp_, fail_safe_);
    logger().info("projecting %zu content items at %dx%d", content_.items.size(), projector.width_px,
                  projector.height_px);
  }
  bool configured() const override { return generator_.has_value(); }
  Outcome render(const PoseInput& pose, double now_s, cv::Mat& frame) override {
    return generator_->generate(pose, now_s, frame).outcome;
  }
  void update_fail_safe(const FailSafeSettings& settings) override { generator_->update_fail_safe(settings); }

  // Content and lens pre-compensation are read at start-up (read-only parameters).
  node_common::SettingsParameters<PlanarNodeSettings> node_settings_;
  node_common::SettingsParameters<WarpSettings> warp_settings_;
  Content content_;
  WarpSettings warp_;
  std::optional<PlanarProjectionGenerator> generator_;
};

}  // namespace mpar::projection_planar

MPAR_REGISTER_COMPONENT(mpar::projection_planar::ProjectionPlanarComponent)
