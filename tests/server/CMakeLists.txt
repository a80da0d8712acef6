# SERVER unit tests (GoogleTest); the node tests beside them (*.test.mjs) run
# against the real merian-server. RENDER's renderer tests live in render.cmake.
if(TARGET merian_http)
  add_executable(merian_server_tests
    paths_test.cpp
    options_test.cpp
    thumbnail_params_test.cpp
    params_cases_test.cpp
    http_util_test.cpp
    request_parser_test.cpp
    access_log_test.cpp)
  target_link_libraries(merian_server_tests PRIVATE merian_http GTest::gtest_main)
  target_compile_definitions(merian_server_tests PRIVATE MERIAN_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  merian_target(merian_server_tests)
  gtest_discover_tests(merian_server_tests)
endif()

include(${CMAKE_CURRENT_SOURCE_DIR}/render.cmake OPTIONAL)
