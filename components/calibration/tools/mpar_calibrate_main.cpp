// SPDX-License-Identifier: Apache-2.0
// mpar_calibrate: runs one calibration (or, with --check, one check of the current files) against
// a rig reached through topics (camera/image_raw in, projector/image out), then exits with the
// run's code: 0 calibrated / within limits, 3 recalibrate, 1 failed, 2 bad arguments.
#include <chrono>
#include <cstdio>
#include <iostream>
#include <string>
#include <thread>
#include <vector>

#include <mpar/runtime/component.hpp>
#include <mpar/runtime/executor.hpp>

#include "../src/node/calibration_component.hpp"

namespace {

const char* kUsage =
    "usage: mpar_calibrate [--check] [--key] [--dir DIR] [--threads N] [--ros-args ...]\n"
    "  runs node 'calibration' in /mpar (as the bringups do): pass the bringup's parameter file,\n"
    "  e.g. --ros-args --params-file install/mpar/share/mpar/params/robot_calibrate.yaml\n"
    "  --check     measure how far the files in the calibration dir are off (exit 3: recalibrate)\n"
    "  --key       capture a view when Enter is pressed (q + Enter: solve with the views so far)\n"
    "  --dir DIR   calibration_dir: where camera.yaml, projector.yaml, camera_projector_extrinsics.yaml\n"
    "              are written (calibrate) or read (check); the report goes to DIR/report\n"
    "  parameters: the calibration component's (components/calibration/README.md), e.g.\n"
    "              --ros-args -p settle_frames:=3 -p board:=checkerboard\n";

}  // namespace

int main(int argc, char** argv) {
  namespace rt = mpar::rt;
  rt::install_signal_handlers();
  try {
    std::vector<std::string> rest;
    // Named and placed as the bringups run it (node "calibration" in /mpar), so the same
    // parameter files apply (--ros-args --params-file params/robot_calibrate.yaml) and the topics
    // are the drivers'; -r __ns:=/other or -r __node:=other move it.
    rt::NodeOptions options = rt::NodeOptions::from_arguments(argc, argv, "calibration", &rest);
    if (options.namespace_.empty() || options.namespace_ == "/") {
      bool ns_given = false;
      for (int i = 1; i < argc; ++i) ns_given = ns_given || std::string(argv[i]).rfind("__ns:=", 0) == 0;
      if (!ns_given) options.namespace_ = "/mpar";
    }
    std::size_t threads = 2;
    bool key = false;
    for (std::size_t i = 0; i < rest.size(); ++i) {
      if (rest[i] == "--check") {
        options.parameter_overrides.emplace_back("mode", "check");
      } else if (rest[i] == "--key") {
        key = true;
        options.parameter_overrides.emplace_back("capture", "on_request");
      } else if (rest[i] == "--dir" && i + 1 < rest.size()) {
        options.parameter_overrides.emplace_back("calibration_dir", "'" + rest[++i] + "'");
      } else if (rest[i] == "--threads" && i + 1 < rest.size()) {
        const std::string n = rest[++i];
        if (n.empty() || n.find_first_not_of("0123456789") != std::string::npos || std::stoul(n) < 1) {
          std::fprintf(stderr, "mpar_calibrate: --threads '%s': must be a whole number >= 1\n", n.c_str());
          return 2;
        }
        threads = static_cast<std::size_t>(std::stoul(n));
      } else if (rest[i] == "--help" || rest[i] == "-h") {
        std::fputs(kUsage, stdout);
        return 0;
      } else {
        std::fprintf(stderr, "mpar_calibrate: unknown argument '%s'\n%s", rest[i].c_str(), kUsage);
        return 2;
      }
    }
    options.parameter_overrides.emplace_back("shutdown_when_done", "true");
    auto node = std::static_pointer_cast<mpar::calibration::CalibrationComponent>(
        rt::make_component("mpar::calibration::CalibrationComponent", options));
    rt::Executor executor(threads);
    executor.add_node(node);
    executor.start();
    std::thread keys;
    if (key) {
      // Reads lines until the run ends or stdin closes; detached at exit (a blocking read).
      keys = std::thread([node] {
        std::string line;
        while (rt::ok() && std::getline(std::cin, line)) {
          if (line == "q") {
            node->request_finish();
            return;
          }
          node->request_capture();
        }
      });
      keys.detach();
    }
    const auto start = std::chrono::steady_clock::now();
    bool warned = false;
    while (rt::ok() && !node->wait_finished(std::chrono::milliseconds(200))) {
      if (!warned && node->frames_received() == 0 &&
          std::chrono::steady_clock::now() - start > std::chrono::seconds(5)) {
        std::fprintf(stderr,
                     "mpar_calibrate: no frame on %s after 5 s: is the camera driver running in this namespace?\n",
                     node->resolve_topic("camera/image_raw").c_str());
        warned = true;
      }
    }
    executor.stop();
    if (!node->wait_finished(std::chrono::milliseconds(0))) {
      std::fprintf(stderr, "mpar_calibrate: interrupted before the run ended; no file was written\n");
      return 1;
    }
    const auto result = node->result();
    std::fprintf(stderr, "mpar_calibrate: %s\n", result.outcome.to_string().c_str());
    for (const auto& f : result.written_files) std::fprintf(stderr, "  wrote %s\n", f.c_str());
    return result.exit_code();
  } catch (const std::exception& e) {
    std::fprintf(stderr, "mpar_calibrate: %s\n", e.what());
    return 1;
  }
}
