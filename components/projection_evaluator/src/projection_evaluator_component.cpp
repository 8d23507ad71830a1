// SPDX-License-Identifier: Apache-2.0
// projection_evaluator component: the topic adapter of the evaluator core (evaluator.hpp). It
// converts the simulator's ground truth and the tracking results to core types, publishes each
// frame's projection error, prints the core's status line and final report, writes its CSV and
// PNG snapshots, and ends the run after `frames` results. Beside it, the photon-time scoring
// (photon_evaluator.hpp): the simulator's shown projector frames paired with the projection
// node's frame timing, its table printed with the report and photon_error.csv in output_dir.
#include <sys/stat.h>

#include <atomic>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <deque>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <optional>

#include <opencv2/imgcodecs.hpp>

#include <mpar/bim_model/bim_model_file.hpp>
#include <mpar/conversions/geometry.hpp>
#include <mpar/conversions/image.hpp>
#include <mpar/msgs/mpar_msgs/ProjectionError.hpp>
#include <mpar/msgs/mpar_msgs/ProjectionStatus.hpp>
#include <mpar/msgs/mpar_msgs/ProjectorFrameTiming.hpp>
#include <mpar/msgs/mpar_msgs/ProjectorShown.hpp>
#include <mpar/msgs/mpar_msgs/TrackingStatus.hpp>
#include <mpar/msgs/sensor_msgs/CameraInfo.hpp>
#include <mpar/msgs/sensor_msgs/Image.hpp>
#include <mpar/msgs/tf2_msgs/TFMessage.hpp>
#include <mpar/node_common/settings_parameters.hpp>
#include <mpar/projection_evaluator/evaluator.hpp>
#include <mpar/projection_evaluator/photon_evaluator.hpp>
#include <mpar/projection_evaluator/run_settings.hpp>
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

namespace timing_constants = mpar_msgs::msg::ProjectorFrameTiming_Constants;

// An unknown source (a newer sender) is scored as unpredicted.
PredictionSource prediction_source(std::uint8_t source) {
  switch (source) {
    case timing_constants::SOURCE_VISION: return PredictionSource::vision;
    case timing_constants::SOURCE_ODOMETRY: return PredictionSource::odometry;
    default: return PredictionSource::none;
  }
}

double seconds(const builtin_interfaces::msg::Time& t) { return static_cast<double>(rt::Time::from_msg(t).ns) * 1e-9; }

geometry_msgs::msg::Point point_msg(const Eigen::Vector3d& p) {
  geometry_msgs::msg::Point m;
  m.x(p.x());
  m.y(p.y());
  m.z(p.z());
  return m;
}

}  // namespace

