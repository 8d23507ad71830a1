// SPDX-License-Identifier: Apache-2.0
// projection_check component (issue 14): sits between the projection generator and the projector.
// Content frames (projection/content) pass through to projector/image untouched; a check replaces
// content by a dark reference until a camera frame has shown it, then by the verification marks
// (drawn for the frame's tracked pose with the calibration in force) until one has shown them. The camera frames that
// show them are measured (the core's measure_check), published on projection_check/errors and written to the CSV; with
// `correction` the corrector turns the marks into a corrected projector calibration, published as
// correction/projector/camera_info and correction/tf_static (tf_static with camera -> projector
// replaced) for the pose and projection nodes to use.
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <mutex>
#include <optional>

#include <opencv2/imgproc.hpp>

#include <mpar/bim_model/bim_model_file.hpp>
#include <mpar/conversions/geometry.hpp>
#include <mpar/conversions/image.hpp>
#include <mpar/msgs/apriltag_msgs/AprilTagDetectionArray.hpp>
#include <mpar/msgs/mpar_msgs/ProjectionCheck.hpp>
#include <mpar/msgs/mpar_msgs/ProjectorCorrection.hpp>
#include <mpar/msgs/mpar_msgs/TrackingStatus.hpp>
#include <mpar/msgs/sensor_msgs/CameraInfo.hpp>
#include <mpar/msgs/sensor_msgs/Image.hpp>
#include <mpar/msgs/std_msgs/Header.hpp>
#include <mpar/msgs/tf2_msgs/TFMessage.hpp>
#include <mpar/node_common/camera_info_msg.hpp>
#include <mpar/node_common/limited_log.hpp>
#include <mpar/node_common/settings_parameters.hpp>
#include <mpar/planar_pose/rig_extrinsics.hpp>
#include <mpar/projection_check/check_measurement.hpp>
#include <mpar/projection_check/check_sequencer.hpp>
#include <mpar/projection_correction/correction.hpp>
#include <mpar/projection_report/check_csv.hpp>
#include <mpar/projection_report/report.hpp>
#include <mpar/runtime/component.hpp>
#include <mpar/runtime/node.hpp>

namespace mpar::projection_check {
namespace {

namespace pc = projection_correction;
using ImageMsg = sensor_msgs::msg::Image;

struct PoseSample {
  bool ok = false;  // OK or DEGRADED: the poses are to be used
  Eigen::Isometry3d T_world_camera = Eigen::Isometry3d::Identity();
};

// Keeps the newest `n` entries of a stamp-keyed map.
template <class V>
void trim(std::map<std::int64_t, V>& m, std::size_t n) {
  while (m.size() > n) m.erase(m.begin());
}

bool same_calibration(const pc::ProjectorCalibration& a, const pc::ProjectorCalibration& b) {
  return a.fx_px == b.fx_px && a.fy_px == b.fy_px && a.cx_px == b.cx_px && a.cy_px == b.cy_px &&
         a.T_camera_projector.matrix() == b.T_camera_projector.matrix();
}

PinholePx pinhole_of(const pc::ProjectorCalibration& c) { return {c.fx_px, c.fy_px, c.cx_px, c.cy_px}; }

std::uint8_t correction_state_constant(pc::CorrectorState s) {
  namespace C = mpar_msgs::msg::ProjectorCorrection_Constants;
  switch (s) {
    case pc::CorrectorState::collecting: return C::STATE_COLLECTING;
    case pc::CorrectorState::verifying: return C::STATE_VERIFYING;
    case pc::CorrectorState::accepted: return C::STATE_ACCEPTED;
    case pc::CorrectorState::rolled_back: return C::STATE_ROLLED_BACK;
  }
  return C::STATE_COLLECTING;
}

}  // namespace

class ProjectionCheckComponent : public rt::Node {
 public:
  explicit ProjectionCheckComponent(const rt::NodeOptions& options)
      : rt::Node(options),
        node_settings_(*this, check_node_parameters()),
        schedule_settings_(*this, check_schedule_parameters(), "schedule."),
        detection_settings_(*this, detection_parameters(), "detection."),
        mapping_settings_(*this, world_mapping_parameters(), "mapping."),
        tag_detector_settings_(*this, apriltag::detector_parameters(), "tag_detector."),
        corrector_settings_(*this, pc::corrector_parameters(), "correction."),
        settings_(node_settings_.current()),
        sequencer_(schedule_settings_.current()) {
    surfaces_ = load_check_surfaces(rt::resolve_share_path(settings_.surfaces_file));
    bool homography = false;
    for (const auto& s : surfaces_) homography = homography || s.mapping == SurfaceMapping::homography;
    if (homography) tag_map_ = planar_pose::load_tag_map(rt::resolve_share_path(settings_.tag_map_file));
    needs_detections_ = homography;
    if (!settings_.bim_file.empty()) {
      const bim::BimModelFile file = bim::load_bim_model_file(rt::resolve_share_path(settings_.bim_file));
      for (const render::Mesh& mesh : bim::load_bim_model(file.model).meshes) {
        Occluder o;
        o.name = mesh.name;
        for (std::uint32_t i : mesh.indices) o.triangle_corners_m.push_back(mesh.positions_m[i].cast<double>());
        occluders_.push_back(std::move(o));
      }
    }
    measure_.detection = detection_settings_.current();
    measure_.mapping = mapping_settings_.current();
    measure_.tag_detector = tag_detector_settings_.current();
    measure_.max_motion_mm = settings_.max_motion_mm;
    measure_.max_motion_deg = settings_.max_motion_deg;
    for (const auto& s : surfaces_) {
      if (s.has_tag && s.tag.enabled)
        tag_detectors_[s.name] = std::make_unique<ProjectedTagDetector>(s.tag, measure_.tag_detector);
    }
    if (!settings_.csv_file.empty()) {
      const std::filesystem::path dir = std::filesystem::path(settings_.csv_file).parent_path();
      std::error_code ec;
      if (!dir.empty()) std::filesystem::create_directories(dir, ec);
      csv_.open(settings_.csv_file, std::ios::trunc);
      if (!csv_) throw std::invalid_argument("csv_file '" + settings_.csv_file + "': cannot be written");
      csv_ << csv_header() << std::flush;
    }
    if (!settings_.projector_info_file.empty()) {
      const planar_pose::CameraInfo c =
          planar_pose::load_camera_info(rt::resolve_share_path(settings_.projector_info_file));
      c.validate(settings_.projector_info_file);
      use_projector(c, node_common::to_camera_info_msg(c, settings_.projector_frame));
    }
    if (!settings_.extrinsics_file.empty()) {
      given_.T_camera_projector =
          planar_pose::load_rig_extrinsics(rt::resolve_share_path(settings_.extrinsics_file)).T_parent_child;
      have_extrinsics_ = true;
    }
    start_io();
    {
      std::lock_guard<std::mutex> lock(mutex_);
      start_correction();
    }
    logger().info("checking %zu surface(s) from %s; run '%s'%s%s", surfaces_.size(), settings_.surfaces_file.c_str(),
                  settings_.run_label.c_str(), settings_.correction ? ", correcting" : "",
                  settings_.ground_truth ? ", with ground truth" : "");
  }

