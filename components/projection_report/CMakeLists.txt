# SPDX-License-Identifier: Apache-2.0
# The experiment report (issue 14, section 2): check CSVs in, figures (SVG), HTML and a summary out.
# Core library target: mpar_projection_report_core (alias mpar::projection_report_core), no
# middleware and no plotting library (its own SVG writer); the command mpar_projection_report.
add_library(mpar_projection_report_core SHARED
  src/check_csv.cpp
  src/statistics.cpp
  src/svg.cpp
  src/settings.cpp
  src/report.cpp
  src/figures.cpp
  src/html.cpp)
add_library(mpar::projection_report_core ALIAS mpar_projection_report_core)
target_include_directories(mpar_projection_report_core PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(mpar_projection_report_core
  PUBLIC mpar::params_core mpar::outcome_core
  PRIVATE mpar::defaults)
install(TARGETS mpar_projection_report_core LIBRARY DESTINATION lib)

add_executable(mpar_projection_report tools/mpar_projection_report_main.cpp)
target_link_libraries(mpar_projection_report PRIVATE mpar::projection_report_core mpar::defaults)
install(TARGETS mpar_projection_report RUNTIME DESTINATION bin)

if(BUILD_TESTING)
  # CSV text written by the tests themselves; the SVG and HTML are parsed by the test's own strict
  # XML reader (test/xml_lite.cpp: no new dependency).
  mpar_add_gtest(test_projection_report
    SOURCES test/test_check_csv.cpp test/test_statistics.cpp test/test_report_figures.cpp
            test/test_report_parameters.cpp test/report_test_data.cpp test/xml_lite.cpp
    LIBS mpar::projection_report_core mpar::testing_readme)
  target_compile_definitions(test_projection_report PRIVATE
    MPAR_COMPONENT_README="${CMAKE_CURRENT_SOURCE_DIR}/README.md"
    MPAR_PROJECTION_REPORT_EXE="$<TARGET_FILE:mpar_projection_report>")
  add_dependencies(test_projection_report mpar_projection_report)
endif()

if(MPAR_BUILD_BENCHMARKS)
  # A 50,000-row CSV read and reported (issue 14: report generation <= 30 s); writes JSON.
  add_executable(bench_projection_report bench/bench_projection_report.cpp)
  target_link_libraries(bench_projection_report PRIVATE mpar::projection_report_core mpar::bench_report mpar::defaults)
endif()
