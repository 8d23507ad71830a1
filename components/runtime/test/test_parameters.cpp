// SPDX-License-Identifier: Apache-2.0
#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>

#include "mpar/runtime/node.hpp"

using namespace mpar::rt;

namespace {

std::string write_file(const std::string& name, const std::string& text) {
  const std::string path = ::testing::TempDir() + name;
  std::ofstream(path) << text;
  return path;
}

// A node that declares a few typed parameters like a real component would.
class Configured : public Node {
 public:
  explicit Configured(const NodeOptions& o) : Node(o) {
    ParameterDescriptor size;
    size.min = 0.001;
    size.max = 2.0;
    tag_size_m = declare_parameter<double>("tag_size_m", 0.1, size);
    ParameterDescriptor threads;
    threads.min = 1;
    threads.max = 8;
    nthreads = declare_parameter<int>("nthreads", 2, threads);
    ParameterDescriptor family;
    family.choices = {"tag36h11", "tag25h9"};
    this->family = declare_parameter<std::string>("family", "tag36h11", family);
    ParameterDescriptor ro;
    ro.read_only = true;
    frame = declare_parameter<std::string>("frame_id", "camera", ro);
    k = declare_parameter<std::vector<double>>("k", {1.0, 2.0});
    finalize_parameters();
  }
  double tag_size_m;
  std::int64_t nthreads;
  std::string family;
  std::string frame;
  std::vector<double> k;
};

NodeOptions options(const std::string& file, const std::string& ns = "/") {
  NodeOptions o;
  o.name = "detector";
  o.namespace_ = ns;
  o.parameter_files = {file};
  return o;
}

// Expects construction to throw a ParameterError whose message contains every fragment.
void expect_error(const NodeOptions& o, std::vector<std::string> fragments) {
  try {
    Configured c(o);
    FAIL() << "construction succeeded";
  } catch (const ParameterError& e) {
    for (const auto& f : fragments)
      EXPECT_NE(std::string(e.what()).find(f), std::string::npos) << e.what() << "\nlacks: " << f;
  }
}

}  // namespace

