# cmake -DCHECK=<check_core_purity.cmake> -DFIXTURE=<fixture dir> -P expect_violations.cmake
#
# Runs the core-purity check on the fixture's deliberate violations and passes only if the check
# fails and reports exactly these, each naming the file and line and the forbidden include, link
# or path (and nothing else: the near misses in the fixture must stay unreported).
cmake_minimum_required(VERSION 3.22)
set(expected
  "core_purity: components/bad_core/include/mpar/bad_core/bad_core.hpp:6: core mpar_bad_core includes <mpar/runtime/node.hpp> (the runtime)"
  "core_purity: components/bad_core/src/bad_core.cpp:3: core mpar_bad_core includes <fastdds/dds/domain/DomainParticipant.hpp> (Fast DDS)"
  "core_purity: components/bad_core/src/detail.hpp:4: core mpar_bad_core includes <sensor_msgs/msg/CameraInfoPubSubTypes.h> (generated messages)"
  "core_purity: components/bad_core/src/detail.hpp:5: core mpar_bad_core includes <tf2_msgs/msg/TFMessage.h> (generated messages)"
  "core_purity: core mpar_bad_core links mpar::runtime (mpar_bad_core -> mpar::node_common -> mpar::runtime)"
  "core_purity: core mpar_bad_core links /usr/lib/x86_64-linux-gnu/libfastcdr.so.1 (mpar_bad_core -> /usr/lib/x86_64-linux-gnu/libfastcdr.so.1)"
  "core_purity: components/bad_core/CMakeLists.txt:6: reaches into other/test/ (shared test helpers belong in components/testing)"
  "core_purity: components/bad_core/CMakeLists.txt:8: reaches into other/test/ (shared test helpers belong in components/testing)"
  "core_purity: 8 violation(s) in 1 cores (rule: components/node_common/README.md)")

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
