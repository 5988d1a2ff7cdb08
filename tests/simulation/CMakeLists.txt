cdpm_add_tests_in_folder(${CMAKE_CURRENT_SOURCE_DIR} LIBS cdpm::design)
# fe_dynamics_test checks the simulation's private FE assembly (design/src/simulation).
target_include_directories(fe_dynamics_test PRIVATE ${PROJECT_SOURCE_DIR}/design/src
                                                    ${PROJECT_SOURCE_DIR}/runtime/src)
