# The offline design tools, one static library per layer (docs/architecture.md). Each layer has
# its public headers in <layer>/include/cdpm/design/ and its private code in <layer>/src/, and
# links only the layers below it, so a model file cannot include a synthesis header: the compiler
# would not find it. Data flows
#   support, trajectory, model -> synthesis -> pipeline -> simulation -> validation -> report -> cli
# and Ipopt/NLopt are linked by the synthesis layer only.
if(CDPM_FUZZ)
  # The fuzz build (make fuzz): coverage and sanitizers in the design libraries too.
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer)
endif()
find_package(PkgConfig REQUIRED)
pkg_check_modules(IPOPT REQUIRED IMPORTED_TARGET ipopt)
find_package(NLopt REQUIRED CONFIG)
find_package(Threads REQUIRED)

# cdpm_add_layer(<layer> [DEPS <targets...>] [PRIVATE_DEPS <targets...>]): library cdpm_<layer>,
# alias cdpm::<layer>, from <layer>/src/*.cc.
function(cdpm_add_layer layer)
  cmake_parse_arguments(ARG "" "" "DEPS;PRIVATE_DEPS" ${ARGN})
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${layer}/src/*.cc)
  add_library(cdpm_${layer} STATIC ${sources})
  add_library(cdpm::${layer} ALIAS cdpm_${layer})
  target_include_directories(cdpm_${layer} PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/${layer}/include
                                           PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/${layer}/src)
  target_link_libraries(cdpm_${layer} PUBLIC ${ARG_DEPS}
                                      PRIVATE ${ARG_PRIVATE_DEPS} cdpm_warnings)
endfunction()

cdpm_add_layer(support DEPS Eigen3::Eigen Threads::Threads)
target_compile_definitions(cdpm_support PUBLIC CDPM_VERSION="${PROJECT_VERSION}")
cdpm_add_layer(trajectory DEPS cdpm::runtime Eigen3::Eigen PRIVATE_DEPS cdpm::json_internal)
cdpm_add_layer(model DEPS cdpm::runtime cdpm::support Eigen3::Eigen)
cdpm_add_layer(synthesis DEPS cdpm::model PRIVATE_DEPS PkgConfig::IPOPT NLopt::nlopt Threads::Threads)
# The synthesis layer is the design's hot loop (one dense eigen-decomposition per evaluation,
# issue 13): -O3 there (0.94x its CPU). It changes no result: GCC keeps IEEE semantics at -O3
# (no reassociation, no FMA on baseline x86-64); the stored schedules regenerate byte for byte.
if(NOT CDPM_SANITIZE AND CMAKE_BUILD_TYPE STREQUAL "Release")
  target_compile_options(cdpm_synthesis PRIVATE -O3)
endif()
cdpm_add_layer(pipeline DEPS cdpm::synthesis cdpm::trajectory cdpm::support
                        PRIVATE_DEPS cdpm::json_internal)
cdpm_add_layer(simulation DEPS cdpm::model cdpm::trajectory PRIVATE_DEPS cdpm::json_internal)
cdpm_add_layer(validation DEPS cdpm::simulation cdpm::pipeline cdpm::support
                          PRIVATE_DEPS cdpm::json_internal)
cdpm_add_layer(report DEPS cdpm::validation PRIVATE_DEPS cdpm::json_internal)

# Everything, for the command and the end-to-end tests.
add_library(cdpm_design INTERFACE)
add_library(cdpm::design ALIAS cdpm_design)
target_link_libraries(cdpm_design INTERFACE cdpm::report cdpm::pipeline)

# The command: every subcommand is one file in cli/ that registers itself.
# The MPI calls are in cli/workspace_mpi.cc only; without MPI, cli/workspace_mpi_none.cc.
file(GLOB CDPM_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cli/*.cc)
if(CDPM_MPI)
  list(REMOVE_ITEM CDPM_CLI_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/cli/workspace_mpi_none.cc)
else()
  list(REMOVE_ITEM CDPM_CLI_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/cli/workspace_mpi.cc)
endif()
add_executable(cdpm-design ${CDPM_CLI_SOURCES})
target_include_directories(cdpm-design PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/cli)
# Only the report reads the checkout (its stored schedules); one file, so ccache still shares the
# other objects between checkouts.
set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/cli/report_command.cc PROPERTIES
                            COMPILE_DEFINITIONS CDPM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(cdpm-design PRIVATE cdpm::design cdpm::json_internal cdpm_warnings)
if(CDPM_MPI)
  target_link_libraries(cdpm-design PRIVATE MPI::MPI_CXX)
endif()

# libFuzzer target for the trajectory-file reader (make fuzz): clang only.
if(CDPM_FUZZ)
  add_executable(trajectory_loader_fuzzer ${CMAKE_CURRENT_SOURCE_DIR}/trajectory/fuzz/trajectory_loader_fuzzer.cc)
  target_link_options(trajectory_loader_fuzzer PRIVATE -fsanitize=fuzzer,address,undefined)
  target_link_libraries(trajectory_loader_fuzzer PRIVATE cdpm::trajectory cdpm_warnings)
endif()
