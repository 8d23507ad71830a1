// SPDX-License-Identifier: Apache-2.0
// The parameter table: accessors, rules, messages and the generated README table, on a settings
// struct made for the test (every member kind a component uses).
#include <gtest/gtest.h>

#include <cmath>

#include <mpar/params/param_table.hpp>

namespace {

using namespace mpar;

enum class Mode { fast, exact };

struct Inner {
  double gate_m = 0.05;
};

struct Example {
  std::string family = "tag36h11";
  double rate_hz = 30.0;
  int threads = 1;
  std::uint32_t seed = 7;
  std::uint64_t bytes = 1u << 20;
  bool enabled = true;
  Mode mode = Mode::fast;
  Inner inner;
  std::vector<double> stages_m{0.1, 0.05};
};

const params::Table<Example>& example_table() {
  static const params::Table<Example> t = {
      params::field("family", &Example::family, "", "tag family").one_of({"tag36h11", "tag25h9"}),
      params::field("rate_hz", &Example::rate_hz, "Hz", "frame rate").above(0.0).at_most(120.0).live(),
      params::field("threads", &Example::threads, "", "worker threads").range(1, 64),
      params::field("seed", &Example::seed, "", "random seed"),
      params::field("bytes", &Example::bytes, "", "a 64-bit unsigned size"),
      params::field("enabled", &Example::enabled, "", "on | off switch"),
      params::choice("mode", &Example::mode, {{"fast", Mode::fast}, {"exact", Mode::exact}}, "search mode"),
      params::field("inner.gate_m", &Example::inner, &Inner::gate_m, "m", "gate").at_least(0.0).live(),
      params::field("stages_m", &Example::stages_m, "m", "stage distances").above(0.0),
  };
  return t;
}

TEST(ParamTable, AccessorsReadAndWriteTheMembers) {
  const auto& t = example_table();
  Example s;
  EXPECT_EQ(std::get<std::string>(params::find(t, "family")->get(s)), "tag36h11");
  EXPECT_EQ(std::get<std::int64_t>(params::find(t, "threads")->get(s)), 1);
  EXPECT_EQ(std::get<std::int64_t>(params::find(t, "seed")->get(s)), 7);
  EXPECT_EQ(std::get<std::string>(params::find(t, "mode")->get(s)), "fast");
  EXPECT_DOUBLE_EQ(std::get<double>(params::find(t, "inner.gate_m")->get(s)), 0.05);
  params::find(t, "threads")->set(s, std::int64_t{4});
  params::find(t, "mode")->set(s, std::string("exact"));
  params::find(t, "inner.gate_m")->set(s, 0.2);
  params::find(t, "stages_m")->set(s, std::vector<double>{0.3});
  EXPECT_EQ(s.threads, 4);
  EXPECT_EQ(s.mode, Mode::exact);
  EXPECT_DOUBLE_EQ(s.inner.gate_m, 0.2);
  EXPECT_EQ(s.stages_m, std::vector<double>{0.3});
  EXPECT_EQ(params::find(t, "nope"), nullptr);
}

TEST(ParamTable, UnrepresentableValuesAreRefused) {
  const auto& t = example_table();
  Example s;
  EXPECT_THROW(params::find(t, "threads")->set(s, std::int64_t{1} << 40), std::invalid_argument);
  EXPECT_THROW(params::find(t, "seed")->set(s, std::int64_t{-1}), std::invalid_argument);
  EXPECT_THROW(params::find(t, "mode")->set(s, std::string("slow")), std::invalid_argument);
  EXPECT_THROW(params::find(t, "bytes")->set(s, std::int64_t{-1}), std::invalid_argument);
  params::find(t, "bytes")->set(s, std::int64_t{1} << 40);  // uint64_t takes every non-negative int64
  EXPECT_EQ(s.bytes, std::uint64_t{1} << 40);
  EXPECT_EQ(s.threads, 1);
  // An unsigned member gets min 0 without saying so.
  EXPECT_EQ(params::find(t, "seed")->min, 0.0);
}

TEST(ParamTable, DefaultsPassAndEachBrokenRuleIsNamed) {
  const auto& t = example_table();
  EXPECT_TRUE(params::violations(t, Example{}).empty());
  Example s;
  s.family = "qr";
  s.rate_hz = 0.0;  // exclusive minimum
  s.threads = 65;
  s.inner.gate_m = std::nan("");
  s.stages_m = {0.1, -0.1};
  const auto v = params::violations(t, s, "x.");
  ASSERT_EQ(v.size(), 5u);
  EXPECT_EQ(v[0], "x.family = \"qr\": must be one of tag36h11, tag25h9");
  EXPECT_EQ(v[1], "x.rate_hz = 0.0: must be (0, 120] Hz");
  EXPECT_EQ(v[2], "x.threads = 65: must be [1, 64]");
  EXPECT_EQ(v[3], "x.inner.gate_m = nan: must be a number, not NaN");
  EXPECT_EQ(v[4], "x.stages_m = [0.1, -0.1]: must be > 0 m");
}

TEST(ParamTable, ThrowIfAnyListsEveryViolationAfterTheSource) {
  EXPECT_NO_THROW(params::throw_if_any("f.yaml", {}));
  try {
    params::throw_if_any("f.yaml", {"a = 1: must be ≥ 2", "b = 0: must be > 0"});
    FAIL() << "no throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "f.yaml: invalid settings:\n  a = 1: must be ≥ 2\n  b = 0: must be > 0");
  }
}

TEST(ParamTable, MarkdownTableHasOneRowPerFieldWithDefaultsAndRules) {
  const std::string md = params::markdown_table(example_table());
  EXPECT_NE(md.find("| `rate_hz` | double | `30.0` | Hz | (0, 120] Hz | live | frame rate |"), std::string::npos) << md;
  EXPECT_NE(md.find("| `family` | string | `\"tag36h11\"` |  | `tag36h11` \\| `tag25h9` | restart | tag family |"),
            std::string::npos)
      << md;
  EXPECT_NE(md.find("| `stages_m` | double array | `[0.1, 0.05]` | m |"), std::string::npos) << md;
  EXPECT_NE(md.find("on \\| off switch"), std::string::npos) << "a | in a doc must not split the row";
  EXPECT_EQ(std::count(md.begin(), md.end(), '\n'), 2 + 9);
}

TEST(ParamTable, ReadmeBlockIsFoundAndReplaced) {
  const std::string readme = "# X\n<!-- parameters:x begin -->\nold\n<!-- parameters:x end -->\ntail\n";
  ASSERT_TRUE(params::readme_block(readme, "x"));
  EXPECT_EQ(*params::readme_block(readme, "x"), "old\n");
  EXPECT_FALSE(params::readme_block(readme, "y"));
  EXPECT_EQ(params::replace_readme_block(readme, "x", "new\n"),
            "# X\n<!-- parameters:x begin -->\nnew\n<!-- parameters:x end -->\ntail\n");
  EXPECT_THROW(params::replace_readme_block(readme, "y", ""), std::invalid_argument);
}

}  // namespace

