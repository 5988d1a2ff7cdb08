# A project outside this repository: it only knows an install prefix (CMAKE_PREFIX_PATH).
cmake_minimum_required(VERSION 3.22)
project(cdpm_consumer LANGUAGES C CXX)
find_package(cdpm 0.1 REQUIRED CONFIG)
add_executable(consumer consumer.cc)
target_link_libraries(consumer PRIVATE cdpm::runtime)
add_executable(consumer_c consumer.c)
set_target_properties(consumer_c PROPERTIES LINKER_LANGUAGE CXX)
target_link_libraries(consumer_c PRIVATE cdpm::runtime)
