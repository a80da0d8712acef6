add_executable(merian_tiles_io_test tiles_io.test.cpp facades.test.cpp test_meshes.cpp)
target_link_libraries(merian_tiles_io_test PRIVATE merian_tiles_io merian_tiler_core GTest::gtest_main)
target_compile_definitions(merian_tiles_io_test PRIVATE MERIAN_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/../data")
merian_target(merian_tiles_io_test)
gtest_discover_tests(merian_tiles_io_test)

add_executable(merian_trees_test trees.test.cpp run_helpers.cpp metadata_conformance.cpp test_meshes.cpp)
target_link_libraries(merian_trees_test PRIVATE merian_tiles_io merian_tiler_core GTest::gtest_main)
target_compile_definitions(merian_trees_test PRIVATE
  MERIAN_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/../data"
  MERIAN_TILER_BIN="$<TARGET_FILE:merian-tiler>")
merian_target(merian_trees_test)
gtest_discover_tests(merian_trees_test)

add_executable(merian_ground_test ground.test.cpp)
target_link_libraries(merian_ground_test PRIVATE merian_tiles_io merian_tiler_core GTest::gtest_main)
target_compile_definitions(merian_ground_test PRIVATE MERIAN_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/../data")
merian_target(merian_ground_test)
gtest_discover_tests(merian_ground_test)

add_executable(merian_sun_test sun.test.cpp)
target_link_libraries(merian_sun_test PRIVATE merian_sun GTest::gtest_main)
merian_target(merian_sun_test)
gtest_discover_tests(merian_sun_test)

add_executable(merian_shadow_volumes_test shadow_volumes.test.cpp test_meshes.cpp)
target_link_libraries(merian_shadow_volumes_test PRIVATE merian_tiler_core GTest::gtest_main)
merian_target(merian_shadow_volumes_test)
gtest_discover_tests(merian_shadow_volumes_test)

# Unit tests per stage and end-to-end runs on fixtures (tests/data) and on
# the Helsinki extract.
file(GLOB MERIAN_TILER_STAGE_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/stage_*.test.cpp)
list(REMOVE_ITEM MERIAN_TILER_STAGE_TESTS ${CMAKE_CURRENT_SOURCE_DIR}/stage_levels.test.cpp)
add_executable(merian_tiler_test ${MERIAN_TILER_STAGE_TESTS} metadata_conformance.test.cpp metadata_conformance.cpp
  test_meshes.cpp run_helpers.cpp test_dem.cpp)
target_link_libraries(merian_tiler_test PRIVATE merian_tiler_core merian_roof_accuracy GTest::gtest_main)
target_compile_definitions(merian_tiler_test PRIVATE
  MERIAN_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/../data"
  MERIAN_HELSINKI_PBF="${CMAKE_CURRENT_SOURCE_DIR}/../../data/osm/Helsinki.osm.pbf"
  MERIAN_TILER_BIN="$<TARGET_FILE:merian-tiler>")
add_dependencies(merian_tiler_test merian-tiler)
merian_target(merian_tiler_test)
gtest_discover_tests(merian_tiler_test DISCOVERY_TIMEOUT 30 PROPERTIES TIMEOUT 300)

# Generalized levels on a 2 × 2 Helsinki: the city is tiled once, by the fixture
# levels_city, for every Levels.* case (its own main takes --tile-city=DIR). Its
# three runs took 377 s alone at load 10 and over 600 s beside the whole suite.
add_executable(merian_levels_test stage_levels.test.cpp run_helpers.cpp metadata_conformance.cpp test_meshes.cpp)
target_link_libraries(merian_levels_test PRIVATE merian_tiler_core GTest::gtest)
target_compile_definitions(merian_levels_test PRIVATE
  MERIAN_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/../data"
  MERIAN_HELSINKI_PBF="${CMAKE_CURRENT_SOURCE_DIR}/../../data/osm/Helsinki.osm.pbf"
  MERIAN_TILER_BIN="$<TARGET_FILE:merian-tiler>")
merian_target(merian_levels_test)
set(MERIAN_LEVELS_CITY ${CMAKE_CURRENT_BINARY_DIR}/levels-city)
add_test(NAME levels_city COMMAND merian_levels_test --tile-city=${MERIAN_LEVELS_CITY})
set_tests_properties(levels_city PROPERTIES FIXTURES_SETUP levels_city TIMEOUT 1800)
gtest_discover_tests(merian_levels_test DISCOVERY_TIMEOUT 30 PROPERTIES TIMEOUT 300
  FIXTURES_REQUIRED levels_city ENVIRONMENT MERIAN_LEVELS_CITY=${MERIAN_LEVELS_CITY})

add_executable(merian_cli_test option_table.test.cpp)
target_link_libraries(merian_cli_test PRIVATE merian_cli GTest::gtest_main)
merian_target(merian_cli_test)
gtest_discover_tests(merian_cli_test)

# The merian-tiler binary against hostile inputs and runs (broken-input
# fixtures in tests/data/tiler and its broken/ corpus, signals, stale staging
# dirs, shrink guard).
add_executable(merian_tiler_hostile_test hostile_runs.test.cpp broken_inputs.test.cpp run_helpers.cpp
  metadata_conformance.cpp test_meshes.cpp)
target_link_libraries(merian_tiler_hostile_test PRIVATE merian_tiler_core GTest::gtest_main)
target_compile_definitions(merian_tiler_hostile_test PRIVATE
  MERIAN_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/../data"
  MERIAN_TILER_BIN="$<TARGET_FILE:merian-tiler>")
add_dependencies(merian_tiler_hostile_test merian-tiler)
merian_target(merian_tiler_hostile_test)
gtest_discover_tests(merian_tiler_hostile_test DISCOVERY_TIMEOUT 30 PROPERTIES TIMEOUT 120)
