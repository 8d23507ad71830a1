// SPDX-License-Identifier: Apache-2.0
#include "sample_bag.hpp"

#include <cmath>
#include <cstring>

#include "cdr.hpp"
#include "mpar/bag/msg_definitions.hpp"
#include "mpar/bag/qos.hpp"

namespace mpar::bag::testing {
namespace {

uint64_t stamp_ns(const SampleSpec& spec, int frame) {
  return spec.t0_ns + static_cast<uint64_t>(frame) * spec.period_ns;
}

void header(CdrWriter& w, uint64_t ns, const std::string& frame_id) {
  w.i32(static_cast<int32_t>(ns / 1000000000ull));
  w.u32(static_cast<uint32_t>(ns % 1000000000ull));
  w.string(frame_id);
}

// Reads a header; returns "" or an error, and the frame number derived from the stamp.
std::string read_header(const SampleSpec& spec, CdrReader& r, const std::string& frame_id, int* frame) {
  const int32_t sec = r.i32();
  const uint32_t nsec = r.u32();
  const std::string id = r.string();
  if (!r.ok()) return "header cut off";
  const uint64_t ns = static_cast<uint64_t>(sec) * 1000000000ull + nsec;
  if (ns < spec.t0_ns || (ns - spec.t0_ns) % spec.period_ns != 0) return "stamp not on the frame grid";
  *frame = static_cast<int>((ns - spec.t0_ns) / spec.period_ns);
  if (id != frame_id) return "frame_id " + id + " != " + frame_id;
  return {};
}

bool near(double a, double b) { return std::fabs(a - b) <= 1e-12; }

}  // namespace

std::vector<uint8_t> image_cdr(const SampleSpec& spec, int frame) {
  CdrWriter w;
  header(w, stamp_ns(spec, frame), "camera_optical_frame");
  w.u32(6);
  w.u32(8);
  w.string("bgr8");
  w.u8(0);
  w.u32(24);
  std::vector<uint8_t> data(144);
  for (size_t i = 0; i < data.size(); ++i) data[i] = static_cast<uint8_t>((7 * i + static_cast<size_t>(frame)) & 0xFF);
  w.bytes(data);
  return w.data();
}

std::vector<uint8_t> tf_cdr(const SampleSpec& spec, int frame) {
  CdrWriter w;
  w.u32(2);
  header(w, stamp_ns(spec, frame), "world");
  w.string("camera_optical_frame");
  for (double v : {0.01 * frame, -0.5, 1.25, 0.0, 0.0, 0.6, 0.8}) w.f64(v);
  header(w, stamp_ns(spec, frame), "camera_optical_frame");
  w.string("projector_optical_frame");
  for (double v : {0.1, 0.0, 0.0, 0.0, 0.0, 0.0, 1.0}) w.f64(v);
  return w.data();
}

std::vector<uint8_t> cloud_cdr(const SampleSpec& spec, int frame) {
  CdrWriter w;
  header(w, stamp_ns(spec, frame), "depth_optical_frame");
  w.u32(3);
  w.u32(4);
  w.u32(3);
  const char* names[] = {"x", "y", "z"};
  for (uint32_t k = 0; k < 3; ++k) {
    w.string(names[k]);
    w.u32(4 * k);
    w.u8(7);
    w.u32(1);
  }
  w.boolean(false);
  w.u32(12);
  w.u32(48);
  std::vector<uint8_t> data;
  for (int i = 0; i < 12; ++i) {
    const float xyz[3] = {0.1f * static_cast<float>(i), -0.05f * static_cast<float>(i),
                          1.0f + 0.001f * static_cast<float>(frame)};
    const auto* b = reinterpret_cast<const uint8_t*>(xyz);
    data.insert(data.end(), b, b + 12);
  }
  w.bytes(data);
  w.boolean(true);
  return w.data();
}

Status write_sample_bag(const std::string& path, const WriterOptions& options, const SampleSpec& spec) {
  McapWriter w;
  Status s = w.open(path, options);
  if (!s.ok()) return s;
  struct Topic {
    const char* name;
    const char* type;
    QosProfile qos;
    uint16_t channel = 0;
  };
  Topic topics[] = {{kImageTopic, "sensor_msgs/msg/Image", QosProfile::sensor_data()},
                    {kTfTopic, "tf2_msgs/msg/TFMessage", QosProfile::default_profile()},
                    {kCloudTopic, "sensor_msgs/msg/PointCloud2", QosProfile::sensor_data()}};
  for (auto& t : topics) {
    auto schema = w.add_schema(t.type, "ros2msg", full_schema_text(t.type).value_or(""));
    if (!schema.ok()) return schema.status;
    auto ch = w.add_channel(t.name, schema.value, "cdr", {{"offered_qos_profiles", qos_profiles_to_yaml({t.qos})}});
    if (!ch.ok()) return ch.status;
    t.channel = ch.value;
  }
  for (int f = 0; f < spec.frames; ++f) {
    const uint64_t t = stamp_ns(spec, f);
    const auto seq = static_cast<uint32_t>(f);
    s = w.write(topics[0].channel, seq, t, t, image_cdr(spec, f));
    if (s.ok()) s = w.write(topics[1].channel, seq, t + 1000, t + 1000, tf_cdr(spec, f));
    if (s.ok()) s = w.write(topics[2].channel, seq, t + 2000, t + 2000, cloud_cdr(spec, f));
    if (!s.ok()) return s;
  }
  return w.close();
}

std::string check_sample_message(const SampleSpec& spec, const std::string& topic, const uint8_t* data, size_t size,
                                 int* frame) {
  CdrReader r(data, size);
  std::string e;
  if (topic == kImageTopic) {
    e = read_header(spec, r, "camera_optical_frame", frame);
    if (!e.empty()) return e;
    const uint32_t h = r.u32();
    const uint32_t wd = r.u32();
    const std::string enc = r.string();
    const uint8_t be = r.u8();
    const uint32_t step = r.u32();
    const auto px = r.bytes();
    if (!r.ok()) return "image cut off";
    if (h != 6 || wd != 8 || enc != "bgr8" || be != 0 || step != 24 || px.size() != 144) return "image geometry";
    for (size_t i = 0; i < px.size(); ++i) {
      if (px[i] != static_cast<uint8_t>((7 * i + static_cast<size_t>(*frame)) & 0xFF))
        return "pixel " + std::to_string(i);
    }
    return {};
  }
  if (topic == kTfTopic) {
    if (r.u32() != 2) return "tf: transform count";
    const char* parents[] = {"world", "camera_optical_frame"};
    const char* children[] = {"camera_optical_frame", "projector_optical_frame"};
    for (int k = 0; k < 2; ++k) {
      int fk = -1;
      e = read_header(spec, r, parents[k], &fk);
      if (!e.empty()) return "tf: " + e;
      if (k == 0) *frame = fk;
      if (fk != *frame) return "tf: stamps differ";
      if (r.string() != children[k]) return "tf: child_frame_id";
      const double expect[2][7] = {{0.01 * fk, -0.5, 1.25, 0.0, 0.0, 0.6, 0.8}, {0.1, 0, 0, 0, 0, 0, 1.0}};
      for (double v : expect[k]) {
        if (!near(r.f64(), v)) return "tf: transform value";
      }
    }
    return r.ok() ? "" : "tf cut off";
  }
  if (topic == kCloudTopic) {
    e = read_header(spec, r, "depth_optical_frame", frame);
    if (!e.empty()) return e;
    if (r.u32() != 3 || r.u32() != 4) return "cloud: height/width";
    if (r.u32() != 3) return "cloud: field count";
    const char* names[] = {"x", "y", "z"};
    for (uint32_t k = 0; k < 3; ++k) {
      if (r.string() != names[k] || r.u32() != 4 * k || r.u8() != 7 || r.u32() != 1) return "cloud: field";
    }
    if (r.boolean() || r.u32() != 12 || r.u32() != 48) return "cloud: layout";
    const auto d = r.bytes();
    const bool dense = r.boolean();
    if (!r.ok() || d.size() != 144 || !dense) return "cloud: data";
    for (int i = 0; i < 12; ++i) {
      float xyz[3];
      std::memcpy(xyz, d.data() + 12 * i, 12);
      const float ex[3] = {0.1f * static_cast<float>(i), -0.05f * static_cast<float>(i),
                           1.0f + 0.001f * static_cast<float>(*frame)};
      for (int k = 0; k < 3; ++k) {
        if (std::fabs(xyz[k] - ex[k]) > 1e-6f) return "cloud: point " + std::to_string(i);
      }
    }
    return {};
  }
  return "unexpected topic " + topic;
}

}  // namespace mpar::bag::testing
