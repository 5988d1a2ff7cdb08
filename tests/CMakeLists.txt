find_package(GTest REQUIRED)
include(${PROJECT_SOURCE_DIR}/cmake/CdpmTest.cmake)

# tests/<layer>/ mirrors the code; each folder's tests link that layer (and what it needs below),
# so a model test binary does not link Ipopt or NLopt.
add_subdirectory(support)
add_subdirectory(runtime)
add_subdirectory(fuzz)
if(CDPM_BUILD_DESIGN)
  foreach(layer trajectory model synthesis pipeline simulation validation report cli)
    add_subdirectory(${layer})
  endforeach()
endif()
