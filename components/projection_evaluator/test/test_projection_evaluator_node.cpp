// SPDX-License-Identifier: Apache-2.0
// The evaluator node composed in-process, fed hand-made ProjectorShown and ProjectorFrameTiming
// messages (no sim, no projection node): a projector 1.2 m from the planar wall moving at 0.5 m/s
// with content made for the start of each shown interval (4.17 mm behind), then stopped with a
// 2 mm error, one dark frame and two frames whose other half never comes. Checks the per-frame
// photon_error messages, the printed photon table and photon_error.csv.
#include <gtest/gtest.h>

#include <stdlib.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>
#include <optional>
#include <sstream>

#include <mpar_test/inbox.hpp>

#include <mpar/conversions/geometry.hpp>
#include <mpar/msgs/mpar_msgs/ProjectionError.hpp>
#include <mpar/msgs/mpar_msgs/ProjectorFrameTiming.hpp>
#include <mpar/msgs/mpar_msgs/ProjectorShown.hpp>
#include <mpar/msgs/sensor_msgs/CameraInfo.hpp>
#include <mpar/runtime/component.hpp>
#include <mpar/runtime/executor.hpp>

using namespace mpar;
using namespace std::chrono_literals;

namespace {

const bool kShareDirSet = [] { return setenv("MPAR_SHARE_DIR", MPAR_SHARE_DIR, 1) == 0; }();
constexpr double kDistance_m = 1.2;
constexpr double kInterval_s = 1.0 / 60.0;
constexpr double kSpeed_mps = 0.5;
constexpr double kStoppedError_m = 0.002;
constexpr double kDisplayLag_s = 0.05;
constexpr std::size_t kContentCorners = 16;  // params/content_planar.yaml: 4 items

// Frontal at kDistance_m (optical z = world -z), at x = speed * (t - 1 s) until `stop_s`.
Eigen::Isometry3d true_pose(double t_s, double stop_s) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() << 1, 0, 0, 0, -1, 0, 0, 0, -1;
  T.translation() = Eigen::Vector3d(kSpeed_mps * (std::min(t_s, stop_s) - 1.0), 0.0, kDistance_m);
  return T;
}

sensor_msgs::msg::CameraInfo projector_info() {
  Eigen::Matrix3d K;
  K << 1536.0, 0.0, 959.5, 0.0, 1536.0, 539.5, 0.0, 0.0, 1.0;
  return conv::to_camera_info(K, Eigen::VectorXd::Zero(5), 1920, 1080);
}

std::vector<std::string> split(const std::string& line, char sep) {
  std::vector<std::string> out;
  std::string cell;
  std::istringstream s(line);
  if (sep == ' ') {
    while (s >> cell) out.push_back(cell);
  } else {
    while (std::getline(s, cell, sep)) out.push_back(cell);
  }
  return out;
}

