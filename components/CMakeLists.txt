# SPDX-License-Identifier: Apache-2.0
# Components: the runtime first, then each component (a middleware-free core library, a thin
# node over it, tests, and a README).
# Packages several components share are found once here: some exported configs (apriltag)
# refuse to be loaded twice in one project.
find_package(apriltag REQUIRED)

add_subdirectory(runtime)
# Parameter tables of the settings structs (a core every component's core uses).
add_subdirectory(params)
# The per-frame outcome type of the cores.
add_subdirectory(outcome)
add_subdirectory(conversions)
add_subdirectory(projector_output)
add_subdirectory(camera_capture)
add_subdirectory(renderer)
add_subdirectory(sim_rig)
# Issue 15: the projector's publish -> photon latency measured through the camera.
add_subdirectory(latency_calibration)
add_subdirectory(icp_tracker)
add_subdirectory(apriltag_detector)
# Issue 15: the pose at the photon time (late vision poses fused with odometry/IMU, or vision alone).
add_subdirectory(pose_prediction)
add_subdirectory(planar_pose)
add_subdirectory(projection_planar)
# Rig calibration by structured light (issue 13).
add_subdirectory(calibration)
# Issue 14: the camera measures what is projected (marks: layout, rendering, sub-pixel detection,
# world mapping) and the closed-loop correction of the projection from those measurements.
# The report of the experiments (check CSVs -> SVG figures, HTML, summary), middleware-free.
add_subdirectory(projection_report)
add_subdirectory(projection_check)
add_subdirectory(projection_correction)
# The node side the component nodes share (runtime + messages); the cores link none of it.
add_subdirectory(node_common)
# Test helpers that several components' tests and benchmarks share.
add_subdirectory(testing)
add_subdirectory(bim_model)
add_subdirectory(projection_render)

add_subdirectory(projection_evaluator)
add_subdirectory(bag)

# Each component's node library, standalone executable and index entry come from
# mpar_add_component(); the index is written once every component has registered.
mpar_write_component_index()

# Every shared library a component builds is installed next to the component libraries, so the
# install tree runs what the build tree runs.
get_property(component_dirs DIRECTORY PROPERTY SUBDIRECTORIES)
foreach(dir IN LISTS component_dirs)
  get_property(targets DIRECTORY ${dir} PROPERTY BUILDSYSTEM_TARGETS)
  foreach(t IN LISTS targets)
    get_target_property(type ${t} TYPE)
    if(type STREQUAL "SHARED_LIBRARY")
      install(TARGETS ${t} LIBRARY DESTINATION lib)
    endif()
  endforeach()
endforeach()
