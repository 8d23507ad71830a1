// projection_planar component: BIM content warped into the projector frame for the tracked
// projector pose (H_p^l = H_w^p H_l^w), with the fail-safe: a dark (or marked) frame whenever
// the pose is stale, lost or implausible.
#include <optional>

#include <mpar/node_common/projection_node.hpp>
#include <mpar/projection_planar/generator.hpp>
#include <mpar/runtime/component.hpp>

namespace mpar::projection_planar {

class ProjectionPlanarComponent : public node_common::ProjectionNode {
 public:
  explicit ProjectionPlanarComponent(const rt::NodeOptions& options) : ProjectionNode(options) {
    content_ = load_content(rt::resolve_share_path(declare_parameter<std::string>("content_file", "params/content_planar.yaml")));
    warp_.precompensate_distortion = declare_parameter<bool>("precompensate_distortion", false);
    start_io();
  }

 private:
  void configure(const planar_pose::CameraInfo& projector) override {
    generator_.emplace(content_, projector, warp_, fail_safe_);
    logger().info("projecting %zu content items at %dx%d", content_.items.size(), projector.width_px, projector.height_px);
  }
  bool configured() const override { return generator_.has_value(); }
  Frame render(const PoseInput& pose, double now_s, cv::Mat& frame) override {
    const GeneratedFrame g = generator_->generate(pose, now_s, frame);
    return {g.content_shown, g.reason};
  }

  Content content_;
  WarpSettings warp_;
  std::optional<PlanarProjectionGenerator> generator_;
};

}  // namespace mpar::projection_planar

MPAR_REGISTER_COMPONENT(mpar::projection_planar::ProjectionPlanarComponent)
