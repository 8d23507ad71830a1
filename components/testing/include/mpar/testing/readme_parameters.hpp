// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <string>

#include <gtest/gtest.h>

namespace mpar::testing {

/// Success when the block `<!-- parameters:<id> begin/end -->` of the README at `readme_path` is
/// exactly `table` (params::markdown_table of the settings' table). On a mismatch the failure shows
/// the expected block; with MPAR_UPDATE_READMES=1 in the environment the README is rewritten
/// instead (then review the diff and commit it).
::testing::AssertionResult readme_has_parameter_table(const std::string& readme_path, const std::string& id,
                                                      const std::string& table);

}  // namespace mpar::testing