 public:
  // The run's report comes from the CSV as written (the same file a user would hand to
  // mpar_projection_report), when the node stops.
  ~ProjectionCheckComponent() override {
    if (settings_.report_dir.empty() || settings_.csv_file.empty()) return;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      if (pending_) try_measure();
      if (pending_) expire_pending();  // the last check is reported, not lost
      csv_.close();
    }
    try {
      const std::int64_t t0 = rt::steady_now_ns();
      const auto rows = projection_report::read_check_csv(settings_.csv_file);
      const projection_report::ReportSettings report_settings;
      const auto report = projection_report::build_report(rows, report_settings);
      const auto files = projection_report::write_report(report, rows, report_settings, settings_.report_dir);
      logger().info("report: %s/%s (%zu figures, %zu rows) in %.2f s", settings_.report_dir.c_str(),
                    files.index.c_str(), files.figures.size(), rows.size(),
                    static_cast<double>(rt::steady_now_ns() - t0) * 1e-9);
    } catch (const std::exception& e) {
      logger().error("report not written to %s: %s", settings_.report_dir.c_str(), e.what());
    }
  }

 private:
  struct Pending {
    cv::Mat marks, reference;
    std::int64_t stamp_ns = 0, reference_stamp_ns = 0;
    CheckDrawing drawing;
    Eigen::Isometry3d T_world_camera_drawn = Eigen::Isometry3d::Identity();
    pc::ProjectorCalibration calibration;
    std::int64_t deadline_steady_ns = 0;
  };

