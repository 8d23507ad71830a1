# SPDX-License-Identifier: Apache-2.0
# Core purity (components/node_common/README.md): no core library or core header reaches the
# runtime, the generated messages or Fast DDS, and no CMake file reaches into another component's
# test/ folder. The manifest of the cores is written here, after every component is defined.
include(${CMAKE_CURRENT_SOURCE_DIR}/core_targets.cmake)
mpar_write_core_purity_manifest(${CMAKE_CURRENT_BINARY_DIR}/core_purity_manifest.cmake)

add_test(NAME core_purity
         COMMAND ${CMAKE_COMMAND} -DMANIFEST=${CMAKE_CURRENT_BINARY_DIR}/core_purity_manifest.cmake
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/check_core_purity.cmake)
# The same check on deliberate violations (fixture/): it must fail, naming each one.
add_test(NAME core_purity_detects_violations
         COMMAND ${CMAKE_COMMAND} -DCHECK=${CMAKE_CURRENT_SOURCE_DIR}/check_core_purity.cmake
                 -DFIXTURE=${CMAKE_CURRENT_SOURCE_DIR}/fixture -P ${CMAKE_CURRENT_SOURCE_DIR}/expect_violations.cmake)
set_tests_properties(core_purity core_purity_detects_violations PROPERTIES TIMEOUT 60)
