# SPDX-License-Identifier: Apache-2.0
# outcome: the one per-frame result type of the cores (mpar::Outcome = mpar::Code + detail).
add_library(mpar_outcome_core SHARED src/outcome.cpp)
add_library(mpar::outcome_core ALIAS mpar_outcome_core)
target_include_directories(mpar_outcome_core PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(mpar_outcome_core PRIVATE mpar::defaults)
install(TARGETS mpar_outcome_core LIBRARY DESTINATION lib)

if(BUILD_TESTING)
  mpar_add_gtest(test_outcome SOURCES test/test_outcome.cpp LIBS mpar_outcome_core)
endif()