  void start_io() {
    projector_pub_ = create_publisher<ImageMsg>("projector/image", rt::QoS().keep_last(2));
    errors_pub_ = create_publisher<mpar_msgs::msg::ProjectionCheck>("projection_check/errors", rt::QoS().keep_last(10));
    correction_pub_ =
        create_publisher<mpar_msgs::msg::ProjectorCorrection>("projection_check/correction", rt::QoS().keep_last(10));
    // The calibration in force, for the projection nodes (the given one unless corrected).
    corrected_info_pub_ = create_publisher<sensor_msgs::msg::CameraInfo>("correction/projector/camera_info",
                                                                         rt::QoS::transient_local().keep_last(1));
    corrected_tf_pub_ =
        create_publisher<tf2_msgs::msg::TFMessage>("correction/tf_static", rt::QoS::transient_local().keep_last(1));
    content_sub_ = create_subscription<ImageMsg>("projection/content", rt::QoS().keep_last(2),
                                                 [this](const std::shared_ptr<const ImageMsg>& m) { on_content(m); });
    pose_sub_ = create_subscription<mpar_msgs::msg::TrackingStatus>(
        "pose/tracking", rt::QoS().keep_last(20),
        [this](const std::shared_ptr<const mpar_msgs::msg::TrackingStatus>& m) { on_pose(*m); });
    projector_info_sub_ = create_subscription<sensor_msgs::msg::CameraInfo>(
        "projector/camera_info", rt::QoS::transient_local(),
        [this](const std::shared_ptr<const sensor_msgs::msg::CameraInfo>& m) {
          const planar_pose::CameraInfo c = node_common::from_camera_info_msg(*m);
          c.validate("projector/camera_info");
          std::lock_guard<std::mutex> lock(mutex_);
          if (!settings_.projector_info_file.empty()) return;  // the file given as a parameter wins
          use_projector(c, *m);
          start_correction();
        });
    tf_static_sub_ = create_subscription<tf2_msgs::msg::TFMessage>(
        "tf_static", rt::QoS::transient_local().keep_last(10),
        [this](const std::shared_ptr<const tf2_msgs::msg::TFMessage>& m) {
          std::lock_guard<std::mutex> lock(mutex_);
          const bool from_file = !settings_.extrinsics_file.empty();
          bool others = false;
          for (const auto& t : m->transforms()) {
            if (t.header().frame_id() != settings_.camera_frame || t.child_frame_id() != settings_.projector_frame) {
              // Forwarded on correction/tf_static as they are (camera -> depth for the ICP tracker).
              static_transforms_[t.child_frame_id()] = t;
              others = true;
              continue;
            }
            const Eigen::Isometry3d T = conv::from_transform_msg(t.transform());
            if (!T.matrix().allFinite()) {
              warn_limited("tf_static", "tf_static %s -> %s is not finite: ignored", settings_.camera_frame.c_str(),
                           settings_.projector_frame.c_str());
              continue;
            }
            if (from_file) continue;  // the file given as a parameter wins
            given_.T_camera_projector = T;
            given_stamp_ = t.header().stamp();
            have_extrinsics_ = true;
          }
          start_correction();
          if (others && started_from_) publish_calibration(given_stamp_);
          if (others && !have_extrinsics_)
            warn_limited("tf_static", "tf_static has no %s -> %s (camera_frame, projector_frame): no calibration yet",
                         settings_.camera_frame.c_str(), settings_.projector_frame.c_str());
        });
    camera_info_sub_ = create_subscription<sensor_msgs::msg::CameraInfo>(
        "camera/camera_info", rt::QoS().keep_last(5),
        [this](const std::shared_ptr<const sensor_msgs::msg::CameraInfo>& m) {
          planar_pose::CameraInfo c = node_common::from_camera_info_msg(*m);
          c.validate("camera/camera_info");
          std::lock_guard<std::mutex> lock(mutex_);
          camera_ = std::move(c);
        });
    camera_sub_ = create_subscription<ImageMsg>("camera/image_raw", rt::QoS().keep_last(5),
                                                [this](const std::shared_ptr<const ImageMsg>& m) { on_camera(*m); });
    if (needs_detections_) {
      detections_sub_ = create_subscription<apriltag_msgs::msg::AprilTagDetectionArray>(
          "tags/detections", rt::QoS().keep_last(10),
          [this](const std::shared_ptr<const apriltag_msgs::msg::AprilTagDetectionArray>& m) { on_detections(*m); });
    }
    trigger_sub_ =
        create_subscription<std_msgs::msg::Header>("projection_check/trigger", rt::QoS().keep_last(5),
                                                   [this](const std::shared_ptr<const std_msgs::msg::Header>&) {
                                                     std::lock_guard<std::mutex> lock(mutex_);
                                                     sequencer_.request();
                                                   });
    if (settings_.ground_truth) {
      truth_tf_sub_ = create_subscription<tf2_msgs::msg::TFMessage>(
          "tf", rt::QoS().keep_last(100), [this](const std::shared_ptr<const tf2_msgs::msg::TFMessage>& m) {
            std::lock_guard<std::mutex> lock(mutex_);
            const std::string child = settings_.projector_frame + settings_.ground_truth_suffix;
            for (const auto& t : m->transforms()) {
              if (t.header().frame_id() != settings_.world_frame || t.child_frame_id() != child) continue;
              truth_pose_[rt::Time::from_msg(t.header().stamp()).ns] = conv::from_transform_msg(t.transform());
            }
            trim(truth_pose_, 200);
            try_measure();
          });
      truth_info_sub_ = create_subscription<sensor_msgs::msg::CameraInfo>(
          "ground_truth/projector/camera_info", rt::QoS().keep_last(50),
          [this](const std::shared_ptr<const sensor_msgs::msg::CameraInfo>& m) {
            const planar_pose::CameraInfo c = node_common::from_camera_info_msg(*m);
            std::lock_guard<std::mutex> lock(mutex_);
            truth_K_[rt::Time::from_msg(m->header().stamp()).ns] = {c.K(0, 0), c.K(1, 1), c.K(0, 2), c.K(1, 2)};
            trim(truth_K_, 200);
            try_measure();
          });
    }
    // A marks frame whose detections or pose never come is reported, not kept forever.
    expiry_timer_ = create_wall_timer(std::chrono::milliseconds(50), [this] {
      std::lock_guard<std::mutex> lock(mutex_);
      if (pending_ && rt::steady_now_ns() > pending_->deadline_steady_ns) expire_pending();
    });
  }

