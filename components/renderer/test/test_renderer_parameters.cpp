// SPDX-License-Identifier: Apache-2.0
// RendererSettings' parameter table: the README shows it, the defaults keep its rules, and a
// renderer refuses settings that break them (naming every broken rule).
#include <gtest/gtest.h>

#include <cmath>
#include <set>
#include <stdexcept>
#include <string>

#include <mpar/testing/readme_parameters.hpp>

#include "mpar/renderer/renderer.hpp"

namespace mpar::render {
namespace {

TEST(RendererParameters, ReadmeTableIsTheTable) {
  EXPECT_TRUE(mpar::testing::readme_has_parameter_table(MPAR_COMPONENT_README, "renderer",
                                                        params::markdown_table(renderer_parameters())));
}

TEST(RendererParameters, DefaultsKeepEveryRuleAndNamesAreUnique) {
  EXPECT_TRUE(RendererSettings{}.violations("").empty());
  std::set<std::string> names;
  for (const auto& f : renderer_parameters()) EXPECT_TRUE(names.insert(f.name).second) << f.name;
  // Nothing in a renderer changes after its GL objects exist.
  for (const auto& f : renderer_parameters()) EXPECT_EQ(f.change, params::Change::at_start) << f.name;
}

TEST(RendererParameters, EveryBrokenRuleIsListedWithThePrefix) {
  RendererSettings s;
  s.llvmpipe_threads = 65;
  s.max_anisotropy = 0;
  s.shadow_map_scale = std::nan("");
  s.shadow_bias = -1e-6;
  const auto v = s.violations("renderer.");
  ASSERT_EQ(v.size(), 4u);
  for (const char* name :
       {"renderer.llvmpipe_threads", "renderer.max_anisotropy", "renderer.shadow_map_scale", "renderer.shadow_bias"}) {
    bool found = false;
    for (const auto& m : v) found = found || m.rfind(name, 0) == 0;
    EXPECT_TRUE(found) << name;
  }
  EXPECT_THROW(s.validate("test"), std::invalid_argument);
  // Refused before any GL context is made.
  EXPECT_THROW(Renderer{s}, std::invalid_argument);
}

}  // namespace
}  // namespace mpar::render
