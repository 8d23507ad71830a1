# SPDX-License-Identifier: Apache-2.0
# The JSON report every bench writes with --json (header-only, no runtime dependency).
add_library(mpar_bench_report INTERFACE)
add_library(mpar::bench_report ALIAS mpar_bench_report)
target_include_directories(mpar_bench_report INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/include)

add_executable(mpar_transport_bench transport_bench.cpp)
target_link_libraries(mpar_transport_bench PRIVATE mpar::runtime mpar::bench_report mpar::defaults)
