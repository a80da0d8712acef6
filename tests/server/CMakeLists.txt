# Server unit tests (GoogleTest); the node tests beside them (*.test.mjs) run
# against the real merian-server.
add_executable(merian_server_tests
  paths.test.cpp
  options.test.cpp
  thumbnail_params.test.cpp
  params_cases.test.cpp
  http_util.test.cpp
  request_parser.test.cpp
  access_log.test.cpp)
target_link_libraries(merian_server_tests PRIVATE merian_http GTest::gtest_main)
target_compile_definitions(merian_server_tests PRIVATE MERIAN_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
merian_target(merian_server_tests)
gtest_discover_tests(merian_server_tests)

# The thumbnail renderer (merian_render).
add_executable(render_tests render_scene.test.cpp render_facade_lod.test.cpp render_style.test.cpp render_camera.test.cpp render_pass_graph.test.cpp
                            render_selection_cases.test.cpp render_concurrency.test.cpp
                            style_cases.test.cpp)
target_link_libraries(render_tests PRIVATE merian_render GTest::gtest_main)
target_compile_definitions(render_tests PRIVATE
  MERIAN_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
merian_target(render_tests)
gtest_discover_tests(render_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS render)

# Shadow masks against CPU ground truth (CGAL AABB tree in its own TU).
find_package(CGAL REQUIRED)
add_library(shadow_truth STATIC shadow_truth_cgal.cpp)
target_link_libraries(shadow_truth PUBLIC CGAL::CGAL)
target_include_directories(shadow_truth PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
add_executable(render_shadow_tests render_shadow.test.cpp render_shadow_helsinki.test.cpp render_trees.test.cpp)
target_link_libraries(render_shadow_tests PRIVATE merian_render merian_tiler_core shadow_truth GTest::gtest_main)
target_compile_definitions(render_shadow_tests PRIVATE MERIAN_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
merian_target(render_shadow_tests)
gtest_discover_tests(render_shadow_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS render)
