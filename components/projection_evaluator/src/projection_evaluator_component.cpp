// projection_evaluator component: measures, against the simulator's ground truth, where the
// content the pipeline projects truly lands; prints a live status line and, at the end, tables
// per distance and angle (and CSV), then ends the run.
#include <sys/stat.h>

#include <cerrno>
#include <cmath>
#include <cstring>
#include <cstdio>
#include <fstream>
#include <mutex>

#include <opencv2/imgcodecs.hpp>

#include <mpar/bim_model/bim_model_file.hpp>
#include <mpar/conversions/geometry.hpp>
#include <mpar/conversions/image.hpp>
#include <mpar/msgs/mpar_msgs/ProjectionError.hpp>
#include <mpar/msgs/mpar_msgs/ProjectionStatus.hpp>
#include <mpar/msgs/mpar_msgs/TrackingStatus.hpp>
#include <mpar/msgs/sensor_msgs/CameraInfo.hpp>
#include <mpar/msgs/sensor_msgs/Image.hpp>
#include <mpar/msgs/tf2_msgs/TFMessage.hpp>
#include <mpar/projection_evaluator/evaluation.hpp>
#include <mpar/projection_planar/content.hpp>
#include <mpar/runtime/component.hpp>
#include <mpar/runtime/executor.hpp>
#include <mpar/sim_rig/scene.hpp>