namespace {

struct Outer {
  Inner first;
  Inner second;
};

const params::Table<Inner>& inner_table() {
  static const params::Table<Inner> t = {
      params::field("gate_m", &Inner::gate_m, "m", "association gate").above(0.0).at_most(1.0).live()};
  return t;
}

}  // namespace

// A struct holding another component's settings reuses that table: names are prefixed, rules,
// units, docs and run-time change carried over, and each row reaches its own nested member.
TEST(ParamTable, NestedTablesArePrefixedAndReachTheirMember) {
  params::Table<Outer> t = params::nested("first", &Outer::first, inner_table());
  for (auto& row : params::nested("second", &Outer::second, inner_table())) t.push_back(std::move(row));
  ASSERT_EQ(t.size(), 2u);
  EXPECT_EQ(t[0].name, "first.gate_m");
  EXPECT_EQ(t[1].name, "second.gate_m");
  EXPECT_EQ(t[1].unit, "m");
  EXPECT_EQ(t[1].doc, "association gate");
  EXPECT_EQ(t[1].change, params::Change::live);
  Outer o;
  t[1].set(o, params::Value(0.2));
  EXPECT_DOUBLE_EQ(o.second.gate_m, 0.2);
  EXPECT_DOUBLE_EQ(o.first.gate_m, 0.05);
  EXPECT_DOUBLE_EQ(std::get<double>(t[0].get(o)), 0.05);
  o.first.gate_m = 3.0;
  const auto v = params::violations(t, o);
  ASSERT_EQ(v.size(), 1u);
  EXPECT_NE(v[0].find("first.gate_m = 3"), std::string::npos) << v[0];
}
