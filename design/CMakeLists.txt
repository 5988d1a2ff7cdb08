# cdpm::design — the offline FE model, synthesis and simulation, and the cdpm-design command.
find_package(PkgConfig REQUIRED)
pkg_check_modules(IPOPT REQUIRED IMPORTED_TARGET ipopt)
find_package(NLopt REQUIRED CONFIG)
find_package(Threads REQUIRED)

file(GLOB_RECURSE CDPM_DESIGN_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cc)
add_library(cdpm_design STATIC ${CDPM_DESIGN_SOURCES})
add_library(cdpm::design ALIAS cdpm_design)
target_include_directories(cdpm_design PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
                                       PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src ${PROJECT_SOURCE_DIR}/runtime/src)
target_compile_definitions(cdpm_design PUBLIC CDPM_VERSION="${PROJECT_VERSION}"
                                              CDPM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(cdpm_design PUBLIC cdpm::runtime Eigen3::Eigen nlohmann_json::nlohmann_json
                                          PkgConfig::IPOPT NLopt::nlopt Threads::Threads
                                  PRIVATE cdpm_warnings)

# The command: every subcommand is one file in cli/ that registers itself.
file(GLOB CDPM_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cli/*.cc)
add_executable(cdpm-design ${CDPM_CLI_SOURCES})
target_include_directories(cdpm-design PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/cli)
target_link_libraries(cdpm-design PRIVATE cdpm::design cdpm_warnings)
