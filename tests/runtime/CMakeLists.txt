cdpm_add_tests_in_folder(${CMAKE_CURRENT_SOURCE_DIR} LIBS cdpm::runtime nlohmann_json::nlohmann_json)

# The C API from a C program (compiled as C, linked by the C++ driver for the C++ runtime).
add_executable(c_api_test c_api_test.c)
set_target_properties(c_api_test PROPERTIES C_STANDARD 11 C_STANDARD_REQUIRED ON
                                            LINKER_LANGUAGE CXX
                                            RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/tests)
target_compile_options(c_api_test PRIVATE -Wall -Wextra -Wpedantic)
target_link_libraries(c_api_test PRIVATE cdpm::runtime m)
add_test(NAME c_api_test COMMAND c_api_test ${PROJECT_SOURCE_DIR}/examples/schedules/example-rate.json
                                            ${CMAKE_CURRENT_SOURCE_DIR}/data/kt-string.json)
set_tests_properties(c_api_test PROPERTIES TIMEOUT 60)
