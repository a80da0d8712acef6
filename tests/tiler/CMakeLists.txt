# owned by the tiler work
add_executable(merian_tiles_io_test tiles_io.test.cpp test_meshes.cpp)
target_link_libraries(merian_tiles_io_test PRIVATE merian_tiles_io GTest::gtest_main)
merian_target(merian_tiles_io_test)
gtest_discover_tests(merian_tiles_io_test)

if(TARGET merian_tiler_core)
  include(${CMAKE_CURRENT_SOURCE_DIR}/core_tests.cmake)
endif()
