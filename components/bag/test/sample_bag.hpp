// SPDX-License-Identifier: Apache-2.0
#pragma once
// Deterministic sample bag (Image, TFMessage, PointCloud2 with real CDR payloads). The Node
// interop scripts in tests/mcap_interop compute the same values from the same formulas.

#include <cstdint>
#include <string>
#include <vector>

#include "mpar/bag/status.hpp"
#include "mpar/bag/writer.hpp"

namespace mpar::bag::testing {

struct SampleSpec {
  int frames = 30;
  uint64_t t0_ns = 1700000000000000000ull;
  uint64_t period_ns = 33333333;
};

inline constexpr const char* kImageTopic = "/camera/image_raw";
inline constexpr const char* kTfTopic = "/tf";
inline constexpr const char* kCloudTopic = "/camera/depth/points";

/// Image: 8x6 bgr8, frame_id camera_optical_frame, data[i] = (7 i + frame) mod 256.
std::vector<uint8_t> image_cdr(const SampleSpec& spec, int frame);
/// TFMessage: world->camera_optical_frame t=(0.01 frame, -0.5, 1.25) q=(0,0,0.6,0.8);
/// camera_optical_frame->projector_optical_frame t=(0.1,0,0) q=(0,0,0,1).
std::vector<uint8_t> tf_cdr(const SampleSpec& spec, int frame);
/// PointCloud2: 4x3 xyz float32, point i = (0.1 i, -0.05 i, 1 + 0.001 frame).
std::vector<uint8_t> cloud_cdr(const SampleSpec& spec, int frame);

/// Log times: image at stamp, tf at stamp + 1 us, cloud at stamp + 2 us.
Status write_sample_bag(const std::string& path, const WriterOptions& options, const SampleSpec& spec);

/// Decodes `data` as the sample message of `topic` and compares every field with the formulas;
/// returns "" when all agree, else what differs. *frame receives the decoded frame number.
std::string check_sample_message(const SampleSpec& spec, const std::string& topic, const uint8_t* data, size_t size,
                                 int* frame);

}  // namespace mpar::bag::testing