  void use_projector(const planar_pose::CameraInfo& c, const sensor_msgs::msg::CameraInfo& msg) {
    projector_info_msg_ = msg;
    given_.fx_px = c.K(0, 0);
    given_.fy_px = c.K(1, 1);
    given_.cx_px = c.K(0, 2);
    given_.cy_px = c.K(1, 2);
    projector_size_ = cv::Size(c.width_px, c.height_px);
    have_projector_info_ = true;
  }

  // Once both halves of the given calibration are known they are what the correction/ topics
  // carry, and the corrector starts from them; a correction then replaces them. A given
  // calibration that changes later restarts the corrector.
  void start_correction() {
    if (!have_projector_info_ || !have_extrinsics_) return;
    if (started_from_ && same_calibration(*started_from_, given_)) return;  // a repeat of the same
    started_from_ = given_;
    current_ = given_;
    if (settings_.correction) corrector_.emplace(given_, corrector_settings_.current());
    publish_calibration(projector_info_msg_.header().stamp());
  }

  void publish_calibration(const builtin_interfaces::msg::Time& stamp) {
    auto info = std::make_unique<sensor_msgs::msg::CameraInfo>(projector_info_msg_);
    std::array<double, 9> k = info->k();
    k[0] = current_.fx_px;
    k[4] = current_.fy_px;
    k[2] = current_.cx_px;
    k[5] = current_.cy_px;
    info->k(k);
    std::array<double, 12> p = info->p();
    p[0] = current_.fx_px;
    p[5] = current_.fy_px;
    p[2] = current_.cx_px;
    p[6] = current_.cy_px;
    info->p(p);
    corrected_info_pub_->publish(std::move(info));
    tf2_msgs::msg::TFMessage tf;
    for (const auto& [child, other] : static_transforms_) tf.transforms().push_back(other);
    geometry_msgs::msg::TransformStamped t;
    t.header().stamp(stamp);
    t.header().frame_id(settings_.camera_frame);
    t.child_frame_id(settings_.projector_frame);
    t.transform(conv::to_transform_msg(current_.T_camera_projector));
    tf.transforms().push_back(t);
    corrected_tf_pub_->publish(tf);
  }

  void on_content(const std::shared_ptr<const ImageMsg>& m) {
    std::lock_guard<std::mutex> lock(mutex_);
    const std::int64_t stamp = rt::Time::from_msg(m->header().stamp()).ns;
    if (held_content_) {
      if (rt::Time::from_msg(held_content_->header().stamp()).ns == stamp) {
        held_content_ = m;  // the same frame again (a watchdog or calibration republish): it replaces the held one
        return;
      }
      // A newer frame: the one held for its pose will not get it.
      sequencer_.abort("no tracked pose came for the frame the marks were to be drawn on");
      warn_limited("abort", "check dropped: %s", sequencer_.last_abort().c_str());
      projector_pub_->publish(held_content_);
      held_content_.reset();
    }
    if (!have_projector_info_ || !have_extrinsics_) {
      projector_pub_->publish(m);
      return;
    }
    const std::uint64_t abandoned = sequencer_.abandoned();
    const FrameChoice choice = sequencer_.on_content_frame(stamp, now().ns);
    if (sequencer_.abandoned() != abandoned)
      warn_limited("abandoned", "check dropped: %s (%llu so far)", sequencer_.last_abort().c_str(),
                   static_cast<unsigned long long>(sequencer_.abandoned()));
    switch (choice) {
      case FrameChoice::content: projector_pub_->publish(m); return;
      case FrameChoice::dark:
        publish_instead(*m, cv::Mat::zeros(static_cast<int>(m->height()), static_cast<int>(m->width()), CV_8UC1));
        return;
      case FrameChoice::marks:
        if (drawing_ && showing_marks_) {
          // Still waiting for the camera: the same marks again, but only while this frame's pose
          // is good (the content frame may be the fail-safe's).
          const auto pose = poses_.find(stamp);
          if (pose != poses_.end() && pose->second.ok) {
            publish_instead(*m, drawing_->image);
          } else {
            sequencer_.abort("the pose was lost while the marks were shown");
            warn_limited("abort", "check dropped: %s", sequencer_.last_abort().c_str());
            drawing_.reset();
            showing_marks_ = false;
            projector_pub_->publish(m);
          }
          return;
        }
        held_content_ = m;
        try_draw();
        return;
    }
  }

