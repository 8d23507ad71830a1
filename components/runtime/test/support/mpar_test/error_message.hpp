// SPDX-License-Identifier: Apache-2.0
#pragma once
// Test helper: runs `fn`, expects std::invalid_argument, returns its message (for checking that
// an error names the key and the rule).
#include <stdexcept>
#include <string>

#include <gtest/gtest.h>

namespace mpar_test {

template <typename Fn>
std::string invalid_argument_message(Fn&& fn) {
  try {
    fn();
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  ADD_FAILURE() << "expected std::invalid_argument";
  return {};
}

}  // namespace mpar_test
