file(GLOB validation_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cc)
list(REMOVE_ITEM validation_tests ${CMAKE_CURRENT_SOURCE_DIR}/stored_platform_schedules_test.cc
     ${CMAKE_CURRENT_SOURCE_DIR}/fast_cabin_schedule_test.cc)
foreach(source ${validation_tests})
  cdpm_add_test(${source} LIBS cdpm::validation)
endforeach()
# Designing the rigid platform's schedule again (222 dof, 20 samples) costs about a minute of CPU;
# under a loaded machine that is more than the default 300 s of wall time.
cdpm_add_test(${CMAKE_CURRENT_SOURCE_DIR}/stored_platform_schedules_test.cc LIBS cdpm::validation TIMEOUT 1500)
# fast-cabin's schedule designed again and its two 200 s platform runs: about a minute of CPU each.
cdpm_add_test(${CMAKE_CURRENT_SOURCE_DIR}/fast_cabin_schedule_test.cc LIBS cdpm::validation TIMEOUT 1500)
target_link_libraries(fast_cabin_schedule_test PRIVATE cdpm::pipeline)
target_link_libraries(workspace_between_nodes_test PRIVATE cdpm::pipeline)
target_link_libraries(workspace_anchor_reference_test PRIVATE cdpm::pipeline)