  // Draws the marks for the held content frame once its tracked pose is in.
  void try_draw() {
    if (!held_content_) return;
    const std::int64_t stamp = rt::Time::from_msg(held_content_->header().stamp()).ns;
    const auto pose = poses_.find(stamp);
    if (pose == poses_.end()) return;  // on_pose calls again
    std::shared_ptr<const ImageMsg> content = std::move(held_content_);
    held_content_.reset();
    if (!pose->second.ok) {
      sequencer_.abort("the pose of the frame is lost: no marks drawn");
      projector_pub_->publish(content);
      return;
    }
    const std::int64_t t0 = rt::steady_now_ns();
    try {
      drawing_ = draw_check(surfaces_, pinhole_of(current_), pose->second.T_world_camera * current_.T_camera_projector,
                            projector_size_, occluders_);
    } catch (const std::exception& e) {
      sequencer_.abort(std::string("the marks could not be drawn: ") + e.what());
      warn_limited("draw", "check dropped: %s", sequencer_.last_abort().c_str());
      projector_pub_->publish(content);
      return;
    }
    drawing_T_world_camera_ = pose->second.T_world_camera;
    drawing_calibration_ = current_;
    showing_marks_ = true;
    draw_ms_ = static_cast<double>(rt::steady_now_ns() - t0) * 1e-6;
    publish_instead(*content, drawing_->image);
    sequencer_.marks_sent(std::max(now().ns, stamp));
  }

  void publish_instead(const ImageMsg& content, const cv::Mat& mono) {
    cv::Mat frame = mono;
    if (content.encoding() == "bgr8" || content.encoding() == "rgb8") cv::cvtColor(mono, frame, cv::COLOR_GRAY2BGR);
    auto msg =
        conv::to_image_msg(frame, content.encoding() == "rgb8" ? "rgb8" : (frame.channels() == 3 ? "bgr8" : "mono8"));
    msg->header(content.header());
    projector_pub_->publish(std::move(msg));
  }

  void on_pose(const mpar_msgs::msg::TrackingStatus& m) {
    namespace C = mpar_msgs::msg::TrackingStatus_Constants;
    PoseSample p;
    p.ok = m.state() == C::STATE_OK || m.state() == C::STATE_DEGRADED;
    p.T_world_camera = conv::from_pose_msg(m.world_camera());
    if (!p.T_world_camera.matrix().allFinite()) p.ok = false;
    std::lock_guard<std::mutex> lock(mutex_);
    poses_[rt::Time::from_msg(m.header().stamp()).ns] = p;
    trim(poses_, 200);
    try_draw();
    try_measure();
  }

  void on_camera(const ImageMsg& m) {
    const std::int64_t stamp = rt::Time::from_msg(m.header().stamp()).ns;
    std::lock_guard<std::mutex> lock(mutex_);
    const CameraRole role = sequencer_.on_camera_frame(stamp);
    if (role == CameraRole::none) return;
    cv::Mat mono;
    try {
      mono = conv::to_mono8(m).clone();
    } catch (const std::exception& e) {
      const std::string why = std::string("camera/image_raw: ") + e.what();
      if (role == CameraRole::marks && drawing_) {
        // The marks went out: the check is reported with the reason, not lost.
        Pending p;
        p.stamp_ns = stamp;
        p.drawing = std::move(*drawing_);
        drawing_.reset();
        showing_marks_ = false;
        CheckRecord record;
        record.marks = p.drawing.marks;
        for (auto& mark : record.marks) mark.outcome = Outcome::failure(Code::invalid_input, why);
        record.outcome = Outcome::failure(Code::invalid_input, why);
        finish(record, p);
      } else {
        sequencer_.abort(why);
        warn_limited("camera", "check dropped: %s", why.c_str());
      }
      return;
    }
    if (role == CameraRole::reference) {
      reference_ = mono;
      reference_stamp_ns_ = stamp;
      showing_marks_ = false;
      drawing_.reset();
      return;
    }
    showing_marks_ = false;
    if (!drawing_) {
      warn_limited("camera", "a camera frame stamped %.3f s was taken as the marks frame with no marks drawn",
                   static_cast<double>(stamp) * 1e-9);
      return;
    }
    if (pending_) expire_pending();  // one measurement at a time: the older one is reported
    Pending p;
    p.marks = mono;
    p.reference = reference_;
    p.stamp_ns = stamp;
    p.reference_stamp_ns = reference_stamp_ns_;
    p.drawing = std::move(*drawing_);
    p.T_world_camera_drawn = drawing_T_world_camera_;
    p.calibration = drawing_calibration_;
    p.deadline_steady_ns = rt::steady_now_ns() + static_cast<std::int64_t>(settings_.measure_timeout_s * 1e9);
    drawing_.reset();
    pending_ = std::move(p);
    try_measure();
  }

