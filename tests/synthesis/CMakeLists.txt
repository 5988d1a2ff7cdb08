cdpm_add_tests_in_folder(${CMAKE_CURRENT_SOURCE_DIR} LIBS cdpm::synthesis)
# The gradient test checks the private synthesis problem (design/synthesis/src) directly.
target_include_directories(synthesis_problem_test PRIVATE ${PROJECT_SOURCE_DIR}/design/synthesis/src)
target_include_directories(energy_evaluator_test PRIVATE ${PROJECT_SOURCE_DIR}/design/synthesis/src)
target_include_directories(sensor_set_test PRIVATE ${PROJECT_SOURCE_DIR}/design/synthesis/src)
# The sensor-recovery measurement takes the paper circle (design/trajectory).
target_link_libraries(sensor_recovery_test PRIVATE cdpm::trajectory)
target_include_directories(real_eigen_solver_test PRIVATE ${PROJECT_SOURCE_DIR}/design/synthesis/src)
target_include_directories(hessenberg_reduction_test PRIVATE ${PROJECT_SOURCE_DIR}/design/synthesis/src)
target_include_directories(spectrum_test PRIVATE ${PROJECT_SOURCE_DIR}/design/synthesis/src)
target_include_directories(lazy_derivatives_test PRIVATE ${PROJECT_SOURCE_DIR}/design/synthesis/src)
target_include_directories(spectrum_kernels_test PRIVATE ${PROJECT_SOURCE_DIR}/design/synthesis/src)
target_include_directories(platform_sensors_test PRIVATE ${PROJECT_SOURCE_DIR}/design/synthesis/src)