class ProjectionEvaluatorComponent : public rt::Node {
 public:
  explicit ProjectionEvaluatorComponent(const rt::NodeOptions& options)
      : rt::Node(options),
        run_settings_(*this, run_parameters()),
        evaluator_settings_(*this, evaluator_parameters()),
        bucket_settings_(*this, bucket_parameters(), "bucket_"),
        photon_settings_(*this, photon_parameters(), "photon_"),
        schedule_(run_settings_.current()) {
    // The status period and the snapshot interval change while running (live() in the table);
    // the evaluator's and the buckets' settings are all restart-only.
    run_settings_.on_change([this](const RunSettings& s) {
      std::lock_guard<std::mutex> l(mutex_);
      schedule_.update_live_settings(s);
    });
    const RunSettings run = run_settings_.current();
    const std::string scene_file = rt::resolve_share_path(run.scene_file);
    const std::string content_file = rt::resolve_share_path(run.content_file);
    EvaluatorSettings settings = evaluator_settings_.current();
    settings.buckets = bucket_settings_.current();
    methods_ = settings.methods;
    world_frame_ = settings.truth_frames.world_frame;

    std::vector<PlannedPoint> planned;
    std::string source = content_file;
    if (!run.bim_file.empty()) {
      source = rt::resolve_share_path(run.bim_file);
      for (const auto& p : bim::load_bim_model_file(source).planned.points)
        planned.push_back({p.position_m, p.surface});
    } else {
      for (const auto& item : projection_planar::load_content(content_file).items) {
        for (const auto& c : item.corners_world_m) planned.push_back({c, ""});
      }
    }
    const std::size_t planned_count = planned.size();
    std::vector<Eigen::Vector3d> planned_world_m;
    for (const auto& p : planned) planned_world_m.push_back(p.position_world_m);
    try {
      const sim_rig::SceneDescription scene = sim_rig::load_scene(scene_file);
      evaluator_ = std::make_unique<Evaluator>(std::move(settings), sim_rig::RayCaster(scene), std::move(planned));
      const PhotonSettings photon_settings = photon_settings_.current();
      max_shown_waiting_ = static_cast<std::size_t>(photon_settings.max_buffered_frames);
      photon_ =
          std::make_unique<PhotonEvaluator>(photon_settings, sim_rig::RayCaster(scene), std::move(planned_world_m));
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument("node '" + fully_qualified_name() + "': " + e.what());
    }
    logger().info("evaluating %zu planned points of %s against %s", planned_count, source.c_str(), scene_file.c_str());

    error_pub_ =
        create_publisher<mpar_msgs::msg::ProjectionError>("evaluation/projection_error", rt::QoS().keep_last(10));
    photon_error_pub_ =
        create_publisher<mpar_msgs::msg::ProjectionError>("evaluation/photon_error", rt::QoS().keep_last(10));
    given_sub_ = create_subscription<sensor_msgs::msg::CameraInfo>(
        "projector/camera_info", rt::QoS::transient_local(),
        [this](const std::shared_ptr<const sensor_msgs::msg::CameraInfo>& m) {
          std::lock_guard<std::mutex> l(mutex_);
          K_given_ = intrinsics(*m);
          evaluator_->set_given_intrinsics(*K_given_);
          photon_->set_given_intrinsics(*K_given_);
          add_waiting_shown();
          drain_photon();
        });
    true_info_sub_ = create_subscription<sensor_msgs::msg::CameraInfo>(
        "ground_truth/projector/camera_info", rt::QoS().keep_last(50),
        [this](const std::shared_ptr<const sensor_msgs::msg::CameraInfo>& m) {
          std::lock_guard<std::mutex> l(mutex_);
          K_true_last_ = intrinsics(*m);
          add_waiting_shown();
          evaluator_->add_true_projector_intrinsics(rt::Time::from_msg(m->header().stamp()).ns, *K_true_last_);
          drain();
        });
    tf_sub_ = create_subscription<tf2_msgs::msg::TFMessage>(
        "tf", rt::QoS().keep_last(200), [this](const std::shared_ptr<const tf2_msgs::msg::TFMessage>& m) {
          std::lock_guard<std::mutex> l(mutex_);
          for (const auto& t : m->transforms()) {
            evaluator_->add_true_transform(rt::Time::from_msg(t.header().stamp()).ns, t.header().frame_id(),
                                           t.child_frame_id(), conv::from_transform_msg(t.transform()));
          }
          drain();
        });
    status_sub_ = create_subscription<mpar_msgs::msg::ProjectionStatus>(
        "projection/status", rt::QoS().keep_last(50),
        [this](const std::shared_ptr<const mpar_msgs::msg::ProjectionStatus>& m) {
          std::lock_guard<std::mutex> l(mutex_);
          evaluator_->count_projector_frame(m->projecting());
        });
    shown_sub_ = create_subscription<mpar_msgs::msg::ProjectorShown>(
        "ground_truth/projector/shown", rt::QoS().keep_last(50),
        [this](const std::shared_ptr<const mpar_msgs::msg::ProjectorShown>& m) {
          std::lock_guard<std::mutex> l(mutex_);
          shown_waiting_.push_back(m);
          add_waiting_shown();
          drain_photon();
        });
    timing_sub_ = create_subscription<mpar_msgs::msg::ProjectorFrameTiming>(
        "projection/frame_timing", rt::QoS().keep_last(50),
        [this](const std::shared_ptr<const mpar_msgs::msg::ProjectorFrameTiming>& m) {
          std::lock_guard<std::mutex> l(mutex_);
          FrameTiming t;
          t.stamp_ns = rt::Time::from_msg(m->header().stamp()).ns;
          t.content = m->content();
          t.photon_time_s = seconds(m->photon_time());
          t.T_world_projector_used = conv::from_pose_msg(m->world_projector());
          t.source = prediction_source(m->source());
          t.prediction_horizon_s = m->prediction_horizon_s();
          photon_->add_timing(std::move(t));
          drain_photon();
        });
    for (const auto& method : methods_) {
      tracking_subs_.push_back(create_subscription<mpar_msgs::msg::TrackingStatus>(
          method, rt::QoS().keep_last(50),
          [this, method](const std::shared_ptr<const mpar_msgs::msg::TrackingStatus>& m) {
            std::lock_guard<std::mutex> l(mutex_);
            TrackingSample s;
            s.method = method;
            s.stamp_ns = rt::Time::from_msg(m->header().stamp()).ns;
            s.frame_id = m->header().frame_id();
            s.lost = m->state() == mpar_msgs::msg::TrackingStatus_Constants::STATE_LOST;
            if (!s.lost) s.T_world_projector_estimated = conv::from_pose_msg(m->world_projector());
            evaluator_->add_tracking(std::move(s));
            drain();
          }));
    }
    if (!run.output_dir.empty()) {
      // Parents too (mkdir -p): side-by-side evaluators write into sub-folders of one run folder.
      std::error_code ec;
      std::filesystem::create_directories(run.output_dir, ec);
      if (ec) {
        throw std::runtime_error("output_dir '" + run.output_dir + "': " + ec.message());
      }
      image_sub_ = create_subscription<sensor_msgs::msg::Image>(
          "camera/image_raw", rt::QoS::sensor_data(),
          [this](const std::shared_ptr<const sensor_msgs::msg::Image>& m) { save_png(*m, "camera", camera_count_++); });
      projector_sub_ = create_subscription<sensor_msgs::msg::Image>(
          "projector/image", rt::QoS().keep_last(2), [this](const std::shared_ptr<const sensor_msgs::msg::Image>& m) {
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
  // Hands the waiting shown frames to the core once a projector calibration is known; until then
  // they wait (at most photon_max_buffered_frames, the oldest dropped). Called under mutex_.
  void add_waiting_shown() {
    const auto& base = K_true_last_ ? K_true_last_ : K_given_;
    if (!base) {
      while (shown_waiting_.size() > max_shown_waiting_) {
        shown_waiting_.pop_front();
        ++shown_without_calibration_;
      }
      return;
    }
    for (const auto& m : shown_waiting_) photon_->add_shown(shown_frame(*m, *base));
    shown_waiting_.clear();
  }

  // The simulator's shown frame in core types. Its principal point and image size are those of
  // `base`: the newest true projector calibration (the message carries the focal lengths only,
  // which drift), before any arrived the given one.
  static ShownFrame shown_frame(const mpar_msgs::msg::ProjectorShown& m, const render::PinholeIntrinsics& base) {
    ShownFrame f;
    f.stamp_ns = rt::Time::from_msg(m.header().stamp()).ns;
    f.shown_from_s = seconds(m.shown_from());
    f.shown_until_s = seconds(m.shown_until());
    f.phase = m.phase();
    for (const auto& t : m.sample_times()) f.sample_times_s.push_back(seconds(t));
    for (const auto& p : m.world_projector()) f.T_world_projector_true.push_back(conv::from_pose_msg(p));
    f.K_true = base;
    f.K_true.fx = m.fx_px();
    f.K_true.fy = m.fy_px();
    return f;
  }

  // Scores the shown frames paired now and publishes each measured one (landed = the mean over
  // its interval); the table is printed with the report. Called under mutex_.
  void drain_photon() {
    for (const auto& r : photon_->evaluate_ready()) {
      if (!r.outcome.ok()) continue;
      auto msg = std::make_unique<mpar_msgs::msg::ProjectionError>();
      msg->header().stamp(rt::Time{r.stamp_ns}.to_msg());
      msg->header().frame_id(world_frame_);
      for (const auto& e : r.points) {
        msg->planned().push_back(point_msg(e.planned_world_m));
        msg->landed().push_back(point_msg(e.mean_landed_world_m));
        msg->error_m().push_back(e.error_m);
      }
      msg->median_m(r.median_m);
      msg->p95_m(r.p95_m);
      photon_error_pub_->publish(std::move(msg));
    }
  }

  // Publishes every result the core could measure now, and ends the run after `frames`.
  // Called under mutex_.
  void drain() {
    for (const auto& r : evaluator_->evaluate_ready()) {
      if (r.outcome.ok()) publish(r);
      const std::int64_t now_ns = rt::steady_now_ns();
      if (schedule_.status_due(now_ns)) {
        std::fprintf(stderr, "\r%s", evaluator_->status_line(static_cast<double>(now_ns - started_ns_) * 1e-9).c_str());
      }
      if (!reported_ && schedule_.done(evaluator_->frames_evaluated(methods_.front()))) {
        report();
        if (schedule_.settings().shutdown_when_done) rt::request_shutdown();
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
    std::printf("%s", photon_->report().c_str());
    if (shown_without_calibration_ > 0) {
      std::printf("photon time: %llu shown frames dropped waiting for a projector calibration\n",
                  static_cast<unsigned long long>(shown_without_calibration_));
    }
    std::fflush(stdout);
    const std::string& dir = schedule_.settings().output_dir;
    if (!dir.empty() && photon_->frames_scored() > 0) {
      const std::string file = dir + "/photon_error.csv";
      std::ofstream(file) << photon_->frames_csv();
      std::printf("photon-time CSV written to %s\n", file.c_str());
    }
    const std::string& csv_file = schedule_.settings().csv_file;
    if (!csv_file.empty() && mkdir_parent(csv_file)) {
      std::ofstream(csv_file) << evaluator_->csv();
      std::printf("CSV written to %s\n", csv_file.c_str());
    }
  }

  static bool mkdir_parent(const std::string& file) {
    const auto slash = file.rfind('/');
    if (slash == std::string::npos) return true;
    const std::string dir = file.substr(0, slash);
    return mkdir(dir.c_str(), 0755) == 0 || errno == EEXIST;
  }

  void save_png(const sensor_msgs::msg::Image& m, const char* what, std::uint64_t index) {
    std::string dir;
    {
      std::lock_guard<std::mutex> l(mutex_);
      if (!schedule_.snapshot_due(index)) return;
      dir = schedule_.settings().output_dir;
    }
    char name[128];
    std::snprintf(name, sizeof name, "/%s_%06llu.png", what, static_cast<unsigned long long>(index));
    cv::imwrite(dir + name, conv::view(m));
  }

  node_common::SettingsParameters<RunSettings> run_settings_;
  node_common::SettingsParameters<EvaluatorSettings> evaluator_settings_;
  node_common::SettingsParameters<BucketSettings> bucket_settings_;
  node_common::SettingsParameters<PhotonSettings> photon_settings_;
  std::vector<std::string> methods_;
  std::string world_frame_;

  std::mutex mutex_;  // the subscriptions' threads, the parameter change and the destructor
  RunSchedule schedule_;
  std::unique_ptr<Evaluator> evaluator_;
  std::unique_ptr<PhotonEvaluator> photon_;
  std::optional<render::PinholeIntrinsics> K_given_, K_true_last_;
  std::deque<std::shared_ptr<const mpar_msgs::msg::ProjectorShown>> shown_waiting_;
  std::size_t max_shown_waiting_ = 0;
  std::uint64_t shown_without_calibration_ = 0;
  bool reported_ = false;
  std::int64_t started_ns_ = 0;
  std::atomic<std::uint64_t> camera_count_{0}, projector_count_{0};

  std::shared_ptr<rt::Publisher<mpar_msgs::msg::ProjectionError>> error_pub_, photon_error_pub_;
  std::shared_ptr<rt::Subscription<sensor_msgs::msg::CameraInfo>> given_sub_, true_info_sub_;
  std::shared_ptr<rt::Subscription<tf2_msgs::msg::TFMessage>> tf_sub_;
  std::vector<std::shared_ptr<rt::Subscription<mpar_msgs::msg::TrackingStatus>>> tracking_subs_;
  std::shared_ptr<rt::Subscription<sensor_msgs::msg::Image>> image_sub_, projector_sub_;
  std::shared_ptr<rt::Subscription<mpar_msgs::msg::ProjectionStatus>> status_sub_;
  std::shared_ptr<rt::Subscription<mpar_msgs::msg::ProjectorShown>> shown_sub_;
  std::shared_ptr<rt::Subscription<mpar_msgs::msg::ProjectorFrameTiming>> timing_sub_;
};

}  // namespace mpar::projection_evaluator

MPAR_REGISTER_COMPONENT(mpar::projection_evaluator::ProjectionEvaluatorComponent)
