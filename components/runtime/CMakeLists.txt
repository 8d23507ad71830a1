# SPDX-License-Identifier: Apache-2.0
# The component runtime: nodes, publish/subscribe over Fast DDS with intra-process zero-copy,
# parameters, executor, component registry, container and launcher.
find_package(yaml-cpp REQUIRED)
find_package(Threads REQUIRED)
set(MPAR_RUNTIME_DIR ${CMAKE_CURRENT_SOURCE_DIR} CACHE INTERNAL "")
include(${CMAKE_CURRENT_SOURCE_DIR}/cmake/mpar_component.cmake)

add_library(mpar_runtime SHARED
  src/component.cpp
  src/component_runner.cpp
  src/context.cpp
  src/dds_qos.cpp
  src/deferred_work.cpp
  src/executor.cpp
  src/intra_process.cpp
  src/logger.cpp
  src/names.cpp
  src/node.cpp
  src/parameters.cpp
  src/publisher.cpp
  src/serialized.cpp
  src/serialized_type.cpp
  src/subscription.cpp
  src/timer.cpp)
add_library(mpar::runtime ALIAS mpar_runtime)
target_include_directories(mpar_runtime PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>)
target_link_libraries(mpar_runtime PUBLIC mpar::interfaces fastrtps fastcdr Threads::Threads PRIVATE yaml-cpp ${CMAKE_DL_LIBS} mpar::defaults)
install(TARGETS mpar_runtime LIBRARY DESTINATION lib)

add_executable(mpar_container tools/container_main.cpp)
target_link_libraries(mpar_container PRIVATE mpar::runtime mpar::defaults)
add_executable(mpar_launch tools/launch_main.cpp src/launch/launch_file.cpp src/launch/process_supervisor.cpp)
target_include_directories(mpar_launch PRIVATE src)
target_link_libraries(mpar_launch PRIVATE mpar::runtime yaml-cpp mpar::defaults)
install(TARGETS mpar_container mpar_launch RUNTIME DESTINATION bin)

if(BUILD_TESTING)
  # main() of every test executable (mpar_add_gtest): loopback-only DDS even when run by hand.
  add_library(mpar_gtest_main STATIC test/support/gtest_main.cpp)
  target_link_libraries(mpar_gtest_main PUBLIC GTest::gtest PRIVATE mpar::defaults)
  target_include_directories(mpar_gtest_main PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/test/support)
  add_subdirectory(test)
endif()
if(MPAR_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()
