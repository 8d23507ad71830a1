// projection_evaluator component: the topic adapter of the evaluator core (evaluator.hpp). It
// converts the simulator's ground truth and the tracking results to core types, publishes each
// frame's projection error, prints the core's status line and final report, writes its CSV and
// PNG snapshots, and ends the run after `frames` results.
#include <sys/stat.h>

#include <cerrno>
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
#include <mpar/projection_evaluator/evaluator.hpp>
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

geometry_msgs::msg::Point point_msg(const Eigen::Vector3d& p) {
  geometry_msgs::msg::Point m;
  m.x(p.x());
  m.y(p.y());
  m.z(p.z());
  return m;
}

Eigen::Vector3d vector3(const std::vector<double>& v) { return Eigen::Vector3d(v[0], v[1], v[2]); }

}  // namespace

class ProjectionEvaluatorComponent : public rt::Node {
 public:
  explicit ProjectionEvaluatorComponent(const rt::NodeOptions& options) : rt::Node(options) {
    const std::string scene_file = rt::resolve_share_path(declare_parameter<std::string>("scene_file", "params/scene_planar_wall.yaml"));
    const std::string content_file = rt::resolve_share_path(declare_parameter<std::string>("content_file", "params/content_planar.yaml"));
    EvaluatorSettings settings;
    settings.methods = declare_parameter<std::vector<std::string>>("tracking_topics", {"pose/tracking"});
    settings.truth_frames.world_frame = declare_parameter<std::string>("world_frame", "world");
    settings.truth_frames.projector_frame =
        declare_parameter<std::string>("ground_truth_projector_frame", "projector_optical_frame_gt");
    settings.truth_frames.camera_frame = declare_parameter<std::string>("ground_truth_camera_frame", "camera_optical_frame_gt");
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
    // The sweep's geometry, for the distance and angle tables (see BucketSettings).
    const auto target = declare_parameter<std::vector<double>>("bucket_target_m", {0.0, 0.0, 0.0});
    const auto normal = declare_parameter<std::vector<double>>("bucket_normal", {0.0, 0.0, 1.0});
    const auto up = declare_parameter<std::vector<double>>("bucket_up", {0.0, 1.0, 0.0});
    if (target.size() != 3 || normal.size() != 3 || up.size() != 3) {
      throw std::invalid_argument("node '" + fully_qualified_name() + "': bucket_target_m, bucket_normal and bucket_up take 3 numbers");
    }
    settings.buckets.target_world_m = vector3(target);
    settings.buckets.normal_world = vector3(normal);
    settings.buckets.up_world = vector3(up);
    methods_ = settings.methods;

    std::vector<PlannedPoint> planned;
    std::string source = content_file;
    if (!bim_file.empty()) {
      source = rt::resolve_share_path(bim_file);
      for (const auto& p : bim::load_bim_model_file(source).planned.points) planned.push_back({p.position_m, p.surface});
    } else {
      for (const auto& item : projection_planar::load_content(content_file).items) {
        for (const auto& c : item.corners_world_m) planned.push_back({c, ""});
      }
    }
    const std::size_t planned_count = planned.size();
    try {
      evaluator_ = std::make_unique<Evaluator>(std::move(settings), sim_rig::RayCaster(sim_rig::load_scene(scene_file)),
                                               std::move(planned));
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument("node '" + fully_qualified_name() + "': " + e.what());
    }
    logger().info("evaluating %zu planned points of %s against %s", planned_count, source.c_str(), scene_file.c_str());

    error_pub_ = create_publisher<mpar_msgs::msg::ProjectionError>("evaluation/projection_error", rt::QoS().keep_last(10));
    given_sub_ = create_subscription<sensor_msgs::msg::CameraInfo>(
        "projector/camera_info", rt::QoS::transient_local(), [this](const std::shared_ptr<const sensor_msgs::msg::CameraInfo>& m) {
          std::lock_guard<std::mutex> l(mutex_);
          evaluator_->set_given_intrinsics(intrinsics(*m));
        });
    true_info_sub_ = create_subscription<sensor_msgs::msg::CameraInfo>(
        "ground_truth/projector/camera_info", rt::QoS().keep_last(50),
        [this](const std::shared_ptr<const sensor_msgs::msg::CameraInfo>& m) {
          std::lock_guard<std::mutex> l(mutex_);
          evaluator_->add_true_projector_intrinsics(rt::Time::from_msg(m->header().stamp()).ns, intrinsics(*m));
          drain();
        });
    tf_sub_ = create_subscription<tf2_msgs::msg::TFMessage>(
        "tf", rt::QoS().keep_last(200), [this](const std::shared_ptr<const tf2_msgs::msg::TFMessage>& m) {
          std::lock_guard<std::mutex> l(mutex_);
          for (const auto& t : m->transforms()) {
            evaluator_->add_true_transform(rt::Time::from_msg(t.header().stamp()).ns, t.header().frame_id(), t.child_frame_id(),
                                           conv::from_transform_msg(t.transform()));
          }
          drain();
        });
    status_sub_ = create_subscription<mpar_msgs::msg::ProjectionStatus>(
        "projection/status", rt::QoS().keep_last(50), [this](const std::shared_ptr<const mpar_msgs::msg::ProjectionStatus>& m) {
          std::lock_guard<std::mutex> l(mutex_);
          evaluator_->count_projector_frame(m->projecting());
        });
    for (const auto& method : methods_) {
      tracking_subs_.push_back(create_subscription<mpar_msgs::msg::TrackingStatus>(
          method, rt::QoS().keep_last(50), [this, method](const std::shared_ptr<const mpar_msgs::msg::TrackingStatus>& m) {
            std::lock_guard<std::mutex> l(mutex_);
            TrackingSample s;
            s.method = method;
            s.stamp_ns = rt::Time::from_msg(m->header().stamp()).ns;
            s.frame_id = m->header().frame_id();
            s.lost = m->state() == 2;  // TrackingStatus LOST
            if (!s.lost) s.T_world_projector_estimated = conv::from_pose_msg(m->world_projector());
            evaluator_->add_tracking(std::move(s));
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
  // Publishes every result the core could evaluate now, and ends the run after `frames`.
  void drain() {
    for (const auto& r : evaluator_->evaluate_ready()) {
      if (!r.lost) publish(r);
      const std::int64_t now_ns = rt::steady_now_ns();
      if (status_period_s_ > 0 && static_cast<double>(now_ns - last_status_ns_) * 1e-9 >= status_period_s_) {
        last_status_ns_ = now_ns;
        std::fprintf(stderr, "\r%s", evaluator_->status_line(static_cast<double>(now_ns - started_ns_) * 1e-9).c_str());
      }
      if (frames_ > 0 && !reported_ && evaluator_->frames_evaluated(methods_.front()) >= static_cast<std::uint64_t>(frames_)) {
        report();
        if (shutdown_when_done_) rt::request_shutdown();
      }
    }
  }

  void publish(const FrameResult& r) {
    auto msg = std::make_unique<mpar_msgs::msg::ProjectionError>();
    msg->header().stamp(rt::Time{r.stamp_ns}.to_msg());
    msg->header().frame_id(r.frame_id);
    for (const auto& e : r.points) {
      msg->planned().push_back(point_msg(e.planned_world_m));
      msg->landed().push_back(point_msg(*e.landed_world_m));
      msg->error_m().push_back(e.error_m);
    }
    msg->median_m(r.median_m);
    msg->p95_m(r.p95_m);
    error_pub_->publish(std::move(msg));
  }

  void report() {
    reported_ = true;
    std::fprintf(stderr, "\n");
    std::printf("%s", evaluator_->report().c_str());
    std::fflush(stdout);
    if (!csv_file_.empty() && mkdir_parent(csv_file_)) {
      std::ofstream(csv_file_) << evaluator_->csv();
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

  std::vector<std::string> methods_;
  std::string csv_file_, output_dir_;
  std::int64_t frames_ = 0, png_every_n_ = 60;
  double status_period_s_ = 1.0;
  bool shutdown_when_done_ = true;

  std::mutex mutex_;
  std::unique_ptr<Evaluator> evaluator_;
  bool reported_ = false;
  std::int64_t started_ns_ = 0, last_status_ns_ = 0;
  std::atomic<std::uint64_t> camera_count_{0}, projector_count_{0};

  std::shared_ptr<rt::Publisher<mpar_msgs::msg::ProjectionError>> error_pub_;
  std::shared_ptr<rt::Subscription<sensor_msgs::msg::CameraInfo>> given_sub_, true_info_sub_;
  std::shared_ptr<rt::Subscription<tf2_msgs::msg::TFMessage>> tf_sub_;
  std::vector<std::shared_ptr<rt::Subscription<mpar_msgs::msg::TrackingStatus>>> tracking_subs_;
  std::shared_ptr<rt::Subscription<sensor_msgs::msg::Image>> image_sub_, projector_sub_;
  std::shared_ptr<rt::Subscription<mpar_msgs::msg::ProjectionStatus>> status_sub_;
};

}  // namespace mpar::projection_evaluator

MPAR_REGISTER_COMPONENT(mpar::projection_evaluator::ProjectionEvaluatorComponent)
