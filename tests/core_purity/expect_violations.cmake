# SPDX-License-Identifier: Apache-2.0
# cmake -DCHECK=<check_core_purity.cmake> -DFIXTURE=<fixture dir> -P expect_violations.cmake
#
# Runs the core-purity check on the fixture's deliberate violations and passes only if the check
# fails and reports exactly these, each naming the file and line and the forbidden include, link
# or path (and nothing else: the near misses in the fixture must stay unreported).
cmake_minimum_required(VERSION 3.22)
# Each expected line names the fixture file and the line of `needle` in it (found here, so that a
# licence header or reformatting of the fixture does not break the test).
set(expected "")
function(expect_at file needle text)
  file(READ "${FIXTURE}/${file}" content)
  string(FIND "${content}" "${needle}" pos)
  if(pos LESS 0)
    message(FATAL_ERROR "fixture ${file} lacks '${needle}'")
  endif()
  string(SUBSTRING "${content}" 0 ${pos} before)
  string(REGEX MATCHALL "\n" newlines "${before}")
  list(LENGTH newlines n)
  math(EXPR line "${n} + 1")
  set(expected "${expected};core_purity: ${file}:${line}: ${text}" PARENT_SCOPE)
endfunction()
set(header components/bad_core/include/mpar/bad_core/bad_core.hpp)
expect_at(${header} "#include <mpar/runtime/node.hpp>" "core mpar_bad_core includes <mpar/runtime/node.hpp> (the runtime)")
expect_at(components/bad_core/src/bad_core.cpp "#include <fastdds/"
  "core mpar_bad_core includes <fastdds/dds/domain/DomainParticipant.hpp> (Fast DDS)")
expect_at(components/bad_core/src/detail.hpp "#include <sensor_msgs/"
  "core mpar_bad_core includes <sensor_msgs/msg/CameraInfoPubSubTypes.h> (generated messages)")
expect_at(components/bad_core/src/detail.hpp "#include <tf2_msgs/"
  "core mpar_bad_core includes <tf2_msgs/msg/TFMessage.h> (generated messages)")
expect_at(components/bad_core/CMakeLists.txt "add_executable(bad_core_bench"
  "reaches into other/test/ (shared test helpers belong in components/testing)")
expect_at(components/bad_core/CMakeLists.txt "target_include_directories(bad_core_bench"
  "reaches into other/test/ (shared test helpers belong in components/testing)")
list(APPEND expected
  "core_purity: core mpar_bad_core links mpar::runtime (mpar_bad_core -> mpar::node_common -> mpar::runtime)"
  "core_purity: core mpar_bad_core links /usr/lib/x86_64-linux-gnu/libfastcdr.so.1 (mpar_bad_core -> /usr/lib/x86_64-linux-gnu/libfastcdr.so.1)"
  "core_purity: 8 violation(s) in 1 cores (rule: components/node_common/README.md)")
list(FILTER expected EXCLUDE REGEX "^$")

execute_process(COMMAND ${CMAKE_COMMAND} -DMANIFEST=${FIXTURE}/manifest.cmake -P ${CHECK}
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
set(all "${out}${err}")
if(rc EQUAL 0)
  message(FATAL_ERROR "the core-purity check passed on the fixture's violations:\n${all}")
endif()
# The report lines, without CMake's "CMake Error at ..." framing of the final FATAL_ERROR.
string(REGEX MATCHALL "core_purity: [^\n]*" reported "${all}")
set(missing "")
foreach(line IN LISTS expected)
  if(NOT line IN_LIST reported)
    string(APPEND missing "\n  ${line}")
  endif()
endforeach()
set(extra "")
foreach(line IN LISTS reported)
  if(NOT line IN_LIST expected)
    string(APPEND extra "\n  ${line}")
  endif()
endforeach()
if(missing OR extra)
  message(FATAL_ERROR "core-purity check output differs from the expected violations.\nmissing:${missing}\nunexpected:${extra}\nfull output:\n${all}")
endif()
list(LENGTH reported n)
message("core-purity check failed as expected with ${n} report lines naming each violation")
