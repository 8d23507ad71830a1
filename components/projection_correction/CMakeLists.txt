# SPDX-License-Identifier: Apache-2.0
# Closed-loop correction of the projector calibration (issue 14, section 3): the middleware-free
# estimator (robust Levenberg-Marquardt over marks planned and measured in world) and the Corrector
# (window, apply only when it lowers the residual, roll back when later marks say it is worse).
# Core library target: mpar_projection_correction_core (alias mpar::projection_correction_core).
find_package(Eigen3 REQUIRED NO_MODULE)

add_library(mpar_projection_correction_core SHARED
  src/correction.cpp)
add_library(mpar::projection_correction_core ALIAS mpar_projection_correction_core)
target_include_directories(mpar_projection_correction_core PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(mpar_projection_correction_core
  PUBLIC Eigen3::Eigen mpar::params_core mpar::outcome_core
  PRIVATE mpar::defaults)
install(TARGETS mpar_projection_correction_core LIBRARY DESTINATION lib)

if(BUILD_TESTING)
  # Synthetic marks on a wall plane at poses of an experiment-3-like sweep (no renderer).
  mpar_add_gtest(test_projection_correction
    SOURCES test/test_correction.cpp test/test_corrector.cpp test/test_correction_parameters.cpp
    LIBS mpar::projection_correction_core mpar::testing_readme)
  target_compile_definitions(test_projection_correction PRIVATE
    MPAR_COMPONENT_README="${CMAKE_CURRENT_SOURCE_DIR}/README.md")
endif()