namespace mpar::projection_evaluator {

namespace {

render::PinholeIntrinsics intrinsics(const sensor_msgs::msg::CameraInfo& m) {
  render::PinholeIntrinsics k;
  k.fx = m.k()[0];
  k.fy = m.k()[4];
  k.cx = m.k()[2];
  k.cy = m.k()[5];
  k.width = static_cast<int>(m.width());
  k.height = static_cast<int>(m.height());
  return k;
}

}  // namespace

class ProjectionEvaluatorComponent : public rt::Node {
 public:
  explicit ProjectionEvaluatorComponent(const rt::NodeOptions& options) : rt::Node(options) {
    const std::string scene_file = rt::resolve_share_path(declare_parameter<std::string>("scene_file", "params/scene_planar_wall.yaml"));
    const std::string content_file = rt::resolve_share_path(declare_parameter<std::string>("content_file", "params/content_planar.yaml"));
    methods_ = declare_parameter<std::vector<std::string>>("tracking_topics", {"pose/tracking"});
    world_frame_ = declare_parameter<std::string>("world_frame", "world");
    gt_projector_frame_ = declare_parameter<std::string>("ground_truth_projector_frame", "projector_optical_frame_gt");
    gt_camera_frame_ = declare_parameter<std::string>("ground_truth_camera_frame", "camera_optical_frame_gt");
    rt::ParameterDescriptor non_negative;
    non_negative.min = 0;
    frames_ = declare_parameter<int>("frames", 0, non_negative);
    csv_file_ = declare_parameter<std::string>("csv_file", "");
    output_dir_ = declare_parameter<std::string>("output_dir", "");
    png_every_n_ = declare_parameter<int>("png_every_n", 60, non_negative);
    status_period_s_ = declare_parameter<double>("status_period_s", 1.0);
    shutdown_when_done_ = declare_parameter<bool>("shutdown_when_done", true);

    // Planned points: the BIM model's (drill points on each plane of a non-planar scene) when a
    // bim_file is given, else the planar content's corners.
    const std::string bim_file = declare_parameter<std::string>("bim_file", "");
    // The sweep's geometry, for the distance and angle tables: distance of the true projector
    // from `bucket_target_m`, angle of its view about `bucket_up` from `-bucket_normal`.
    const auto target = declare_parameter<std::vector<double>>("bucket_target_m", {0.0, 0.0, 0.0});
    const auto normal = declare_parameter<std::vector<double>>("bucket_normal", {0.0, 0.0, 1.0});
    const auto up = declare_parameter<std::vector<double>>("bucket_up", {0.0, 1.0, 0.0});
    if (target.size() != 3 || normal.size() != 3 || up.size() != 3) {
      throw std::invalid_argument("node '" + fully_qualified_name() + "': bucket_target_m, bucket_normal and bucket_up take 3 numbers");
    }
    bucket_target_ = Eigen::Vector3d(target[0], target[1], target[2]);
    // Angles are measured about the up axis: the normal's horizontal part is the 0 deg direction.
    const Eigen::Vector3d u = Eigen::Vector3d(up[0], up[1], up[2]).normalized();
    const Eigen::Vector3d n(normal[0], normal[1], normal[2]);
    bucket_normal_ = (n - n.dot(u) * u).normalized();
    bucket_right_ = u.cross(bucket_normal_).normalized();
    if (!bucket_normal_.allFinite() || !bucket_right_.allFinite()) {
      throw std::invalid_argument("node '" + fully_qualified_name() + "': bucket_normal and bucket_up must be non-zero and not parallel");
    }
    caster_ = std::make_unique<sim_rig::RayCaster>(sim_rig::load_scene(scene_file));
    std::string source = content_file;
    if (!bim_file.empty()) {
      source = rt::resolve_share_path(bim_file);
      for (const auto& p : bim::load_bim_model_file(source).planned.points) {
        planned_.push_back(p.position_m);
        planned_surface_.push_back(p.surface);
      }
    } else {
      for (const auto& item : projection_planar::load_content(content_file).items) {
        for (const auto& c : item.corners_world_m) planned_.push_back(c);
      }
      planned_surface_.assign(planned_.size(), "");
    }
    logger().info("evaluating %zu planned points of %s against %s", planned_.size(), source.c_str(), scene_file.c_str());

    error_pub_ = create_publisher<mpar_msgs::msg::ProjectionError>("evaluation/projection_error", rt::QoS().keep_last(10));
    given_sub_ = create_subscription<sensor_msgs::msg::CameraInfo>(
        "projector/camera_info", rt::QoS::transient_local(), [this](const std::shared_ptr<const sensor_msgs::msg::CameraInfo>& m) {
          std::lock_guard<std::mutex> l(mutex_);
          given_ = intrinsics(*m);
        });
    true_info_sub_ = create_subscription<sensor_msgs::msg::CameraInfo>(
        "ground_truth/projector/camera_info", rt::QoS().keep_last(50),
        [this](const std::shared_ptr<const sensor_msgs::msg::CameraInfo>& m) {
          std::lock_guard<std::mutex> l(mutex_);
          truth_[rt::Time::from_msg(m->header().stamp()).ns].K = intrinsics(*m);
          drain();
        });
    tf_sub_ = create_subscription<tf2_msgs::msg::TFMessage>("tf", rt::QoS().keep_last(200),
                                                            [this](const std::shared_ptr<const tf2_msgs::msg::TFMessage>& m) {
                                                              std::lock_guard<std::mutex> l(mutex_);
                                                              for (const auto& t : m->transforms()) on_transform(t);
                                                              drain();
                                                            });
    status_sub_ = create_subscription<mpar_msgs::msg::ProjectionStatus>(
        "projection/status", rt::QoS().keep_last(50), [this](const std::shared_ptr<const mpar_msgs::msg::ProjectionStatus>& m) {
          std::lock_guard<std::mutex> l(mutex_);
          ++(m->projecting() ? frames_with_content_ : frames_fail_safe_);
        });
    for (std::size_t i = 0; i < methods_.size(); ++i) {
      tracking_subs_.push_back(create_subscription<mpar_msgs::msg::TrackingStatus>(
          methods_[i], rt::QoS().keep_last(50), [this, i](const std::shared_ptr<const mpar_msgs::msg::TrackingStatus>& m) {
            std::lock_guard<std::mutex> l(mutex_);
            pending_.emplace_back(i, m);
            drain();
          }));
    }
    if (!output_dir_.empty()) {
      if (mkdir(output_dir_.c_str(), 0755) != 0 && errno != EEXIST) {
        throw std::runtime_error("output_dir '" + output_dir_ + "': " + std::strerror(errno));
      }
      image_sub_ = create_subscription<sensor_msgs::msg::Image>("camera/image_raw", rt::QoS::sensor_data(),
                                                                [this](const std::shared_ptr<const sensor_msgs::msg::Image>& m) {
                                                                  save_png(*m, "camera", camera_count_++);
                                                                });
      projector_sub_ = create_subscription<sensor_msgs::msg::Image>("projector/image", rt::QoS().keep_last(2),
                                                                    [this](const std::shared_ptr<const sensor_msgs::msg::Image>& m) {
                                                                      save_png(*m, "projector", projector_count_++);
                                                                    });
    }
    started_ns_ = rt::steady_now_ns();
  }

  ~ProjectionEvaluatorComponent() override {
    std::lock_guard<std::mutex> l(mutex_);
    if (!reported_) report();
  }

 private:
  struct Truth {
    std::optional<render::PinholeIntrinsics> K;
    std::optional<Eigen::Isometry3d> T_world_projector, T_world_camera;
  };

