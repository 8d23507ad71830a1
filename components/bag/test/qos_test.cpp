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

}  // namespace
}  // namespace mpar::bag
