// SPDX-License-Identifier: Apache-2.0
#include <gtest/gtest.h>

#include "mpar/bag/qos.hpp"

namespace mpar::bag {
namespace {

TEST(Qos, NumericFormAsHumbleAndIronWriteIt) {
  const std::string y = qos_profiles_to_yaml({QosProfile::sensor_data()});
  EXPECT_EQ(y,
            "- history: 1\n  depth: 5\n  reliability: 2\n  durability: 2\n  deadline:\n    sec: 9223372036\n"
            "    nsec: 854775807\n  lifespan:\n    sec: 9223372036\n    nsec: 854775807\n  liveliness: 1\n"
            "  liveliness_lease_duration:\n    sec: 9223372036\n    nsec: 854775807\n"
            "  avoid_ros_namespace_conventions: false");
}

TEST(Qos, NamedFormAsJazzyWritesIt) {
  QosProfile q = QosProfile::latched();
  q.deadline_ns = 1500000000;
  const std::string y = qos_profiles_to_yaml({q, QosProfile::default_profile()}, QosYamlStyle::kNamed);
  EXPECT_EQ(y.find("- history: keep_last\n  depth: 1\n  reliability: reliable\n  durability: transient_local\n"
                   "  deadline:\n    sec: 1\n    nsec: 500000000\n"),
            0u)
      << y;
  EXPECT_NE(y.find("\n- history: keep_last\n  depth: 10\n  reliability: reliable\n  durability: volatile\n"),
            std::string::npos)
      << y;
  EXPECT_EQ(qos_profiles_to_yaml({}), "");
}

TEST(Qos, ParsesBothStylesBack) {
  QosProfile latched = QosProfile::latched();
  for (const auto style : {QosYamlStyle::kNumeric, QosYamlStyle::kNamed}) {
    std::string error;
    const auto back = qos_profiles_from_yaml(qos_profiles_to_yaml({QosProfile::sensor_data(), latched}, style), &error);
    ASSERT_EQ(back.size(), 2U) << error;
    EXPECT_EQ(back[0].reliability, QosProfile::Reliability::kBestEffort);
    EXPECT_EQ(back[0].depth, 5U);
    EXPECT_EQ(back[1].durability, QosProfile::Durability::kTransientLocal);
    EXPECT_EQ(back[1].reliability, QosProfile::Reliability::kReliable);
    EXPECT_EQ(back[1].history, QosProfile::History::kKeepLast);
  }
  EXPECT_TRUE(qos_profiles_from_yaml("").empty());
}

TEST(Qos, MalformedProfilesAreErrorsNamingTheKey) {
  std::string error;
  EXPECT_TRUE(qos_profiles_from_yaml("- reliability: sometimes\n", &error).empty());
  EXPECT_NE(error.find("reliability"), std::string::npos) << error;
  EXPECT_TRUE(qos_profiles_from_yaml("- durability: 7\n", &error).empty());
  EXPECT_NE(error.find("durability"), std::string::npos) << error;
  EXPECT_TRUE(qos_profiles_from_yaml("{history: 1}", &error).empty());
  EXPECT_NE(error.find("sequence"), std::string::npos) << error;
  EXPECT_TRUE(qos_profiles_from_yaml("- [unclosed", &error).empty());
  EXPECT_FALSE(error.empty());
}

}  // namespace
}  // namespace mpar::bag
