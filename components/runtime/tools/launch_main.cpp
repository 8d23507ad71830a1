// SPDX-License-Identifier: Apache-2.0
// mpar_launch FILE [name:=value ...]: runs a bringup YAML (processes, containers, components).
#include <sys/stat.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <exception>
#include <map>
#include <string>

#include "launch/launch_file.hpp"
#include "launch/process_supervisor.hpp"
#include "mpar/runtime/component.hpp"

int main(int argc, char** argv) {
  if (argc < 2 || std::string(argv[1]) == "--help" || std::string(argv[1]) == "-h") {
    std::fprintf(stderr, "usage: mpar_launch FILE.launch.yaml [name:=value ...]\n");
    return argc < 2 ? 2 : 0;
  }
  std::map<std::string, std::string> args;
  for (int i = 2; i < argc; ++i) {
    const std::string a = argv[i];
    const auto sep = a.find(":=");
    if (sep == std::string::npos || sep == 0) {
      std::fprintf(stderr, "mpar_launch: argument '%s' must be name:=value\n", a.c_str());
      return 2;
    }
    args[a.substr(0, sep)] = a.substr(sep + 2);
  }
  try {
    mpar::launch::LaunchEnvironment env;
    env.bin_dir = mpar::rt::executable_dir();
    env.share_dir = mpar::rt::share_dir();
    const char* tmp = std::getenv("TMPDIR");
    env.scratch_dir = std::string(tmp ? tmp : "/tmp");
    env.scratch_dir += "/mpar_launch_" + std::to_string(getpid());
    mkdir(env.scratch_dir.c_str(), 0700);
    const auto plan = mpar::launch::load_launch_file(argv[1], args, env);
    const char* timeout = std::getenv("MPAR_LAUNCH_STOP_TIMEOUT_S");
    const int code = mpar::launch::supervise(plan, timeout ? std::atof(timeout) : 10.0);
    rmdir(env.scratch_dir.c_str());
    return code;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "mpar_launch: %s\n", e.what());
    return 1;
  }
}
