# SPDX-License-Identifier: Apache-2.0
# Message <-> OpenCV / Eigen conversions (the cv_bridge and tf2_eigen of MPAR).
find_package(OpenCV REQUIRED COMPONENTS core imgproc)
find_package(Eigen3 REQUIRED)
add_library(mpar_conversions SHARED src/image.cpp src/geometry.cpp src/point_cloud.cpp)
add_library(mpar::conversions ALIAS mpar_conversions)
target_include_directories(mpar_conversions PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(mpar_conversions PUBLIC mpar::interfaces opencv_core opencv_imgproc Eigen3::Eigen PRIVATE mpar::defaults)
install(TARGETS mpar_conversions LIBRARY DESTINATION lib)

if(BUILD_TESTING)
  mpar_add_gtest(test_conversions SOURCES test/test_conversions.cpp LIBS mpar::conversions)
endif()
