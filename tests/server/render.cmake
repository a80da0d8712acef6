# RENDER's tests (included by tests/server/CMakeLists.txt).
if(TARGET merian_render)
  add_executable(render_tests render_scene_test.cpp render_style_test.cpp render_camera_test.cpp render_pass_graph_test.cpp render_selection_cases_test.cpp
                              render_concurrency_test.cpp)
  target_link_libraries(render_tests PRIVATE merian_render GTest::gtest_main)
  target_compile_definitions(render_tests PRIVATE
    MERIAN_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  merian_target(render_tests)
  gtest_discover_tests(render_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS render)
endif()

# SHADOWS: shadow masks against CPU ground truth (CGAL AABB tree in its own TU).
if(TARGET merian_render)
  find_package(CGAL REQUIRED)
  add_library(shadow_truth STATIC shadow_truth_cgal.cpp)
  target_link_libraries(shadow_truth PUBLIC CGAL::CGAL)
  target_include_directories(shadow_truth PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
  add_executable(render_shadow_tests render_shadow_test.cpp render_shadow_helsinki_test.cpp
                 ${PROJECT_SOURCE_DIR}/tiler/src/derive/shadow_volumes.cpp)
  target_link_libraries(render_shadow_tests PRIVATE merian_render shadow_truth GTest::gtest_main)
  target_compile_definitions(render_shadow_tests PRIVATE MERIAN_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  merian_target(render_shadow_tests)
  gtest_discover_tests(render_shadow_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS render)
endif()
