// SPDX-License-Identifier: Apache-2.0
#include <gtest/gtest.h>

#include <set>

#include <mpar/outcome/outcome.hpp>

namespace {

TEST(Outcome, UsableIsOkOrDegraded) {
  EXPECT_TRUE(mpar::Outcome::success().ok());
  EXPECT_TRUE(mpar::Outcome::success().usable());
  const auto degraded = mpar::Outcome::failure(mpar::Code::degraded, "rms 1.4 px > 1.0");
  EXPECT_FALSE(degraded.ok());
  EXPECT_TRUE(degraded.usable());
  EXPECT_FALSE(mpar::Outcome::failure(mpar::Code::diverged, "step 0.3 m").usable());
}

TEST(Outcome, EveryCodeHasItsOwnName) {
  std::set<std::string> names;
  for (int c = 0; c <= static_cast<int>(mpar::Code::internal_error); ++c) {
    const std::string n = mpar::code_name(static_cast<mpar::Code>(c));
    EXPECT_NE(n, "unknown") << c;
    EXPECT_TRUE(names.insert(n).second) << n;
  }
  EXPECT_EQ(mpar::Outcome::failure(mpar::Code::stale, "pose 0.4 s old").to_string(), "stale: pose 0.4 s old");
  EXPECT_EQ(mpar::Outcome::success().to_string(), "ok");
}

}  // namespace
