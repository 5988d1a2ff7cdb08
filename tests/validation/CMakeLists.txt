cdpm_add_tests_in_folder(${CMAKE_CURRENT_SOURCE_DIR} LIBS cdpm::validation)
target_link_libraries(workspace_between_nodes_test PRIVATE cdpm::pipeline)
target_link_libraries(workspace_anchor_reference_test PRIVATE cdpm::pipeline)
