# SPDX-License-Identifier: Apache-2.0
# A downstream package of MPAR, as a user would write it: only the installed mpar config, no
# path into MPAR's source or build tree.
cmake_minimum_required(VERSION 3.22)
project(mpar_downstream_check LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(mpar 0.1 REQUIRED)

add_executable(pose_listener main.cpp)
target_compile_options(pose_listener PRIVATE -Wall -Wextra -Wpedantic -Werror)
target_link_libraries(pose_listener PRIVATE mpar::runtime mpar::interfaces mpar::conversions)
# The installed program finds libmpar_runtime where it was linked from (MPAR's install prefix).
set_target_properties(pose_listener PROPERTIES INSTALL_RPATH_USE_LINK_PATH ON)
install(TARGETS pose_listener RUNTIME DESTINATION bin)
