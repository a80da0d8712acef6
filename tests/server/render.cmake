# RENDER's tests (included by tests/server/CMakeLists.txt).
if(TARGET merian_render)
  add_executable(render_tests render_scene_test.cpp render_style_test.cpp render_camera_test.cpp
                              render_concurrency_test.cpp)
  target_link_libraries(render_tests PRIVATE merian_render GTest::gtest_main)
  target_compile_definitions(render_tests PRIVATE
    MERIAN_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  merian_target(render_tests)
  gtest_discover_tests(render_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS render)
endif()