TEST(Parameters, LoadsValuesWildcardsAndNamespaces) {
  const auto f = write_file("ok.yaml", R"(
/**:
  ros__parameters:
    unknown_to_everyone: 1
/robot1/detector:
  ros__parameters:
    tag_size_m: 0.162
    nthreads: 3
    family: tag25h9
    k: [3, 4.5]
)");
  Configured c(options(f, "/robot1"));
  EXPECT_DOUBLE_EQ(c.tag_size_m, 0.162);
  EXPECT_EQ(c.nthreads, 3);
  EXPECT_EQ(c.family, "tag25h9");
  ASSERT_EQ(c.k.size(), 2u);
  EXPECT_DOUBLE_EQ(c.k[0], 3.0);
  EXPECT_DOUBLE_EQ(c.k[1], 4.5);
}

TEST(Parameters, NestedNamespaceKeysAndIntegerForDouble) {
  const auto f = write_file("nested.yaml", "robot1:\n  detector:\n    ros__parameters:\n      tag_size_m: 1\n");
  Configured c(options(f, "/robot1"));
  EXPECT_DOUBLE_EQ(c.tag_size_m, 1.0);
}

TEST(Parameters, CommandLineOverridesFile) {
  const auto f = write_file("cli.yaml", "detector:\n  ros__parameters:\n    nthreads: 3\n");
  auto o = options(f);
  o.parameter_overrides = {{"nthreads", "5"}};
  Configured c(o);
  EXPECT_EQ(c.nthreads, 5);
}

TEST(Parameters, UnknownKeyNamesFileNodeAndKey) {
  const auto f = write_file("unknown.yaml", "detector:\n  ros__parameters:\n    tag_sise_m: 0.1\n");
  expect_error(options(f), {f, "node '/detector'", "unknown parameter 'tag_sise_m'", "tag_size_m"});
}

TEST(Parameters, WrongTypeNamesFileNodeAndKey) {
  const auto f = write_file("type.yaml", "detector:\n  ros__parameters:\n    nthreads: two\n");
  expect_error(options(f), {f, "node '/detector'", "parameter 'nthreads'", "expected integer, got string"});
  const auto g = write_file("type2.yaml", "detector:\n  ros__parameters:\n    nthreads: 2.5\n");
  expect_error(options(g), {g, "parameter 'nthreads'", "expected integer, got double"});
}

TEST(Parameters, OutOfRangeNamesFileNodeAndKey) {
  const auto f = write_file("range.yaml", "detector:\n  ros__parameters:\n    tag_size_m: -0.1\n");
  expect_error(options(f), {f, "node '/detector'", "parameter 'tag_size_m'", "out of range [0.001, 2]"});
  const auto g = write_file("choice.yaml", "detector:\n  ros__parameters:\n    family: tagXYZ\n");
  expect_error(options(g), {g, "parameter 'family'", "not one of: tag36h11, tag25h9"});
}

TEST(Parameters, MalformedYamlNamesFileLineAndNode) {
  const auto f = write_file("bad.yaml", "detector:\n  ros__parameters:\n    tag_size_m: [0.1\n    nthreads: 2\n");
  expect_error(options(f), {f + ":", "malformed YAML", "node '/detector'"});
}

TEST(Parameters, CommandLineNullIsTheString) {
  EXPECT_EQ(std::get<std::string>(parse_parameter_value("null", "test")), "null");
  EXPECT_EQ(std::get<std::string>(parse_parameter_value("", "test")), "");
  EXPECT_EQ(std::get<std::int64_t>(parse_parameter_value("3", "test")), 3);
  EXPECT_EQ(std::get<std::vector<double>>(parse_parameter_value("[1, 2.5]", "test")).size(), 2u);
}

TEST(Parameters, MissingFileNamesIt) {
  expect_error(options("/nonexistent/params.yaml"), {"/nonexistent/params.yaml", "cannot open", "/detector"});
}

TEST(Parameters, NullValueAndNotAMapAreErrors) {
  const auto f = write_file("null.yaml", "detector:\n  ros__parameters:\n    tag_size_m:\n");
  expect_error(options(f), {f, "parameter 'tag_size_m'", "null"});
  const auto g = write_file("notmap.yaml", "detector:\n  ros__parameters: 3\n");
  expect_error(options(g), {g, "must be a map"});
}

TEST(Parameters, ReadOnlyAndRangeAtRunTime) {
  const auto f = write_file("rt.yaml", "");
  Configured c(options(f));
  EXPECT_THROW(c.set_parameter("frame_id", std::string("x")), ParameterError);
  EXPECT_THROW(c.set_parameter("nthreads", std::int64_t{99}), ParameterError);
  EXPECT_THROW(c.set_parameter("nthreads", std::string("3")), ParameterError);
  c.set_parameter("nthreads", std::int64_t{4});
  EXPECT_EQ(c.get_parameter<int>("nthreads"), 4);
  EXPECT_THROW(c.get_parameter<double>("nope"), ParameterError);
}

TEST(Parameters, ChangeCallbacksSeeRunTimeSetsAndCanRefuse) {
  const auto f = write_file("cb.yaml", "");
  Configured c(options(f));
  std::vector<std::string> seen;
  c.add_parameter_change_callback([&](const std::string& name, const ParameterValue& v) -> Node::SetParameterResult {
    seen.push_back(name + "=" + parameter_value_to_string(v));
    if (name == "nthreads" && std::get<std::int64_t>(v) == 3) return {false, "three threads are not allowed"};
    return {true, ""};
  });
  auto r = c.try_set_parameter("nthreads", std::int64_t{5});
  EXPECT_TRUE(r.successful) << r.reason;
  EXPECT_EQ(c.get_parameter<int>("nthreads"), 5);
  r = c.try_set_parameter("nthreads", std::int64_t{3});
  EXPECT_FALSE(r.successful);
  EXPECT_EQ(r.reason, "set: node '/detector': parameter 'nthreads': refused: three threads are not allowed");
  EXPECT_EQ(c.get_parameter<int>("nthreads"), 5) << "a refused change leaves the value";
  // Read-only, out of range and wrong type are refused before any callback runs.
  r = c.try_set_parameter("frame_id", std::string("x"));
  EXPECT_FALSE(r.successful);
  EXPECT_NE(r.reason.find("parameter 'frame_id' is read-only"), std::string::npos) << r.reason;
  EXPECT_FALSE(c.try_set_parameter("nthreads", std::int64_t{99}).successful);
  EXPECT_FALSE(c.try_set_parameter("nthreads", std::string("2")).successful);
  EXPECT_EQ(seen, (std::vector<std::string>{"nthreads=5", "nthreads=3"}));
}

TEST(Parameters, FileValuesEqualToTheDefaultAreListed) {
  const auto f = write_file("restated.yaml", "detector:\n  ros__parameters:\n    nthreads: 2\n    tag_size_m: 0.2\n");
  NodeOptions o = options(f);
  o.parameter_overrides = {{"family", "tag36h11"}};  // the command line is not a shipped file
  Configured c(o);
  EXPECT_EQ(c.overrides_equal_to_defaults(), std::vector<std::string>{f + ": nthreads"});
}

TEST(Parameters, UseSimTimeIsDeclaredEverywhere) {
  const auto f = write_file("sim.yaml", "/**:\n  ros__parameters:\n    use_sim_time: true\n");
  Configured c(options(f));
  EXPECT_TRUE(c.clock()->use_sim_time());
  EXPECT_EQ(c.now().ns, 0);  // no clock message yet
}
