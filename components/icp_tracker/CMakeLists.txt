# SPDX-License-Identifier: Apache-2.0
# mpar_icp_tracker_core: middleware-free ICP tracking of the depth camera against the BIM model
# cloud (tag-initialised, warm-started). PCL appears only in src/pcl_backends.cpp and only as a
# PRIVATE dependency; public headers are Eigen + std. The DDS node at the end wraps it.
find_package(Eigen3 REQUIRED)
find_package(nanoflann REQUIRED)  # Debian libnanoflann-dev, header-only
# VTK is not needed by these components; not looking for it also avoids VTK's MPI lookup.
set(CMAKE_DISABLE_FIND_PACKAGE_VTK ON)
find_package(PCL 1.10 REQUIRED COMPONENTS common kdtree search registration)
unset(CMAKE_DISABLE_FIND_PACKAGE_VTK)

# PCL's usage requirements (SYSTEM include dirs, definitions, options) stay on the one object
# library that includes PCL headers; the core only links PCL's libraries.
set(mpar_icp_pcl_targets pcl_common pcl_kdtree pcl_search pcl_registration)
add_library(mpar_icp_tracker_pcl OBJECT src/pcl_backends.cpp)
target_include_directories(mpar_icp_tracker_pcl PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(mpar_icp_tracker_pcl PRIVATE ${mpar_icp_pcl_targets} Eigen3::Eigen mpar::params_core mpar::outcome_core
  mpar::defaults)
# GCC 12 reports a false -Warray-bounds inside Eigen::umeyama (SSE loads of a Vector3f) as
# instantiated by PCL's SVD transformation estimation; system-header status does not hide
# middle-end warnings. Only this object library is affected.
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  target_compile_options(mpar_icp_tracker_pcl PRIVATE -Wno-array-bounds)
endif()

add_library(mpar_icp_tracker_core SHARED
  src/icp_settings.cpp
  src/icp_registration.cpp
  src/icp_tracker.cpp
  src/nanoflann_index.cpp
  src/source_preparation.cpp
  $<TARGET_OBJECTS:mpar_icp_tracker_pcl>)
add_library(mpar::icp_tracker_core ALIAS mpar_icp_tracker_core)
target_include_directories(mpar_icp_tracker_core PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>)
# Link PCL by file, not by target, so that PCL's usage requirements (include directories,
# definitions, options) stay on the object library above (its shared libraries carry their own
# dependencies); take nanoflann's (header-only) include directory.
set(mpar_icp_pcl_files "")
foreach(t IN LISTS mpar_icp_pcl_targets)
  get_target_property(f ${t} LOCATION)
  list(APPEND mpar_icp_pcl_files ${f})
endforeach()
get_target_property(mpar_icp_nanoflann_include nanoflann::nanoflann INTERFACE_INCLUDE_DIRECTORIES)
target_include_directories(mpar_icp_tracker_core SYSTEM PRIVATE ${mpar_icp_nanoflann_include})
target_link_libraries(mpar_icp_tracker_core
  PUBLIC Eigen3::Eigen mpar::params_core mpar::outcome_core
  PRIVATE ${mpar_icp_pcl_files} mpar::defaults)

if(BUILD_TESTING)
  # Test data come from the simulator (depth frames of the corner scene at known poses).
  mpar_add_gtest(test_icp_tracker
    SOURCES test/test_icp_settings.cpp test/test_icp_registration.cpp test/test_icp_tracker.cpp
            test/test_icp_parameters.cpp
    LIBS mpar::icp_tracker_core mpar::sim_rig mpar::testing_readme)
  target_compile_definitions(test_icp_tracker PRIVATE MPAR_PARAMS_DIR="${MPAR_PARAMS_DIR}"
                             MPAR_COMPONENT_README="${CMAKE_CURRENT_SOURCE_DIR}/README.md")
endif()

if(MPAR_BUILD_BENCHMARKS)
  add_executable(bench_icp_tracker bench/bench_icp_tracker.cpp)
  target_link_libraries(bench_icp_tracker PRIVATE mpar::icp_tracker_core mpar::sim_rig mpar::bench_report mpar::defaults)
  target_compile_definitions(bench_icp_tracker PRIVATE MPAR_PARAMS_DIR="${MPAR_PARAMS_DIR}")
endif()

# The DDS node: camera/depth/points + the tag pose -> pose/tracking, pose/camera, tf.
mpar_add_component(mpar_icp_tracker CLASS mpar::icp::IcpTrackerComponent EXECUTABLE icp_tracker
  SOURCES src/nodes/icp_tracker_component.cpp src/nodes/icp_tracker_node_settings.cpp LIBS mpar::icp_tracker_core mpar::bim_model mpar::planar_pose_core mpar::node_common opencv_core)
if(BUILD_TESTING)
  # The node composed in-process: synchronisation of depth clouds with the tag pose.
  mpar_add_gtest(test_icp_tracker_node SOURCES test/test_icp_tracker_node.cpp
    LIBS mpar_icp_tracker mpar::planar_pose_core mpar::node_common mpar::runtime mpar::testing_readme opencv_core)
  target_compile_definitions(test_icp_tracker_node PRIVATE MPAR_SOURCE_DIR="${MPAR_SOURCE_DIR}"
                             MPAR_SHARE_DIR="${CMAKE_BINARY_DIR}/share/mpar"
                             MPAR_COMPONENT_README="${CMAKE_CURRENT_SOURCE_DIR}/README.md")
  # The node's own settings table (src/nodes/icp_tracker_node_settings.hpp) for the README check.
  target_include_directories(test_icp_tracker_node PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src/nodes)
  # The component registers itself when its library loads; keep it linked.
  target_link_options(test_icp_tracker_node PRIVATE -Wl,--no-as-needed)
endif()
