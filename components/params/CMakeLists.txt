# SPDX-License-Identifier: Apache-2.0
# params: one table per settings struct (name, member, unit, rule, doc, run-time change) from which
# the node declarations, validate() and the README parameter tables are derived. A core: no
# runtime, no messages.
add_library(mpar_params_core SHARED src/param_table.cpp)
add_library(mpar::params_core ALIAS mpar_params_core)
target_include_directories(mpar_params_core PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(mpar_params_core PRIVATE mpar::defaults)
install(TARGETS mpar_params_core LIBRARY DESTINATION lib)

if(BUILD_TESTING)
  mpar_add_gtest(test_param_table SOURCES test/test_param_table.cpp LIBS mpar_params_core)
endif()