  void on_detections(const apriltag_msgs::msg::AprilTagDetectionArray& m) {
    std::vector<apriltag::Detection> out;
    for (const auto& d : m.detections()) {
      apriltag::Detection a;
      a.family = d.family();
      a.id = d.id();
      a.hamming = d.hamming();
      a.decision_margin = d.decision_margin();
      a.centre_px = cv::Point2d(d.centre().x(), d.centre().y());
      for (std::size_t i = 0; i < 4; ++i) a.corners_px[i] = cv::Point2d(d.corners()[i].x(), d.corners()[i].y());
      out.push_back(a);
    }
    std::lock_guard<std::mutex> lock(mutex_);
    detections_[rt::Time::from_msg(m.header().stamp()).ns] = std::move(out);
    trim(detections_, 30);
    try_measure();
  }

  // Measures the pending marks frame once everything it needs for its stamp is in.
  void try_measure() {
    if (!pending_ || !camera_) return;
    const Pending& p = *pending_;
    const auto pose = poses_.find(p.stamp_ns);
    const auto ref_pose = poses_.find(p.reference_stamp_ns);
    const auto det = detections_.find(p.stamp_ns);
    if (pose == poses_.end() || ref_pose == poses_.end()) return;
    if (needs_detections_ && det == detections_.end()) return;
    std::optional<ProjectorTruth> truth;
    if (settings_.ground_truth) {
      const auto tp = truth_pose_.find(p.stamp_ns);
      const auto tk = truth_K_.find(p.stamp_ns);
      if (tp == truth_pose_.end() || tk == truth_K_.end()) return;
      truth = ProjectorTruth{tk->second, tp->second};
    }
    CheckObservation seen;
    seen.reference = p.reference;
    seen.marks = p.marks;
    seen.camera = *camera_;
    if (det != detections_.end()) seen.detections = det->second;
    seen.T_world_camera = pose->second.T_world_camera;
    seen.T_world_camera_reference = ref_pose->second.T_world_camera;
    seen.truth = truth;
    CheckRecord record;
    const std::int64_t t0 = rt::steady_now_ns();
    if (!pose->second.ok || !ref_pose->second.ok) {
      record.marks = p.drawing.marks;
      for (auto& m : record.marks)
        m.outcome = Outcome::failure(Code::not_initialised, "no tracked pose for the reference or the marks frame");
      record.outcome = record.marks.empty() ? Outcome{} : record.marks.front().outcome;
    } else {
      try {
        record = measure_check(surfaces_, tag_map_, p.drawing, seen, measure_, tag_detectors_, occluders_);
      } catch (const std::exception& e) {
        record = CheckRecord{};
        record.marks = p.drawing.marks;
        for (auto& m : record.marks) m.outcome = Outcome::failure(Code::internal_error, e.what());
        record.outcome = Outcome::failure(Code::internal_error, e.what());
      }
    }
    measure_ms_ = static_cast<double>(rt::steady_now_ns() - t0) * 1e-6;
    finish(record, p);
    pending_.reset();
  }

  void expire_pending() {
    const Pending& p = *pending_;
    std::vector<std::string> missing;
    if (!camera_) missing.push_back("camera/camera_info");
    if (!poses_.count(p.stamp_ns)) missing.push_back("the marks frame's pose");
    if (!poses_.count(p.reference_stamp_ns)) missing.push_back("the reference frame's pose");
    if (needs_detections_ && !detections_.count(p.stamp_ns)) missing.push_back("its tag detections");
    if (settings_.ground_truth && (!truth_pose_.count(p.stamp_ns) || !truth_K_.count(p.stamp_ns)))
      missing.push_back("its ground truth");
    std::string what;
    for (const auto& x : missing) what += (what.empty() ? "" : ", ") + x;
    const std::string reason =
        "not measured: " + (what.empty() ? std::string("a newer marks frame came") : what + " did not come in time");
    CheckRecord record;
    record.marks = pending_->drawing.marks;
    for (auto& m : record.marks) m.outcome = Outcome::failure(Code::stale, reason);
    record.outcome = Outcome::failure(Code::stale, "marks frame not measured in time");
    finish(record, *pending_);
    pending_.reset();
  }

  void finish(CheckRecord& record, const Pending& p) {
    record.run = settings_.run_label;
    record.check = checks_++;
    record.stamp_ns = p.stamp_ns;
    if (corrector_) {
      feed_corrector(record, p);
      record.correction_state = pc::state_name(corrector_->state());
      record.corrections_applied = corrector_->corrections_applied();
    }
    const ErrorSummary sum = summarise(record);
    if (csv_) csv_ << csv_rows(record) << std::flush;
    publish_record(record, sum);
    if (!record.outcome.usable()) {
      warn_limited("measure", "check %llu: %s", static_cast<unsigned long long>(record.check),
                   record.outcome.to_string().c_str());
    } else if (record.check % 20 == 0) {
      logger().info("check %llu: %d of %d marks measured, median %.2f mm (draw %.1f ms, measure %.1f ms)",
                    static_cast<unsigned long long>(record.check), sum.usable, sum.planned, sum.median_mm, draw_ms_,
                    measure_ms_);
    }
  }

