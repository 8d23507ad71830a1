# SPDX-License-Identifier: Apache-2.0
# mpar_bag: middleware-free MCAP (rosbag2 layout) writer, reader, recover and ros2msg schema table.
find_package(PkgConfig REQUIRED)
pkg_check_modules(MPAR_BAG_ZSTD REQUIRED IMPORTED_TARGET libzstd)
pkg_check_modules(MPAR_BAG_LZ4 REQUIRED IMPORTED_TARGET liblz4)

add_library(mpar_bag SHARED
  src/chunk_io.cpp
  src/compression.cpp
  src/crc32.cpp
  src/file_reader.cpp
  src/info.cpp
  src/lockstep.cpp
  src/msg_definitions.cpp
  src/node_settings.cpp
  src/qos.cpp
  src/reader.cpp
  src/reader_read.cpp
  src/reader_scan.cpp
  src/reader_walk.cpp
  src/record_codec.cpp
  src/recording.cpp
  src/recover.cpp
  src/rosbag2_metadata.cpp
  src/sha256.cpp
  src/status.cpp
  src/type_hash.cpp
  src/writer.cpp)
add_library(mpar::bag ALIAS mpar_bag)
target_include_directories(mpar_bag PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:include>)
find_package(yaml-cpp REQUIRED)
target_link_libraries(mpar_bag PUBLIC mpar::params_core
  PRIVATE PkgConfig::MPAR_BAG_ZSTD PkgConfig::MPAR_BAG_LZ4 yaml-cpp mpar::defaults)

# Test helpers: hand-written CDR for the sample/interop tool and the tests.
add_library(mpar_bag_testing STATIC test/cdr.cpp test/sample_bag.cpp)
target_include_directories(mpar_bag_testing PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/test)
target_link_libraries(mpar_bag_testing PUBLIC mpar::bag PRIVATE mpar::defaults)

# mpar_bag_interop_tool write-sample <out.mcap> | check-foreign <in.mcap>
add_executable(mpar_bag_interop_tool test/interop_tool.cpp)
target_link_libraries(mpar_bag_interop_tool PRIVATE mpar_bag_testing mpar::defaults)

if(BUILD_TESTING)
mpar_add_gtest(bag_test
  SOURCES
    test/crc32_test.cpp
    test/golden_test.cpp
    test/lockstep_test.cpp
    test/roundtrip_test.cpp
    test/corrupt_test.cpp
    test/crash_test.cpp
    test/msg_definitions_test.cpp
    test/node_settings_test.cpp
    test/qos_test.cpp
    test/reader_layout_test.cpp
    test/recording_test.cpp
    test/rosbag2_metadata_test.cpp
    test/sample_bag_test.cpp
    test/type_hash_test.cpp
  LIBS mpar_bag_testing mpar::bag mpar::testing_readme yaml-cpp)
target_compile_definitions(bag_test PRIVATE MPAR_IDL_DIR="${MPAR_SOURCE_DIR}/idl"
                           MPAR_COMPONENT_README="${CMAKE_CURRENT_SOURCE_DIR}/README.md")

# The corrupt-input tests once more under ASan+UBSan (skipped when the project already is).
if(NOT MPAR_SANITIZE)
  get_target_property(mpar_bag_sources mpar_bag SOURCES)
  add_library(mpar_bag_asan STATIC ${mpar_bag_sources} test/cdr.cpp test/sample_bag.cpp)
  target_include_directories(mpar_bag_asan PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
    ${CMAKE_CURRENT_SOURCE_DIR}/test)
  target_compile_options(mpar_bag_asan PUBLIC -fsanitize=address,undefined -fno-omit-frame-pointer
    -fno-sanitize-recover=undefined)
  target_link_options(mpar_bag_asan PUBLIC -fsanitize=address,undefined)
  target_link_libraries(mpar_bag_asan PUBLIC mpar::params_core
    PRIVATE PkgConfig::MPAR_BAG_ZSTD PkgConfig::MPAR_BAG_LZ4 yaml-cpp mpar::defaults)
  mpar_add_gtest(bag_corrupt_asan_test SOURCES test/corrupt_test.cpp LIBS mpar_bag_asan)
endif()
endif()  # BUILD_TESTING

# libFuzzer target for the reader, clang only: mpar_bag_fuzz_reader <corpus dir>.
if(CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  # The library sources are compiled in so that libFuzzer's coverage instrumentation sees them.
  get_target_property(mpar_bag_sources mpar_bag SOURCES)
  add_executable(mpar_bag_fuzz_reader test/fuzz_reader.cpp ${mpar_bag_sources})
  target_include_directories(mpar_bag_fuzz_reader PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/include)
  target_compile_options(mpar_bag_fuzz_reader PRIVATE -fsanitize=fuzzer,address,undefined)
  target_link_options(mpar_bag_fuzz_reader PRIVATE -fsanitize=fuzzer,address,undefined)
  target_link_libraries(mpar_bag_fuzz_reader PRIVATE PkgConfig::MPAR_BAG_ZSTD PkgConfig::MPAR_BAG_LZ4 yaml-cpp
    mpar::params_core mpar::defaults)
endif()

if(MPAR_BUILD_BENCHMARKS)
  add_executable(mpar_bag_bench bench/bag_bench.cpp)
  target_link_libraries(mpar_bag_bench PRIVATE mpar_bag_testing mpar::bench_report mpar::defaults)
endif()

# The DDS nodes over the core, and the command line that runs them.
mpar_add_component(mpar_bag_recorder CLASS mpar::bag::RecorderComponent EXECUTABLE recorder
  SOURCES src/nodes/recorder_component.cpp LIBS mpar::bag mpar::node_common)
mpar_add_component(mpar_bag_player CLASS mpar::bag::PlayerComponent EXECUTABLE player
  SOURCES src/nodes/player_component.cpp LIBS mpar::bag mpar::node_common)
add_executable(mpar_bag_cli tools/mpar_bag_main.cpp)
set_target_properties(mpar_bag_cli PROPERTIES OUTPUT_NAME mpar_bag)
target_link_libraries(mpar_bag_cli PRIVATE mpar::bag mpar::runtime mpar::defaults)
add_dependencies(mpar_bag_cli mpar_bag_recorder mpar_bag_player)
install(TARGETS mpar_bag_cli RUNTIME DESTINATION bin)
