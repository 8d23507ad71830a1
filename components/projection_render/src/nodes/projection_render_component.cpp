// SPDX-License-Identifier: Apache-2.0
// projection_render component: the non-planar projection generator. Renders the textured BIM
// model (or the depth-tested line pattern of its planned points and polylines) from the tracked
// projector pose with K_p, behind the same fail-safe as the planar generator.
#include <optional>

#include <mpar/bim_model/bim_model_file.hpp>
#include <mpar/node_common/projection_node.hpp>
#include <mpar/node_common/settings_parameters.hpp>
#include <mpar/projection_render/generator.hpp>
#include <mpar/renderer/renderer.hpp>
#include <mpar/runtime/component.hpp>

namespace mpar::projection_render {

class ProjectionRenderComponent : public node_common::ProjectionNode {
 public:
  explicit ProjectionRenderComponent(const rt::NodeOptions& options)
      : ProjectionNode(options),
        node_settings_(*this, render_node_parameters()),
        render_settings_(*this, render_parameters()),
        renderer_settings_(*this, render::renderer_parameters(), "renderer.") {
    const auto file = bim::load_bim_model_file(rt::resolve_share_path(node_settings_.current().bim_file));
    model_ = bim::load_bim_model(file.model).meshes;
    for (const auto& p : file.planned.points) pattern_.points_world_m.push_back(p.position_m);
    for (const auto& l : file.planned.polylines) {
      auto points = l.points_m;
      if (l.closed && !points.empty()) points.push_back(points.front());
      pattern_.polylines_world_m.push_back(std::move(points));
    }
    settings_ = render_settings_.current();
    settings_.renderer = renderer_settings_.current();
    settings_.fail_safe = fail_safe_;
    settings_.validate("node '" + fully_qualified_name() + "'");
    // Line-pattern drawing settings change between frames (live() in render_parameters()); the
    // rest shapes the GL passes and needs a restart. Called under render_settings_' lock: never
    // call its current() while holding the frame lock.
    render_settings_.on_change([this](const RenderGeneratorSettings& s) {
      std::lock_guard<std::mutex> lock(frame_mutex());
      RenderGeneratorSettings next = s;
      next.renderer = settings_.renderer;
      next.fail_safe = settings_.fail_safe;
      if (generator_) generator_->update_live_settings(next);
      settings_ = next;
    });
    logger().info("BIM model %s: %zu meshes, %zu planned points, %zu polylines", file.source_file.c_str(),
                  model_.size(), pattern_.points_world_m.size(), pattern_.polylines_world_m.size());
    start_io();
  }

 private:
  void configure(const planar_pose::CameraInfo& projector) override {
    settings_.fail_safe = fail_safe_;
    generator_.emplace(settings_, model_, pattern_, projector);
    logger().info("rendering (%s) at %dx%d: %s", to_string(settings_.mode), projector.width_px, projector.height_px,
                  generator_->backend_description().c_str());
  }
  bool configured() const override { return generator_.has_value(); }
  Outcome render(const projection_planar::PoseInput& pose, double now_s, cv::Mat& frame) override {
    return generator_->generate(pose, now_s, frame).outcome;
  }
  void update_fail_safe(const projection_planar::FailSafeSettings& fail_safe) override {
    RenderGeneratorSettings next = settings_;
    next.fail_safe = fail_safe;
    generator_->update_live_settings(next);
    settings_ = next;
  }

  node_common::SettingsParameters<RenderNodeSettings> node_settings_;
  node_common::SettingsParameters<RenderGeneratorSettings> render_settings_;
  node_common::SettingsParameters<render::RendererSettings> renderer_settings_;
  RenderGeneratorSettings settings_;  // in force; under the frame lock once start_io has run
  std::vector<render::Mesh> model_;
  LinePattern pattern_;
  std::optional<ProjectionRenderGenerator> generator_;
};

}  // namespace mpar::projection_render

MPAR_REGISTER_COMPONENT(mpar::projection_render::ProjectionRenderComponent)
