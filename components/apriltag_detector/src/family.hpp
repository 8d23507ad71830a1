// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <memory>
#include <string>

extern "C" {
#include <apriltag/apriltag.h>
}

namespace mpar::apriltag::detail {

struct FamilyDeleter {
  void (*destroy)(apriltag_family_t*) = nullptr;
  void operator()(apriltag_family_t* family) const {
    if (family != nullptr && destroy != nullptr) destroy(family);
  }
};
using FamilyPtr = std::unique_ptr<apriltag_family_t, FamilyDeleter>;

/// Null when the family is unknown.
FamilyPtr create_family(const std::string& name);

}  // namespace mpar::apriltag::detail
