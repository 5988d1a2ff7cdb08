cdpm_add_tests_in_folder(${CMAKE_CURRENT_SOURCE_DIR} LIBS cdpm::design)
# The gradient test checks the private synthesis problem (design/src/synthesis) directly.
if(TARGET synthesis_problem_test)
  target_include_directories(synthesis_problem_test PRIVATE ${PROJECT_SOURCE_DIR}/design/src)
endif()
