# cdpm::runtime — what controllers link. Stands alone: no design/, no Ipopt, no NLopt.
# <nlohmann/json.hpp> is used only inside src/ (never in a public header).
file(GLOB CDPM_RUNTIME_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cc
                                              ${CMAKE_CURRENT_SOURCE_DIR}/src/json/*.cc)
add_library(cdpm_runtime STATIC ${CDPM_RUNTIME_SOURCES})
add_library(cdpm::runtime ALIAS cdpm_runtime)
set_target_properties(cdpm_runtime PROPERTIES OUTPUT_NAME cdpm_runtime EXPORT_NAME runtime)
target_include_directories(cdpm_runtime PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:include>)
target_compile_features(cdpm_runtime PUBLIC cxx_std_17)
target_compile_definitions(cdpm_runtime PRIVATE CDPM_RUNTIME_VERSION="${PROJECT_VERSION}")
target_link_libraries(cdpm_runtime PUBLIC Eigen3::Eigen PRIVATE nlohmann_json::nlohmann_json cdpm_warnings)
# src/json/json_field.h is the project's internal JSON reader (also used by design/, privately).
target_include_directories(cdpm_runtime PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