  void on_transform(const geometry_msgs::msg::TransformStamped& t) {
    if (t.header().frame_id() != world_frame_) return;
    auto& truth = truth_[rt::Time::from_msg(t.header().stamp()).ns];
    if (t.child_frame_id() == gt_projector_frame_) truth.T_world_projector = conv::from_transform_msg(t.transform());
    if (t.child_frame_id() == gt_camera_frame_) truth.T_world_camera = conv::from_transform_msg(t.transform());
  }

  // Evaluates every tracking result whose ground truth is complete.
  void drain() {
    for (auto it = pending_.begin(); it != pending_.end();) {
      const auto& [method, msg] = *it;
      const std::int64_t stamp = rt::Time::from_msg(msg->header().stamp()).ns;
      auto t = truth_.find(stamp);
      if (!given_ || t == truth_.end() || !t->second.K || !t->second.T_world_projector || !t->second.T_world_camera) {
        ++it;
        continue;
      }
      evaluate(methods_[method], *msg, t->second);
      it = pending_.erase(it);
    }
    // Ground truth older than anything still pending is not needed any more.
    while (truth_.size() > 400) truth_.erase(truth_.begin());
    while (pending_.size() > 400) pending_.erase(pending_.begin());
  }

  void evaluate(const std::string& method, const mpar_msgs::msg::TrackingStatus& m, const Truth& truth) {
    ++results_[method].frames;
    if (m.state() == 2) {
      ++results_[method].lost;
      return;
    }
    const Eigen::Isometry3d T_est = conv::from_pose_msg(m.world_projector());
    const auto points = evaluate_points(*caster_, *given_, T_est, *truth.K, *truth.T_world_projector, planned_);
    // Buckets: distance of the true projector from the sweep's target, and its viewing angle
    // about the sweep's up axis (experiment 3: the board origin and its vertical axis).
    const Eigen::Vector3d p = truth.T_world_projector->translation() - bucket_target_;
    const Eigen::Vector3d view = truth.T_world_projector->linear().col(2);
    const double distance_cm = 10.0 * std::round(10.0 * p.norm());
    double angle_deg = 5.0 * std::round(std::atan2(-view.dot(bucket_right_), -view.dot(bucket_normal_)) * 180.0 / M_PI / 5.0);
    if (angle_deg == 0.0) angle_deg = 0.0;  // no "-0deg" bucket
    char dist[32], ang[32];
    std::snprintf(dist, sizeof dist, "%.0fcm", distance_cm);
    std::snprintf(ang, sizeof ang, "%+.0fdeg", angle_deg);
    auto msg = std::make_unique<mpar_msgs::msg::ProjectionError>();
    msg->header(m.header());
    std::vector<double> errs;
    for (std::size_t i = 0; i < points.size(); ++i) {
      const auto& e = points[i];
      if (!e.in_frame || !e.landed_world || !e.visible) continue;
      table_.add(method, "all", "all", e.error_m);
      if (!planned_surface_[i].empty()) table_.add(method, "plane", planned_surface_[i], e.error_m);
      table_.add(method, "distance", dist, e.error_m);
      table_.add(method, "angle", ang, e.error_m);
      errs.push_back(e.error_m);
      geometry_msgs::msg::Point planned, landed;
      planned.x(e.planned_world.x());
      planned.y(e.planned_world.y());
      planned.z(e.planned_world.z());
      landed.x(e.landed_world->x());
      landed.y(e.landed_world->y());
      landed.z(e.landed_world->z());
      msg->planned().push_back(planned);
      msg->landed().push_back(landed);
      msg->error_m().push_back(e.error_m);
    }
    msg->median_m(percentile(errs, 0.5));
    msg->p95_m(percentile(errs, 0.95));
    last_median_mm_[method] = 1e3 * msg->median_m();
    error_pub_->publish(std::move(msg));

    const std::int64_t now_ns = rt::steady_now_ns();
    if (status_period_s_ > 0 && static_cast<double>(now_ns - last_status_ns_) * 1e-9 >= status_period_s_) {
      last_status_ns_ = now_ns;
      std::string line;
      for (const auto& [name, r] : results_) {
        char part[160];
        std::snprintf(part, sizeof part, "%s: %llu frames, %llu lost, median %.2f mm  ", name.c_str(),
                      static_cast<unsigned long long>(r.frames), static_cast<unsigned long long>(r.lost),
                      last_median_mm_[name]);
        line += part;
      }
      std::fprintf(stderr, "\r[evaluator] t=%.1fs %s %s", static_cast<double>(now_ns - started_ns_) * 1e-9, dist, line.c_str());
    }
    if (frames_ > 0 && results_[methods_.front()].frames >= static_cast<std::uint64_t>(frames_) && !reported_) {
      report();
      if (shutdown_when_done_) rt::request_shutdown();
    }
  }

