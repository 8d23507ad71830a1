// SPDX-License-Identifier: Apache-2.0
#include "family.hpp"

#include <array>
#include <utility>

extern "C" {
#include <apriltag/tag16h5.h>
#include <apriltag/tag25h9.h>
#include <apriltag/tag36h11.h>
#include <apriltag/tagStandard41h12.h>
}

#include "mpar/apriltag_detector/detector.hpp"

namespace mpar::apriltag {
namespace {

struct FamilyEntry {
  const char* name;
  apriltag_family_t* (*create)();
  void (*destroy)(apriltag_family_t*);
};

constexpr std::array<FamilyEntry, 4> kFamilies{{
    {"tag36h11", tag36h11_create, tag36h11_destroy},
    {"tag25h9", tag25h9_create, tag25h9_destroy},
    {"tag16h5", tag16h5_create, tag16h5_destroy},
    {"tagStandard41h12", tagStandard41h12_create, tagStandard41h12_destroy},
}};

}  // namespace

bool is_supported_family(const std::string& family) {
  for (const auto& entry : kFamilies) {
    if (family == entry.name) return true;
  }
  return false;
}

std::vector<std::string> supported_families() {
  std::vector<std::string> names;
  for (const auto& entry : kFamilies) names.emplace_back(entry.name);
  return names;
}

namespace detail {

FamilyPtr create_family(const std::string& name) {
  for (const auto& entry : kFamilies) {
    if (name == entry.name) return FamilyPtr(entry.create(), FamilyDeleter{entry.destroy});
  }
  return FamilyPtr(nullptr, FamilyDeleter{});
}

}  // namespace detail
}  // namespace mpar::apriltag
