# The libFuzzer targets replayed on their seeds and on the crash inputs kept in tests/fuzz/<reader>/
# (fuzz_replay_main.cc), when that folder exists: one ctest each, built with the normal compiler
# (no libFuzzer needed).
function(cdpm_add_fuzz_replay name fuzzer lib reader)
  set(inputs ${ARGN})
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${reader})
    list(APPEND inputs ${CMAKE_CURRENT_SOURCE_DIR}/${reader})
  endif()
  add_executable(${name} ${CMAKE_CURRENT_SOURCE_DIR}/fuzz_replay_main.cc ${fuzzer})
  target_link_libraries(${name} PRIVATE ${lib} cdpm_warnings)
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/tests)
  add_test(NAME ${name} COMMAND ${name} ${inputs})
  set_tests_properties(${name} PROPERTIES TIMEOUT 300)
endfunction()

set(src ${PROJECT_SOURCE_DIR})
cdpm_add_fuzz_replay(schedule_fuzz_replay ${src}/runtime/fuzz/schedule_loader_fuzzer.cc cdpm::runtime schedule
                     ${src}/tests/runtime/data ${src}/examples/schedules ${src}/schedules)
cdpm_add_fuzz_replay(robot_fuzz_replay ${src}/runtime/fuzz/robot_loader_fuzzer.cc cdpm::runtime robot
                     ${src}/tests/cli/hostile/robots ${src}/examples/robots)
if(CDPM_BUILD_DESIGN)
  cdpm_add_fuzz_replay(trajectory_fuzz_replay ${src}/design/trajectory/fuzz/trajectory_loader_fuzzer.cc
                       cdpm::trajectory trajectory ${src}/tests/cli/hostile/trajectories
                       ${src}/examples/trajectories)
endif()
