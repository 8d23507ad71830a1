add_executable(mpar_transport_bench transport_bench.cpp)
target_link_libraries(mpar_transport_bench PRIVATE mpar::runtime mpar::defaults)