class ProjectionEvaluatorNode : public ::testing::Test {
 protected:
  void SetUp() override {
    ASSERT_TRUE(kShareDirSet);
    char dir[] = "/tmp/photon_node_XXXXXX";
    ASSERT_NE(::mkdtemp(dir), nullptr);
    dir_ = dir;
    const std::string ns = "/projection_evaluator_node_test_" + std::to_string(::getpid());
    rt::NodeOptions o;
    o.name = "probe";
    o.namespace_ = ns;
    probe_ = std::make_shared<rt::Node>(o);
    given_ =
        probe_->create_publisher<sensor_msgs::msg::CameraInfo>("projector/camera_info", rt::QoS::transient_local());
    true_info_ = probe_->create_publisher<sensor_msgs::msg::CameraInfo>("ground_truth/projector/camera_info",
                                                                        rt::QoS().keep_last(10));
    shown_ = probe_->create_publisher<mpar_msgs::msg::ProjectorShown>("ground_truth/projector/shown",
                                                                      rt::QoS().keep_last(50));
    timing_ = probe_->create_publisher<mpar_msgs::msg::ProjectorFrameTiming>("projection/frame_timing",
                                                                             rt::QoS().keep_last(50));
    errors_sub_ = probe_->create_subscription<mpar_msgs::msg::ProjectionError>(
        "evaluation/photon_error", rt::QoS().keep_last(100), [this](const auto& m) { errors_.push(m); });
    rt::NodeOptions eo;
    eo.name = "projection_evaluator";
    eo.namespace_ = ns;
    eo.parameter_overrides = {{"scene_file", "params/scene_planar_wall.yaml"},
                              {"content_file", "params/content_planar.yaml"},
                              {"output_dir", dir_},
                              {"png_every_n", "0"},
                              {"status_period_s", "0"}};
    node_ = rt::make_component("mpar::projection_evaluator::ProjectionEvaluatorComponent", eo);
    executor_.emplace();
    executor_->add_node(probe_);
    executor_->add_node(node_);
    executor_->start();
    ASSERT_TRUE(given_->wait_for_subscriptions(1, 10s));
    ASSERT_TRUE(true_info_->wait_for_subscriptions(1, 10s));
    ASSERT_TRUE(shown_->wait_for_subscriptions(1, 10s));
    ASSERT_TRUE(timing_->wait_for_subscriptions(1, 10s));
    ASSERT_TRUE(errors_sub_->wait_for_publishers(1, 10s));
  }

  void TearDown() override {
    executor_.reset();
    node_.reset();
    probe_.reset();
    std::remove((dir_ + "/photon_error.csv").c_str());
    ::rmdir(dir_.c_str());
  }

  // One projector frame: its timing (made for the true pose at shown_from, displaced by
  // `error_x_m`) and the simulator's record of its interval, 9 true pose samples.
  void publish_frame(std::int64_t stamp_ns, double from_s, double stop_s, const std::string& phase, bool content,
                     std::uint8_t source, double error_x_m, bool with_timing = true, bool with_shown = true) {
    if (with_timing) {
      mpar_msgs::msg::ProjectorFrameTiming t;
      t.header().stamp(rt::Time{stamp_ns}.to_msg());
      t.header().frame_id("projector_optical_frame");
      t.content(content);
      t.photon_time(rt::Time{static_cast<std::int64_t>((from_s + kInterval_s / 2) * 1e9)}.to_msg());
      Eigen::Isometry3d T_used = true_pose(from_s, stop_s);
      T_used.translation().x() -= error_x_m;
      t.world_projector(conv::to_pose_msg(T_used));
      t.source(source);
      t.prediction_horizon_s(source == mpar_msgs::msg::ProjectorFrameTiming_Constants::SOURCE_ODOMETRY ? 0.040 : 0.020);
      timing_->publish(t);
    }
    if (with_shown) {
      mpar_msgs::msg::ProjectorShown s;
      s.header().stamp(rt::Time{stamp_ns}.to_msg());
      s.header().frame_id("world");
      s.shown_from(rt::Time{static_cast<std::int64_t>(std::llround(from_s * 1e9))}.to_msg());
      s.shown_until(rt::Time{static_cast<std::int64_t>(std::llround((from_s + kInterval_s) * 1e9))}.to_msg());
      s.published(rt::Time{stamp_ns}.to_msg());
      s.phase(phase);
      for (int i = 0; i < 9; ++i) {
        const double t = from_s + kInterval_s * i / 8.0;
        const std::int64_t t_ns = std::llround(t * 1e9);
        s.sample_times().push_back(rt::Time{t_ns}.to_msg());
        s.world_projector().push_back(conv::to_pose_msg(true_pose(static_cast<double>(t_ns) * 1e-9, stop_s)));
      }
      s.fx_px(1536.0);
      s.fy_px(1536.0);
      shown_->publish(s);
    }
  }

