// SPDX-License-Identifier: Apache-2.0
#include "mpar/testing/readme_parameters.hpp"

#include <cstdlib>
#include <fstream>
#include <sstream>

#include <mpar/params/param_table.hpp>

namespace mpar::testing {

::testing::AssertionResult readme_has_parameter_table(const std::string& readme_path, const std::string& id,
                                                      const std::string& table) {
  std::ifstream in(readme_path);
  if (!in) return ::testing::AssertionFailure() << readme_path << ": cannot be read";
  std::stringstream text;
  text << in.rdbuf();
  const std::string readme = text.str();
  const auto block = params::readme_block(readme, id);
  if (!block) {
    return ::testing::AssertionFailure() << readme_path << ": no '<!-- parameters:" << id
                                         << " begin -->' ... '<!-- parameters:" << id << " end -->' block";
  }
  if (*block == table) return ::testing::AssertionSuccess();
  const char* update = std::getenv("MPAR_UPDATE_READMES");
  if (update && std::string(update) == "1") {
    std::ofstream(readme_path) << params::replace_readme_block(readme, id, table);
    return ::testing::AssertionSuccess() << readme_path << ": parameter table '" << id << "' rewritten";
  }
  return ::testing::AssertionFailure() << readme_path << ": parameter table '" << id
                                       << "' differs from the settings' table (run the test with "
                                          "MPAR_UPDATE_READMES=1 to rewrite it). Expected:\n"
                                       << table;
}

}  // namespace mpar::testing
