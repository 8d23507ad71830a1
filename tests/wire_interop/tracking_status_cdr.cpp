// SPDX-License-Identifier: Apache-2.0
// The C++ side of the TrackingStatus wire test (tracking_status.test.js): MPAR's generated type
// and Fast CDR, nothing else.
//   tracking_status_cdr write <file>   one TrackingStatus with the sample values, CDR with encapsulation
//   tracking_status_cdr read <file>    decode a CDR TrackingStatus and print its fields as JSON
#include <cstdio>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include <fastdds/rtps/common/SerializedPayload.h>

#include <mpar/msgs/mpar_msgs/TrackingStatus.hpp>

namespace {

using mpar_msgs::msg::TrackingStatus;
namespace C = mpar_msgs::msg::TrackingStatus_Constants;

// The same values tracking_status.test.js expects (each side states them independently).
TrackingStatus sample() {
  TrackingStatus s;
  s.header().stamp().sec(1700000000);
  s.header().stamp().nanosec(123456789);
  s.header().frame_id("world");
  s.state(C::STATE_DEGRADED);
  s.reason("icp: inlier ratio 0.48 < 0.5");
  s.method("icp_point_to_plane");
  s.features_used(5321);
  s.reprojection_rms_px(0.0);
  s.processing_time_ms(7.25);
  s.world_camera().position().x(1.5);
  s.world_camera().position().y(-0.25);
  s.world_camera().position().z(2.0);
  s.world_camera().orientation().w(1.0);
  s.world_projector().position().x(1.6);
  s.world_projector().orientation().z(1.0);
  for (std::size_t i = 0; i < 36; ++i) s.covariance()[i] = i % 7 == 0 ? 1e-6 * static_cast<double>(i + 1) : 0.0;
  s.registration_rmse_m(0.00375);
  return s;
}

void print_pose(const geometry_msgs::msg::Pose& p) {
  std::printf(
      "{\"position\":{\"x\":%.17g,\"y\":%.17g,\"z\":%.17g},\"orientation\":{\"x\":%.17g,\"y\":%.17g,\"z\":%.17g,\"w\":%"
      ".17g}}",
      p.position().x(), p.position().y(), p.position().z(), p.orientation().x(), p.orientation().y(),
      p.orientation().z(), p.orientation().w());
}

int write_file(const std::string& path) {
  TrackingStatus s = sample();
  mpar_msgs::msg::TrackingStatusPubSubType type;
  eprosima::fastrtps::rtps::SerializedPayload_t payload(type.getSerializedSizeProvider(&s)());
  if (!type.serialize(&s, &payload)) {
    std::fprintf(stderr, "serialize failed\n");
    return 1;
  }
  std::ofstream out(path, std::ios::binary);
  out.write(reinterpret_cast<const char*>(payload.data), payload.length);
  return out ? 0 : 1;
}

int read_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::vector<char> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (!in.eof() && in.fail()) {
    std::fprintf(stderr, "%s: cannot be read\n", path.c_str());
    return 1;
  }
  eprosima::fastrtps::rtps::SerializedPayload_t payload(static_cast<uint32_t>(bytes.size()));
  std::copy(bytes.begin(), bytes.end(), payload.data);
  payload.length = static_cast<uint32_t>(bytes.size());
  TrackingStatus s;
  mpar_msgs::msg::TrackingStatusPubSubType type;
  if (!type.deserialize(&payload, &s)) {
    std::fprintf(stderr, "%s: not a CDR TrackingStatus\n", path.c_str());
    return 1;
  }
  std::printf(
      "{\"stamp_sec\":%d,\"stamp_nanosec\":%u,\"frame_id\":\"%s\",\"state\":%u,\"reason\":\"%s\",\"method\":\"%s\",",
      s.header().stamp().sec(), s.header().stamp().nanosec(), s.header().frame_id().c_str(),
      static_cast<unsigned>(s.state()), s.reason().c_str(), s.method().c_str());
  std::printf("\"features_used\":%u,\"reprojection_rms_px\":%.17g,\"processing_time_ms\":%.17g,\"world_camera\":",
              s.features_used(), s.reprojection_rms_px(), s.processing_time_ms());
  print_pose(s.world_camera());
  std::printf(",\"world_projector\":");
  print_pose(s.world_projector());
  std::printf(",\"covariance\":[");
  for (std::size_t i = 0; i < 36; ++i) std::printf("%s%.17g", i ? "," : "", s.covariance()[i]);
  std::printf(
      "],\"registration_rmse_m\":%.17g,\"constants\":{\"STATE_OK\":%u,\"STATE_DEGRADED\":%u,\"STATE_LOST\":%u}}\n",
      s.registration_rmse_m(), static_cast<unsigned>(C::STATE_OK), static_cast<unsigned>(C::STATE_DEGRADED),
      static_cast<unsigned>(C::STATE_LOST));
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  const std::string usage = "usage: tracking_status_cdr write|read <file>";
  if (argc != 3) {
    std::fprintf(stderr, "%s\n", usage.c_str());
    return 2;
  }
  const std::string cmd = argv[1];
  if (cmd == "write") return write_file(argv[2]);
  if (cmd == "read") return read_file(argv[2]);
  std::fprintf(stderr, "%s\n", usage.c_str());
  return 2;
}
