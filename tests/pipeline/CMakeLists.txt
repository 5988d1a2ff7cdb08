cdpm_add_tests_in_folder(${CMAKE_CURRENT_SOURCE_DIR} LIBS cdpm::pipeline)
# The check test drives the private design phases (design/pipeline/src) directly.
target_include_directories(schedule_check_test PRIVATE ${PROJECT_SOURCE_DIR}/design/pipeline/src)
target_include_directories(between_figures_cache_test PRIVATE ${PROJECT_SOURCE_DIR}/design/pipeline/src)