  void feed_corrector(const CheckRecord& record, const Pending& p) {
    pc::Observation obs;
    obs.stamp_s = static_cast<double>(p.stamp_ns) * 1e-9;
    obs.T_world_camera = p.T_world_camera_drawn;
    obs.calibration = p.calibration;
    bool first = true;
    for (const MarkRecord& m : record.marks) {
      if (!m.outcome.usable()) continue;
      const auto s =
          std::find_if(surfaces_.begin(), surfaces_.end(), [&](const auto& x) { return x.name == m.surface; });
      if (s == surfaces_.end()) continue;
      const Eigen::Vector3d normal = s->T_world_surface.linear().col(2);
      if (first) {
        obs.surface_world.normal = normal;
        obs.surface_world.d_m = -normal.dot(s->T_world_surface.translation());
        first = false;
      }
      pc::Mark mark;
      mark.planned_world_m = s->T_world_surface * Eigen::Vector3d(m.planned_m.x(), m.planned_m.y(), 0.0);
      mark.landed_world_m = s->T_world_surface * Eigen::Vector3d(m.measured_m.x(), m.measured_m.y(), 0.0);
      mark.surface_normal_world = normal;
      obs.marks.push_back(mark);
    }
    if (obs.marks.empty()) return;
    const bool changed = corrector_->add(obs);
    const pc::CorrectorState state = corrector_->state();
    if (changed) {
      current_ = corrector_->current();
      publish_calibration(rt::Time{p.stamp_ns}.to_msg());
      logger().info("correction %s: %s; fx %.2f fy %.2f cx %.2f cy %.2f px", pc::state_name(state),
                    corrector_->last_outcome().to_string().c_str(), current_.fx_px, current_.fy_px, current_.cx_px,
                    current_.cy_px);
    }
    auto msg = std::make_unique<mpar_msgs::msg::ProjectorCorrection>();
    msg->header().stamp(rt::Time{p.stamp_ns}.to_msg());
    msg->header().frame_id(settings_.camera_frame);
    msg->state(correction_state_constant(state));
    msg->reason(corrector_->last_outcome().to_string());
    msg->corrections_applied(static_cast<std::uint32_t>(corrector_->corrections_applied()));
    msg->rollbacks(static_cast<std::uint32_t>(corrector_->rollbacks()));
    msg->window_checks(static_cast<std::uint32_t>(corrector_->window_size()));
    if (const auto& e = corrector_->last_estimate()) {
      msg->rms_before_m(e->rms_before_mm * 1e-3);
      msg->rms_after_m(e->rms_after_mm * 1e-3);
    }
    correction_pub_->publish(std::move(msg));
  }

  void publish_record(const CheckRecord& r, const ErrorSummary& sum) {
    namespace C = mpar_msgs::msg::ProjectionCheck_Constants;
    auto msg = std::make_unique<mpar_msgs::msg::ProjectionCheck>();
    msg->header().stamp(rt::Time{r.stamp_ns}.to_msg());
    msg->header().frame_id(settings_.world_frame);
    msg->run(r.run);
    msg->check(static_cast<std::uint32_t>(r.check));
    const double nan = std::nan("");
    for (const MarkRecord& m : r.marks) {
      msg->surface().push_back(m.surface);
      msg->mapping().push_back(m.mapping == SurfaceMapping::homography ? C::MAPPING_HOMOGRAPHY : C::MAPPING_RAY_CAST);
      msg->kind().push_back(m.kind == MarkKind::dot ? C::KIND_DOT : C::KIND_TAG_CORNER);
      msg->mark().push_back(static_cast<std::uint32_t>(m.mark));
      geometry_msgs::msg::Point planned, measured;
      planned.x(m.planned_m.x());
      planned.y(m.planned_m.y());
      const bool ok = m.outcome.usable();
      measured.x(ok ? m.measured_m.x() : nan);
      measured.y(ok ? m.measured_m.y() : nan);
      measured.z(ok ? 0.0 : nan);
      msg->planned().push_back(planned);
      msg->measured().push_back(measured);
      msg->error_x_m().push_back(ok ? m.error_x_mm * 1e-3 : nan);
      msg->error_y_m().push_back(ok ? m.error_y_mm * 1e-3 : nan);
      // The message's OUTCOME_* constants are the values of mpar::Code.
      msg->outcome().push_back(static_cast<std::uint8_t>(m.outcome.code));
      msg->reason().push_back(m.outcome.ok() ? std::string() : m.outcome.detail);
      msg->truth_error_x_m().push_back(m.truth_error_mm ? m.truth_error_mm->x() * 1e-3 : nan);
      msg->truth_error_y_m().push_back(m.truth_error_mm ? m.truth_error_mm->y() * 1e-3 : nan);
    }
    msg->planned_marks(static_cast<std::uint32_t>(sum.planned));
    msg->measured_marks(static_cast<std::uint32_t>(sum.usable));
    msg->median_m(sum.median_mm * 1e-3);
    msg->rms_m(sum.rms_mm * 1e-3);
    msg->max_m(sum.max_mm * 1e-3);
    msg->mean_x_m(sum.mean_x_mm * 1e-3);
    msg->mean_y_m(sum.mean_y_mm * 1e-3);
    msg->distance_m(r.marks.empty() ? nan : r.marks.front().distance_m);
    msg->angle_deg(r.marks.empty() ? nan : r.marks.front().angle_deg);
    errors_pub_->publish(std::move(msg));
  }

