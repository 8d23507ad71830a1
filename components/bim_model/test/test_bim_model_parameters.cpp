// SPDX-License-Identifier: Apache-2.0
// BimModelSettings' parameter table: the README shows it, it names exactly the `model:` keys of a
// BIM parameter file, and validate() reports the table's rules and the cross-field ones.
#include <mpar/bim_model/bim_model_file.hpp>
#include <mpar/testing/readme_parameters.hpp>

#include <filesystem>
#include <set>

#include "test_support.hpp"

namespace mpar::bim::test {
namespace {

TEST(BimModelParameters, ReadmeTableIsTheTable) {
  EXPECT_TRUE(mpar::testing::readme_has_parameter_table(MPAR_COMPONENT_README, "bim_model",
                                                        params::markdown_table(bim_model_parameters())));
}

TEST(BimModelParameters, DefaultsKeepTheRulesButAFileMustBeNamed) {
  BimModelSettings s;
  EXPECT_TRUE(params::violations(bim_model_parameters(), s).empty());
  const auto v = s.violations("model");
  ASSERT_EQ(v.size(), 1u);
  EXPECT_EQ(v[0], "model.file = \"\": must name a model file");
  s.file = "x.obj";
  EXPECT_NO_THROW(s.validate());
  std::set<std::string> names;
  for (const auto& f : bim_model_parameters()) EXPECT_TRUE(names.insert(f.name).second) << f.name;
}

// A BIM file written from the table's names and the defaults loads to the defaults: the file's
// keys are the table's.
TEST(BimModelParameters, TheTableNamesTheModelKeysOfABimFile) {
  TempDir dir;
  std::filesystem::create_directories(dir.path("models"));
  dir.write("models/wall.obj", "o wall\nv 0 0 0\nv 1 0 0\nv 1 0 1\nv 0 0 1\nf 1 2 3 4\n");
  BimModelSettings defaults;
  defaults.file = "models/wall.obj";
  std::string yaml = "name: table\nmodel:\n";
  for (const auto& f : bim_model_parameters()) yaml += "  " + f.name + ": " + params::to_string(f.get(defaults)) + "\n";
  yaml += "planned: {}\n";
  const BimModelFile file = load_bim_model_file(dir.write("bim.yaml", yaml));
  BimModelSettings expected = defaults;
  expected.file = dir.path("models/wall.obj");
  for (const auto& f : bim_model_parameters()) EXPECT_EQ(f.get(file.model), f.get(expected)) << f.name;
}

TEST(BimModelParameters, EveryBrokenRuleIsListed) {
  BimModelSettings s;
  s.file = "x.obj";
  s.scale = -1.0;
  s.sample_spacing_m = 0.0;
  s.translation_m.x() = INFINITY;
  s.rotation_rpy_deg.y() = NAN;
  const auto v = s.violations();
  ASSERT_EQ(v.size(), 4u);
  EXPECT_EQ(v[0], "rotation_rpy_deg = [0.0, nan, 0.0]: must be a number, not NaN");
  EXPECT_EQ(v[1], "scale = -1.0: must be [0.0001, 10000]");
  EXPECT_EQ(v[2], "sample_spacing_m = 0.0: must be (0.0005, 0.5] m");
  EXPECT_EQ(v[3], "translation_m = [inf, 0.0, 0.0]: must be finite");
}

}  // namespace
}  // namespace mpar::bim::test