  std::string dir_;
  std::shared_ptr<rt::Node> probe_, node_;
  std::optional<rt::Executor> executor_;
  std::shared_ptr<rt::Publisher<sensor_msgs::msg::CameraInfo>> given_, true_info_;
  std::shared_ptr<rt::Publisher<mpar_msgs::msg::ProjectorShown>> shown_;
  std::shared_ptr<rt::Publisher<mpar_msgs::msg::ProjectorFrameTiming>> timing_;
  std::shared_ptr<rt::Subscription<mpar_msgs::msg::ProjectionError>> errors_sub_;
  mpar_test::Inbox<mpar_msgs::msg::ProjectionError> errors_;
};

}  // namespace

TEST_F(ProjectionEvaluatorNode, ShownFramesGiveThePhotonTableAndCsv) {
  namespace C = mpar_msgs::msg::ProjectorFrameTiming_Constants;
  const double stop_s = 1.0 + 3 * kInterval_s;
  const auto stamp_of = [](int k) { return std::int64_t{1000000000} + k * std::int64_t{16666667}; };
  const auto from_of = [](int k) { return 1.0 + k * kInterval_s; };
  // The shown frames come first: they wait for a projector calibration.
  // A dark frame first (so that it is scored when the last content frame is: one topic keeps its order).
  publish_frame(stamp_of(-1), from_of(-1), stop_s, "lateral", false, C::SOURCE_ODOMETRY, 0.0);
  publish_frame(stamp_of(-3), from_of(-3), stop_s, "lateral", true, C::SOURCE_ODOMETRY, 0.0, true, false);
  publish_frame(stamp_of(-2), from_of(-2), stop_s, "lateral", true, C::SOURCE_ODOMETRY, 0.0, false, true);
  for (int k = 0; k < 3; ++k) publish_frame(stamp_of(k), from_of(k), stop_s, "lateral", true, C::SOURCE_ODOMETRY, 0.0);
  auto info = projector_info();
  given_->publish(info);
  info.header().stamp(rt::Time{stamp_of(0)}.to_msg());
  true_info_->publish(info);
  for (int k = 3; k < 6; ++k) {
    publish_frame(stamp_of(k), from_of(k), stop_s, "stopped", true, C::SOURCE_VISION, kStoppedError_m);
  }
  ASSERT_TRUE(errors_.wait_for(6, 20s)) << errors_.size();

  // Per frame: 16 corners, 4.17 mm behind while moving (half the 8.33 mm sweep), 2 mm stopped.
  const double lag_m = kSpeed_mps * kInterval_s / 2;
  std::map<std::int64_t, std::shared_ptr<const mpar_msgs::msg::ProjectionError>> by_stamp;
  for (const auto& m : errors_.snapshot()) by_stamp[rt::Time::from_msg(m->header().stamp()).ns] = m;
  ASSERT_EQ(by_stamp.size(), 6u);
  for (int k = 0; k < 6; ++k) {
    ASSERT_EQ(by_stamp.count(stamp_of(k)), 1u) << k;
    const auto& m = *by_stamp[stamp_of(k)];
    EXPECT_EQ(m.error_m().size(), kContentCorners);
    // Sample times are rounded to the nanosecond: 1e-6 of the lag.
    EXPECT_NEAR(m.median_m(), k < 3 ? lag_m : kStoppedError_m, 1e-6 * lag_m) << k;
    EXPECT_NEAR(m.p95_m(), k < 3 ? lag_m : kStoppedError_m, 1e-6 * lag_m) << k;
  }

  ::testing::internal::CaptureStdout();
  executor_.reset();
  node_.reset();  // the report and the CSV at the end of the run
  const std::string out = ::testing::internal::GetCapturedStdout();

  // The printed table: phase frames content median p95 smear speed min60 min120 min240 horizon
  // source stops overshoot (mm, m/s, ms).
  std::map<std::string, std::vector<std::string>> rows;
  {
    std::istringstream s(out.substr(out.find("Projected content at photon time")));
    std::string line;
    std::getline(s, line);
    std::getline(s, line);
    ASSERT_EQ(split(line, ' ').size(), 14u) << line;
    while (std::getline(s, line) && !line.empty()) {
      auto cells = split(line, ' ');
      if (cells.size() == 14u) rows[cells[0]] = cells;
    }
  }
  ASSERT_EQ(rows.size(), 3u) << out;
  const auto& go = rows["lateral"];
  EXPECT_EQ(go[1], "4");  // the dark frame counts, the two unpaired ones do not
  EXPECT_EQ(go[2], "3");
  EXPECT_NEAR(std::stod(go[3]), 1e3 * lag_m, 0.006);
  EXPECT_NEAR(std::stod(go[4]), 1e3 * lag_m, 0.006);
  EXPECT_NEAR(std::stod(go[5]), 2e3 * lag_m, 0.006);  // smear 8.33 mm
  EXPECT_NEAR(std::stod(go[6]), kSpeed_mps, 0.0006);
  EXPECT_NEAR(std::stod(go[7]), 1e3 * kSpeed_mps / 60, 0.006);
  EXPECT_NEAR(std::stod(go[8]), 1e3 * kSpeed_mps / 120, 0.006);
  EXPECT_NEAR(std::stod(go[9]), 1e3 * kSpeed_mps / 240, 0.006);
  EXPECT_NEAR(std::stod(go[10]), 40.0, 0.06);
  EXPECT_EQ(go[11], "odometry");
  EXPECT_EQ(go[12], "0");
  const auto& stopped = rows["stopped"];
  EXPECT_EQ(stopped[1], "3");
  EXPECT_EQ(stopped[2], "3");
  EXPECT_NEAR(std::stod(stopped[3]), 1e3 * kStoppedError_m, 0.006);
  EXPECT_NEAR(std::stod(stopped[5]), 0.0, 0.006);
  EXPECT_NEAR(std::stod(stopped[7]), 0.0, 0.006);
  EXPECT_NEAR(std::stod(stopped[10]), 20.0, 0.06);
  EXPECT_EQ(stopped[11], "vision");
  EXPECT_EQ(stopped[12], "1");
  EXPECT_NEAR(std::stod(stopped[13]), 1e3 * kStoppedError_m, 0.006);
  const auto& all = rows["all"];
  EXPECT_EQ(all[1], "7");
  EXPECT_EQ(all[2], "6");
  EXPECT_NEAR(std::stod(all[3]), 1e3 * (lag_m + kStoppedError_m) / 2, 0.006);  // 48 points of each
  EXPECT_EQ(all[12], "1");

  // photon_error.csv: one row per scored frame in shown order, the dark one first.
  std::ifstream csv(dir_ + "/photon_error.csv");
  ASSERT_TRUE(csv.good()) << out;
  std::string line;
  std::getline(csv, line);
  EXPECT_EQ(line, "stamp_s,phase,content,speed_mps,angular_rate_dps,source,horizon_ms,median_mm,p95_mm,smear_mm");
  std::vector<std::vector<std::string>> frames;
  while (std::getline(csv, line)) frames.push_back(split(line, ','));
  ASSERT_EQ(frames.size(), 7u);
  EXPECT_EQ(frames[0][0], "0.983333333");
  EXPECT_EQ(frames[0][2], "0");
  EXPECT_TRUE(std::isnan(std::stod(frames[0][7])));
  for (std::size_t i = 1; i < frames.size(); ++i) {
    ASSERT_EQ(frames[i].size(), 10u);
    EXPECT_EQ(frames[i][2], "1");
    EXPECT_NEAR(std::stod(frames[i][3]), i <= 3 ? kSpeed_mps : 0.0, 1e-6) << i;
    EXPECT_EQ(frames[i][5], i <= 3 ? "odometry" : "vision");
    EXPECT_NEAR(std::stod(frames[i][7]), 1e3 * (i <= 3 ? lag_m : kStoppedError_m), 1e-3 * lag_m) << i;
    EXPECT_NEAR(std::stod(frames[i][9]), i <= 3 ? 2e3 * lag_m : 0.0, 2e-3 * lag_m) << i;
  }
}
