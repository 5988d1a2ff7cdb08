find_package(GTest REQUIRED)
include(${PROJECT_SOURCE_DIR}/cmake/CdpmTest.cmake)

# Each part owns its folder and its CMakeLists.txt there.
foreach(part runtime model synthesis simulation cli)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${part}/CMakeLists.txt)
    if(part STREQUAL "runtime" OR CDPM_BUILD_DESIGN)
      add_subdirectory(${part})
    endif()
  endif()
endforeach()
