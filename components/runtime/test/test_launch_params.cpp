// SPDX-License-Identifier: Apache-2.0
// mpar_launch's parameter values (issue 11, item 12): values written as strings in a launch file
// are read as YAML, as ROS 2 launch reads them, for standalone processes (-p name:=text) and for
// composed nodes (the container spec). Hand-written launch files (tests/launch/) and inline ones.
#include <gtest/gtest.h>
#include <unistd.h>

#include <fstream>
#include <map>
#include <string>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "launch/launch_file.hpp"
#include "mpar/runtime/parameters.hpp"

namespace {

using mpar::launch::LaunchError;
using mpar::launch::LaunchPlan;
namespace rt = mpar::rt;

LaunchPlan load(const std::string& path) {
  mpar::launch::LaunchEnvironment env;
  env.bin_dir = "/opt/mpar/bin";
  env.share_dir = "/opt/mpar/share/mpar";
  env.scratch_dir = ::testing::TempDir();
  return mpar::launch::load_launch_file(path, {}, env);
}

// name -> value text of the `-p name:=text` arguments of a standalone process.
std::map<std::string, std::string> cli_params(const mpar::launch::ProcessSpec& p) {
  std::map<std::string, std::string> out;
  for (std::size_t i = 0; i + 1 < p.argv.size(); ++i) {
    if (p.argv[i] != "-p") continue;
    const std::string& kv = p.argv[i + 1];
    out[kv.substr(0, kv.find(":="))] = kv.substr(kv.find(":=") + 2);
  }
  return out;
}

// name -> value text of the first component of a container spec.
std::map<std::string, std::string> spec_params(const mpar::launch::ProcessSpec& p) {
  std::map<std::string, std::string> out;
  const YAML::Node spec = YAML::Load(p.spec_content);
  for (const auto& kv : spec["components"][0]["parameters"])
    out[kv.first.as<std::string>()] = kv.second.as<std::string>();
  return out;
}

rt::ParameterValue parsed(const std::map<std::string, std::string>& params, const std::string& key) {
  EXPECT_TRUE(params.count(key)) << key;
  return rt::parse_parameter_value(params.count(key) ? params.at(key) : "", key);
}

std::string write_launch(const std::string& name, const std::string& param_lines) {
  const std::string path = ::testing::TempDir() + name + "_" + std::to_string(getpid()) + ".launch.yaml";
  std::ofstream(path) << "launch:\n  - node:\n      pkg: mpar\n      exec: rt_test_param_echo\n      param:\n"
                      << param_lines;
  return path;
}

std::string load_error(const std::string& path) {
  try {
    load(path);
  } catch (const LaunchError& e) {
    return e.what();
  }
  return "no error";
}

TEST(LaunchParams, StringValuesOfAStandaloneNodeAreReadAsYaml) {
  const std::string path = std::string(MPAR_TEST_LAUNCH_DIR) + "/typed_strings.launch.yaml";
  const LaunchPlan plan = load(path);
  ASSERT_EQ(plan.processes.size(), 2U);
  const auto& node = plan.processes[0];
  EXPECT_EQ(node.parameter_source, path + ": launch[2].node");
  const auto p = cli_params(node);
  EXPECT_EQ(std::get<double>(parsed(p, "ratio")), 2.25);
  EXPECT_EQ(std::get<std::int64_t>(parsed(p, "count")), 7);
  EXPECT_EQ(std::get<bool>(parsed(p, "enabled")), true);
  EXPECT_EQ(std::get<std::string>(parsed(p, "label")), "2.0") << "quoted inside the string: stays text";
  EXPECT_EQ(std::get<std::vector<std::string>>(parsed(p, "names")), (std::vector<std::string>{"a", "b"}));
  EXPECT_EQ(std::get<std::vector<double>>(parsed(p, "weights")), (std::vector<double>{0.5, 1.0, 2.5}));
  EXPECT_EQ(std::get<std::vector<std::int64_t>>(parsed(p, "ids")), (std::vector<std::int64_t>{1, 2, 3}))
      << "a YAML list of strings, each read as YAML";
  EXPECT_EQ(std::get<std::vector<bool>>(parsed(p, "flags")), (std::vector<bool>{true, false}));
}

TEST(LaunchParams, StringValuesOfAComposedNodeAreReadAsYaml) {
  const std::string path = std::string(MPAR_TEST_LAUNCH_DIR) + "/typed_strings.launch.yaml";
  const LaunchPlan plan = load(path);
  ASSERT_EQ(plan.processes.size(), 2U);
  const auto& container = plan.processes[1];
  EXPECT_EQ(container.parameter_source, path + ": launch[3].node_container");
  const auto p = spec_params(container);
  EXPECT_EQ(std::get<double>(parsed(p, "ratio")), 0.75) << "a substitution's result is read as YAML too";
  EXPECT_EQ(std::get<std::int64_t>(parsed(p, "count")), -3);
  EXPECT_EQ(std::get<bool>(parsed(p, "enabled")), false);
  EXPECT_EQ(std::get<std::string>(parsed(p, "label")), "key: value");
  EXPECT_EQ(std::get<std::vector<std::string>>(parsed(p, "names")), (std::vector<std::string>{"x", "1", "2"}))
      << "elements of different types make a list of strings, as in launch_ros";
  EXPECT_EQ(std::get<std::vector<double>>(parsed(p, "weights")), (std::vector<double>{1.0, 2.5}));
  EXPECT_TRUE(std::get<std::vector<std::string>>(parsed(p, "ids")).empty()) << "an empty list fits any list type";
  EXPECT_EQ(std::get<std::vector<bool>>(parsed(p, "flags")), (std::vector<bool>{true, false}));
}

TEST(LaunchParams, ValuesNoParameterCanHoldAreRefusedNamingFileEntryAndRule) {
  {
    const std::string path = write_launch("malformed", "        - {name: names, value: \"[a, b\"}\n");
    const std::string e = load_error(path);
    EXPECT_NE(e.find(path + ": launch[0].node.param[0].value: value '[a, b' is not valid YAML"), std::string::npos)
        << e;
  }
  {
    const std::string path = write_launch("map", "        - {name: ratio, value: \"{a: 1}\"}\n");
    const std::string e = load_error(path);
    EXPECT_NE(
        e.find(path + ": launch[0].node.param[0].value: value '{a: 1}' reads as a YAML map; a parameter value is a "
                      "scalar or a list of scalars"),
        std::string::npos)
        << e;
  }
  {
    const std::string path = write_launch("nested", "        - {name: ids, value: \"[[1], 2]\"}\n");
    const std::string e = load_error(path);
    EXPECT_NE(e.find("value '[[1], 2]' is a list with a nested list or map"), std::string::npos) << e;
  }
  {
    const std::string path = write_launch("element", "        - {name: ids, value: [\"[1, 2]\", \"3\"]}\n");
    const std::string e = load_error(path);
    EXPECT_NE(e.find(path + ": launch[0].node.param[0].value[0]: list element '[1, 2]' reads as a YAML list; list "
                            "elements must be scalars"),
              std::string::npos)
        << e;
  }
}

}  // namespace