  // Formats and hands the warning to the node side's one rate limiter (node_common::LimitedLog).
  template <class... A>
  void warn_limited(const std::string& key, const char* fmt, A... args) {
    char text[1024];
    std::snprintf(text, sizeof text, fmt, args...);
    limited_log_.warn(key, text);
  }

  node_common::SettingsParameters<CheckNodeSettings> node_settings_;
  node_common::SettingsParameters<CheckScheduleSettings> schedule_settings_;
  node_common::SettingsParameters<DetectionSettings> detection_settings_;
  node_common::SettingsParameters<WorldMappingSettings> mapping_settings_;
  node_common::SettingsParameters<apriltag::DetectorSettings> tag_detector_settings_;
  node_common::SettingsParameters<pc::CorrectorSettings> corrector_settings_;
  CheckNodeSettings settings_;
  std::vector<CheckSurface> surfaces_;
  planar_pose::TagMap tag_map_;
  bool needs_detections_ = false;
  MeasureSettings measure_;
  std::vector<Occluder> occluders_;
  TagDetectors tag_detectors_;
  std::ofstream csv_;

  std::mutex mutex_;
  CheckSequencer sequencer_;
  bool have_projector_info_ = false, have_extrinsics_ = false;
  sensor_msgs::msg::CameraInfo projector_info_msg_;
  cv::Size projector_size_;
  pc::ProjectorCalibration given_, current_;
  std::optional<pc::ProjectorCalibration> started_from_;
  builtin_interfaces::msg::Time given_stamp_;
  std::map<std::string, geometry_msgs::msg::TransformStamped> static_transforms_;  // by child frame
  std::optional<pc::Corrector> corrector_;
  std::optional<planar_pose::CameraInfo> camera_;
  std::map<std::int64_t, PoseSample> poses_;
  std::map<std::int64_t, std::vector<apriltag::Detection>> detections_;
  std::map<std::int64_t, Eigen::Isometry3d> truth_pose_;
  std::map<std::int64_t, PinholePx> truth_K_;
  std::shared_ptr<const ImageMsg> held_content_;
  std::optional<CheckDrawing> drawing_;
  Eigen::Isometry3d drawing_T_world_camera_ = Eigen::Isometry3d::Identity();
  pc::ProjectorCalibration drawing_calibration_;
  bool showing_marks_ = false;
  cv::Mat reference_;
  std::int64_t reference_stamp_ns_ = 0;
  std::optional<Pending> pending_;
  std::uint64_t checks_ = 0;
  double draw_ms_ = 0.0, measure_ms_ = 0.0;
  node_common::LimitedLog limited_log_{logger()};

  std::shared_ptr<rt::Publisher<ImageMsg>> projector_pub_;
  std::shared_ptr<rt::Publisher<mpar_msgs::msg::ProjectionCheck>> errors_pub_;
  std::shared_ptr<rt::Publisher<mpar_msgs::msg::ProjectorCorrection>> correction_pub_;
  std::shared_ptr<rt::Publisher<sensor_msgs::msg::CameraInfo>> corrected_info_pub_;
  std::shared_ptr<rt::Publisher<tf2_msgs::msg::TFMessage>> corrected_tf_pub_;
  std::shared_ptr<rt::Subscription<ImageMsg>> content_sub_, camera_sub_;
  std::shared_ptr<rt::Subscription<mpar_msgs::msg::TrackingStatus>> pose_sub_;
  std::shared_ptr<rt::Subscription<sensor_msgs::msg::CameraInfo>> projector_info_sub_, camera_info_sub_,
      truth_info_sub_;
  std::shared_ptr<rt::Subscription<tf2_msgs::msg::TFMessage>> tf_static_sub_, truth_tf_sub_;
  std::shared_ptr<rt::Subscription<apriltag_msgs::msg::AprilTagDetectionArray>> detections_sub_;
  std::shared_ptr<rt::Subscription<std_msgs::msg::Header>> trigger_sub_;
  std::shared_ptr<rt::Timer> expiry_timer_;
};

}  // namespace mpar::projection_check

MPAR_REGISTER_COMPONENT(mpar::projection_check::ProjectionCheckComponent)
