# SPDX-License-Identifier: Apache-2.0
# Project-wide build defaults: language level, warnings, sanitizers and test helpers.
# Included once from the top-level CMakeLists.txt; every MPAR target links mpar::defaults.
include_guard(GLOBAL)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
# The build tree mirrors the install tree (bin/, lib/, share/mpar/) so that executables find
# component libraries, the component index and the share directory the same way in both.
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
set(CMAKE_LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)
set(CMAKE_INSTALL_RPATH "$ORIGIN/../lib")
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
endif()

option(MPAR_WERROR "Treat compiler warnings as errors (CI turns this on)" OFF)
set(MPAR_SANITIZE "" CACHE STRING "Sanitizers to build with, e.g. address,undefined")
option(MPAR_BUILD_BENCHMARKS "Build benchmark executables" ON)

add_library(mpar_defaults INTERFACE)
add_library(mpar::defaults ALIAS mpar_defaults)
target_compile_options(mpar_defaults INTERFACE -Wall -Wextra -Wpedantic $<$<BOOL:${MPAR_WERROR}>:-Werror>)
# Eigen must not spawn its own threads next to PCL's and our executor's.
target_compile_definitions(mpar_defaults INTERFACE EIGEN_DONT_PARALLELIZE)
if(MPAR_SANITIZE)
  target_compile_options(mpar_defaults INTERFACE -fsanitize=${MPAR_SANITIZE} -fno-omit-frame-pointer)
  target_link_options(mpar_defaults INTERFACE -fsanitize=${MPAR_SANITIZE})
endif()

# Tests, one rule everywhere: every test target and test helper is inside `if(BUILD_TESTING)`
# (CTest's variable, so -DBUILD_TESTING=OFF from colcon or by hand builds the product alone).
option(BUILD_TESTING "Build the unit and integration tests" ON)
if(BUILD_TESTING)
  find_package(GTest REQUIRED)
endif()
# Library types, one rule everywhere: every library that a component, node or another library
# links (runtime, messages, cores, node libraries) is SHARED, so one copy of its code and state
# exists per process however many component libraries use it; helpers that only tests or tools
# link are STATIC; OBJECT libraries only split a library's sources. mpar::defaults is always
# linked PRIVATE: warning flags are no part of a library's interface (or of its export).

# Every test process gets loopback-only discovery and a domain of its own, so tests never
# talk to each other or leave the machine.
set_property(GLOBAL PROPERTY MPAR_NEXT_TEST_DOMAIN 100)
function(mpar_test_environment out_var)
  get_property(domain GLOBAL PROPERTY MPAR_NEXT_TEST_DOMAIN)
  math(EXPR next "${domain} + 1")
  set_property(GLOBAL PROPERTY MPAR_NEXT_TEST_DOMAIN ${next})
  set(${out_var} "ROS_AUTOMATIC_DISCOVERY_RANGE=LOCALHOST;ROS_LOCALHOST_ONLY=1;ROS_DOMAIN_ID=${domain}" PARENT_SCOPE)
endfunction()

# mpar_add_gtest(<name> SOURCES ... [LIBS ...] [TIMEOUT s]): one GoogleTest executable = one ctest test.
function(mpar_add_gtest name)
  cmake_parse_arguments(ARG "" "TIMEOUT" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} mpar_gtest_main GTest::gtest mpar::defaults)
  if(NOT ARG_TIMEOUT)
    set(ARG_TIMEOUT 300)
  endif()
  mpar_test_environment(env)
  add_test(NAME ${name} COMMAND ${name} --gtest_output=xml:${CMAKE_BINARY_DIR}/test_results/${name}.gtest.xml)
  set_tests_properties(${name} PROPERTIES TIMEOUT ${ARG_TIMEOUT} ENVIRONMENT "${env}"
    WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})
endfunction()
