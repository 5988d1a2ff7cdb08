cdpm_add_tests_in_folder(${CMAKE_CURRENT_SOURCE_DIR} LIBS cdpm::design)
# workspace_mpi_test runs `mpirun -np 2 cdpm-design ...` when the command is built with MPI.
if(CDPM_MPI)
  target_compile_definitions(workspace_mpi_test PRIVATE CDPM_MPIEXEC="${MPIEXEC_EXECUTABLE}")
endif()
