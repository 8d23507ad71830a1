# SPDX-License-Identifier: Apache-2.0
# mpar_testing: test helpers that more than one component's tests or benchmarks use. Only tests and
# benchmarks link it (STATIC); no CMake file reaches into another component's test/ folder instead
# (the core_purity test checks that).
find_package(OpenCV REQUIRED COMPONENTS core imgproc)

add_library(mpar_testing STATIC src/synthetic_tag.cpp)
add_library(mpar::testing ALIAS mpar_testing)
target_include_directories(mpar_testing PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(mpar_testing
  PUBLIC opencv_core
  PRIVATE mpar::apriltag_detector_core opencv_imgproc mpar::defaults)

# The README parameter-table check (GoogleTest assertions): for every component's tests.
if(BUILD_TESTING)
  add_library(mpar_testing_readme STATIC src/readme_parameters.cpp)
  add_library(mpar::testing_readme ALIAS mpar_testing_readme)
  target_include_directories(mpar_testing_readme PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
  target_link_libraries(mpar_testing_readme PUBLIC GTest::gtest PRIVATE mpar::params_core mpar::defaults)
endif()
