// projection_render component: the non-planar projection generator. Renders the textured BIM
// model (or the depth-tested line pattern of its planned points and polylines) from the tracked
// projector pose with K_p, behind the same fail-safe as the planar generator.
#include <optional>

#include <mpar/bim_model/bim_model_file.hpp>
#include <mpar/node_common/projection_node.hpp>
#include <mpar/projection_render/generator.hpp>
#include <mpar/runtime/component.hpp>

namespace mpar::projection_render {

class ProjectionRenderComponent : public node_common::ProjectionNode {
 public:
  explicit ProjectionRenderComponent(const rt::NodeOptions& options) : ProjectionNode(options) {
    const auto file = bim::load_bim_model_file(rt::resolve_share_path(declare_parameter<std::string>("bim_file", "params/bim_corner.yaml")));
    model_ = bim::load_bim_model(file.model).meshes;
    for (const auto& p : file.planned.points) pattern_.points_world_m.push_back(p.position_m);
    for (const auto& l : file.planned.polylines) {
      auto points = l.points_m;
      if (l.closed && !points.empty()) points.push_back(points.front());
      pattern_.polylines_world_m.push_back(std::move(points));
    }
    settings_.mode = parse_render_mode(
        declare_parameter<std::string>("mode", "textured", rt::ParameterDescriptor::one_of({"textured", "line_pattern"})));
    settings_.line_thickness_px = declare_parameter<int>("line_thickness_px", settings_.line_thickness_px, rt::ParameterDescriptor::in_range(1, 50));
    settings_.point_radius_px = declare_parameter<double>("point_radius_px", settings_.point_radius_px, rt::ParameterDescriptor::in_range(0.0, 100.0));
    settings_.occlusion_tolerance_m =
        declare_parameter<double>("occlusion_tolerance_m", settings_.occlusion_tolerance_m, rt::ParameterDescriptor::in_range(0.0, 1.0));
    settings_.textured_render_scale =
        declare_parameter<double>("textured_render_scale", settings_.textured_render_scale, rt::ParameterDescriptor::in_range(0.1, 1.0));
    settings_.precompensate_distortion = declare_parameter<bool>("precompensate_distortion", false);
    settings_.renderer.llvmpipe_threads = declare_parameter<int>("render_threads", 2, rt::ParameterDescriptor::in_range(0, 64));
    settings_.fail_safe = fail_safe_;
    settings_.validate("node '" + fully_qualified_name() + "'");
    logger().info("BIM model %s: %zu meshes, %zu planned points, %zu polylines", file.source_file.c_str(), model_.size(),
                  pattern_.points_world_m.size(), pattern_.polylines_world_m.size());
    start_io();
  }

 private:
  void configure(const planar_pose::CameraInfo& projector) override {
    generator_.emplace(settings_, model_, pattern_, projector);
    logger().info("rendering (%s) at %dx%d: %s", to_string(settings_.mode), projector.width_px, projector.height_px,
                  generator_->backend_description().c_str());
  }
  bool configured() const override { return generator_.has_value(); }
  Frame render(const projection_planar::PoseInput& pose, double now_s, cv::Mat& frame) override {
    const GeneratedFrame g = generator_->generate(pose, now_s, frame);
    return {g.content_shown, g.reason};
  }

  RenderGeneratorSettings settings_;
  std::vector<render::Mesh> model_;
  LinePattern pattern_;
  std::optional<ProjectionRenderGenerator> generator_;
};

}  // namespace mpar::projection_render

MPAR_REGISTER_COMPONENT(mpar::projection_render::ProjectionRenderComponent)