  void report() {
    reported_ = true;
    std::fprintf(stderr, "\n");
    std::printf("\nProjection error at the content corners (simulator ground truth)\n%s", table_.format().c_str());
    for (const auto& [name, r] : results_) {
      const auto s = table_.summary(name);
      std::printf("%s: %llu frames evaluated, %llu lost; median %.2f mm, p95 %.2f mm\n", name.c_str(),
                  static_cast<unsigned long long>(r.frames), static_cast<unsigned long long>(r.lost),
                  s ? 1e3 * s->first : NAN, s ? 1e3 * s->second : NAN);
    }
    std::printf("projector: %llu frames with content, %llu fail-safe frames\n",
                static_cast<unsigned long long>(frames_with_content_), static_cast<unsigned long long>(frames_fail_safe_));
    std::fflush(stdout);
    if (!csv_file_.empty() && mkdir_parent(csv_file_)) {
      std::ofstream(csv_file_) << table_.csv() << "projector,frames,content," << frames_with_content_ << ",0,0,0\n"
                               << "projector,frames,fail_safe," << frames_fail_safe_ << ",0,0,0\n";
      std::printf("CSV written to %s\n", csv_file_.c_str());
    }
  }

  static bool mkdir_parent(const std::string& file) {
    const auto slash = file.rfind('/');
    if (slash == std::string::npos) return true;
    const std::string dir = file.substr(0, slash);
    return mkdir(dir.c_str(), 0755) == 0 || errno == EEXIST;
  }

  void save_png(const sensor_msgs::msg::Image& m, const char* what, std::uint64_t index) {
    if (png_every_n_ <= 0 || index % static_cast<std::uint64_t>(png_every_n_) != 0) return;
    char name[128];
    std::snprintf(name, sizeof name, "/%s_%06llu.png", what, static_cast<unsigned long long>(index));
    cv::imwrite(output_dir_ + name, conv::view(m));
  }

  struct Counts {
    std::uint64_t frames = 0, lost = 0;
  };
  std::vector<std::string> methods_;
  std::string world_frame_, gt_projector_frame_, gt_camera_frame_, csv_file_, output_dir_;
  std::int64_t frames_ = 0, png_every_n_ = 60;
  double status_period_s_ = 1.0;
  bool shutdown_when_done_ = true;
  std::unique_ptr<sim_rig::RayCaster> caster_;
  std::vector<Eigen::Vector3d> planned_;
  std::vector<std::string> planned_surface_;  // model mesh each planned point lies on ("" = none)
  Eigen::Vector3d bucket_target_, bucket_normal_, bucket_right_;

  std::mutex mutex_;
  std::optional<render::PinholeIntrinsics> given_;
  std::map<std::int64_t, Truth> truth_;
  std::vector<std::pair<std::size_t, std::shared_ptr<const mpar_msgs::msg::TrackingStatus>>> pending_;
  std::map<std::string, Counts> results_;
  std::map<std::string, double> last_median_mm_;
  ErrorTable table_;
  bool reported_ = false;
  std::int64_t started_ns_ = 0, last_status_ns_ = 0;
  std::atomic<std::uint64_t> camera_count_{0}, projector_count_{0};
  std::uint64_t frames_with_content_ = 0, frames_fail_safe_ = 0;

  std::shared_ptr<rt::Publisher<mpar_msgs::msg::ProjectionError>> error_pub_;
  std::shared_ptr<rt::Subscription<sensor_msgs::msg::CameraInfo>> given_sub_, true_info_sub_;
  std::shared_ptr<rt::Subscription<tf2_msgs::msg::TFMessage>> tf_sub_;
  std::vector<std::shared_ptr<rt::Subscription<mpar_msgs::msg::TrackingStatus>>> tracking_subs_;
  std::shared_ptr<rt::Subscription<sensor_msgs::msg::Image>> image_sub_, projector_sub_;
  std::shared_ptr<rt::Subscription<mpar_msgs::msg::ProjectionStatus>> status_sub_;
};

}  // namespace mpar::projection_evaluator

MPAR_REGISTER_COMPONENT(mpar::projection_evaluator::ProjectionEvaluatorComponent)
