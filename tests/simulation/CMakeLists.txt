# The simulation takes schedules; some tests design theirs with the pipeline.
cdpm_add_tests_in_folder(${CMAKE_CURRENT_SOURCE_DIR} LIBS cdpm::simulation cdpm::pipeline)
# fe_dynamics_test checks the simulation's private FE assembly (design/simulation/src).
target_include_directories(fe_dynamics_test PRIVATE ${PROJECT_SOURCE_DIR}/design/simulation/src)
target_link_libraries(simulation_allocation_test PRIVATE cdpm_allocation_guard)
# disturbance_test checks the private disturbance hook (design/simulation/src/ee_disturbance.h).
target_include_directories(disturbance_test PRIVATE ${PROJECT_SOURCE_DIR}/design/simulation/src)
# The platform's private Newton–Euler dynamics (design/simulation/src/platform_dynamics.h).
target_include_directories(platform_dynamics_test PRIVATE ${PROJECT_SOURCE_DIR}/design/simulation/src)
