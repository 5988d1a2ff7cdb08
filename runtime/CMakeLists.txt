# cdpm::runtime — what controllers link. Stands alone: no design/, no Ipopt, no NLopt.
# <nlohmann/json.hpp> is used only inside src/ (never in a public header).
if(CDPM_FUZZ)
  # The fuzz build (make fuzz, its own build dir): coverage and sanitizers in the library too.
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer)
endif()
# cdpm::json_internal — the project's JSON reader with errors that name the path, the value and
# the rule (internal/json/json_field.h). The runtime's loaders use it, and so do design/'s readers
# of trajectory and context files; its header is never installed nor included by a public header.
add_library(cdpm_json_internal STATIC ${CMAKE_CURRENT_SOURCE_DIR}/internal/json/json_field.cc
                                      ${CMAKE_CURRENT_SOURCE_DIR}/internal/json/fault_injection.cc)
add_library(cdpm::json_internal ALIAS cdpm_json_internal)
set_target_properties(cdpm_json_internal PROPERTIES EXPORT_NAME json_internal)
target_compile_features(cdpm_json_internal PUBLIC cxx_std_17)
target_include_directories(cdpm_json_internal PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/internal>
                                                     $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(cdpm_json_internal PUBLIC Eigen3::Eigen $<BUILD_INTERFACE:nlohmann_json::nlohmann_json>
                                         PRIVATE $<BUILD_INTERFACE:cdpm_warnings>)

file(GLOB CDPM_RUNTIME_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cc)
add_library(cdpm_runtime STATIC ${CDPM_RUNTIME_SOURCES})
add_library(cdpm::runtime ALIAS cdpm_runtime)
set_target_properties(cdpm_runtime PROPERTIES OUTPUT_NAME cdpm_runtime EXPORT_NAME runtime)
target_include_directories(cdpm_runtime PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:include>)
target_compile_features(cdpm_runtime PUBLIC cxx_std_17)
target_compile_definitions(cdpm_runtime PRIVATE CDPM_RUNTIME_VERSION="${PROJECT_VERSION}")
# nlohmann_json is header-only and used only in src/ and internal/, so an installed cdpm::runtime
# needs nothing of it; the warnings target exists only in this build. The static JSON helper is
# installed beside the runtime (a link-only dependency of a static library).
target_link_libraries(cdpm_runtime PUBLIC Eigen3::Eigen
                                   PRIVATE cdpm_json_internal
                                           $<BUILD_INTERFACE:nlohmann_json::nlohmann_json>
                                           $<BUILD_INTERFACE:cdpm_warnings>)

# Install: find_package(cdpm) in another project gives cdpm::runtime (and finds Eigen3).
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)
set(CDPM_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/cdpm)
install(TARGETS cdpm_runtime cdpm_json_internal EXPORT cdpmTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
        INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/include/cdpm/runtime
        DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/cdpm)
install(EXPORT cdpmTargets NAMESPACE cdpm:: DESTINATION ${CDPM_CMAKE_DIR})
configure_package_config_file(${CMAKE_CURRENT_SOURCE_DIR}/cmake/cdpmConfig.cmake.in
                              ${CMAKE_CURRENT_BINARY_DIR}/cdpmConfig.cmake
                              INSTALL_DESTINATION ${CDPM_CMAKE_DIR})
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/cdpmConfigVersion.cmake
                                 VERSION ${PROJECT_VERSION} COMPATIBILITY SameMajorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/cdpmConfig.cmake
              ${CMAKE_CURRENT_BINARY_DIR}/cdpmConfigVersion.cmake
        DESTINATION ${CDPM_CMAKE_DIR})

# libFuzzer target for the loader (make fuzz): clang only.
if(CDPM_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "CDPM_FUZZ=ON needs clang (CXX=clang++)")
  endif()
  add_executable(schedule_loader_fuzzer ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/schedule_loader_fuzzer.cc)
  target_link_options(schedule_loader_fuzzer PRIVATE -fsanitize=fuzzer,address,undefined)
  target_link_libraries(schedule_loader_fuzzer PRIVATE cdpm::runtime cdpm_warnings)
  add_executable(robot_loader_fuzzer ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/robot_loader_fuzzer.cc)
  target_link_options(robot_loader_fuzzer PRIVATE -fsanitize=fuzzer,address,undefined)
  target_link_libraries(robot_loader_fuzzer PRIVATE cdpm::runtime cdpm_warnings)
endif()
