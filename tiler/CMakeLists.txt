# merian-tiler and its libraries; the tile contract is docs/tile-format.md.

# merian_tiles_io: the tile contract's reader and writer. The server's renderer
# links it; it holds the project's one tinygltf implementation (with Draco), and
# the edge-record and shadow-volume derivations the reader runs on every decoded tile.
add_library(merian_tiles_io STATIC
  src/tiles/tinygltf_impl.cpp
  src/tiles/tile_reader.cpp
  src/tiles/gltf_writer.cpp
  src/derive/edge_records.cpp
  src/derive/shadow_volumes.cpp
  src/derive/facades.cpp)
target_include_directories(merian_tiles_io PUBLIC include)
target_include_directories(merian_tiles_io SYSTEM PRIVATE /usr/include/stb)
target_link_libraries(merian_tiles_io PUBLIC draco::draco nlohmann_json::nlohmann_json)
set_target_properties(merian_tiles_io PROPERTIES POSITION_INDEPENDENT_CODE ON)
merian_target(merian_tiles_io)
# tinygltf and stb are third-party code: don't drown our warnings in theirs.
set_source_files_properties(src/tiles/tinygltf_impl.cpp PROPERTIES COMPILE_OPTIONS "-w")

# merian_sun: solar position (NREL SPA), for the tiler, the server and tests.
add_library(merian_sun STATIC src/geo/sun.cpp)
target_include_directories(merian_sun PUBLIC include)
set_target_properties(merian_sun PROPERTIES POSITION_INDEPENDENT_CODE ON)
merian_target(merian_sun)
add_executable(merian-sun src/cli/sun_main.cpp)
target_link_libraries(merian-sun PRIVATE merian_sun nlohmann_json::nlohmann_json)
merian_target(merian-sun)

find_package(CGAL REQUIRED)
find_package(GeographicLib REQUIRED)
find_package(GDAL REQUIRED)
find_package(ZLIB REQUIRED)
find_package(BZip2 REQUIRED)
find_package(EXPAT REQUIRED)
find_package(OpenSSL REQUIRED)  # SHA-256 of manifest.json (libssl-dev)

# CGAL lives in its own TU and library: it is slow to compile.
add_library(merian_triangulate STATIC src/model/triangulate.cpp)
target_include_directories(merian_triangulate PUBLIC include)
target_link_libraries(merian_triangulate PUBLIC CGAL::CGAL nlohmann_json::nlohmann_json)
merian_target(merian_triangulate)
add_library(merian_skeleton STATIC src/model/skeleton_cgal.cpp)
target_include_directories(merian_skeleton PUBLIC include)
target_link_libraries(merian_skeleton PUBLIC CGAL::CGAL)
merian_target(merian_skeleton)

# Cells of the generalization: CGAL Arrangement_2 with exact constructions.
add_library(merian_cells STATIC src/generalize/cells.cpp)
target_include_directories(merian_cells PUBLIC include)
target_link_libraries(merian_cells PUBLIC CGAL::CGAL nlohmann_json::nlohmann_json)
merian_target(merian_cells)

# The default landmark rule is config/landmarks.json itself, compiled in.
file(READ ${PROJECT_SOURCE_DIR}/config/landmarks.json MERIAN_LANDMARK_RULES)
configure_file(src/generalize/landmark_rule_default.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/landmark_rule_default.cpp @ONLY)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/config/landmarks.json)

# The ground rules are config/ground.json itself, compiled in.
file(READ ${PROJECT_SOURCE_DIR}/config/ground.json MERIAN_GROUND_RULES)
configure_file(src/model/ground_rules_default.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/ground_rules_default.cpp @ONLY)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/config/ground.json)

# merian_ground: the one ground (merian/ground.h) and its queries, for the tiler and
# for the server's cameras, which read the ground tileset.json carries.
add_library(merian_ground STATIC src/model/ground.cpp)
target_include_directories(merian_ground PUBLIC include)
merian_target(merian_ground)

# merian_tiler_core: every stage of pipeline.h plus the run; the CLI and the
# tests link it.
add_library(merian_tiler_core STATIC
  src/io/read_osm.cpp
  src/io/read_ogr.cpp
  src/io/read_cityjson.cpp
  src/io/replicate_osm.cpp
  src/io/coordinates.cpp
  src/io/read_dem.cpp
  src/io/config_json.cpp
  src/geo/frames.cpp
  src/generalize/aggregate.cpp
  src/generalize/geometric_error.cpp
  src/generalize/landmark_rule.cpp
  ${CMAKE_CURRENT_BINARY_DIR}/landmark_rule_default.cpp
  src/model/terrain.cpp
  src/model/terrain_surface.cpp
  src/model/footprint_repair.cpp
  src/model/footprint_cap.cpp
  src/model/heights.cpp
  src/model/building.cpp
  src/model/extrude.cpp
  src/model/party_walls.cpp
  src/model/roofs.cpp
  src/model/roofs_shapes.cpp
  src/model/roofs_skeleton.cpp
  src/model/roofs_curved.cpp
  src/model/roofs_mesh.cpp
  src/model/landmarks.cpp
  src/model/skeleton_pool.cpp
  src/model/ground_rules.cpp
  ${CMAKE_CURRENT_BINARY_DIR}/ground_rules_default.cpp
  src/model/ground_features.cpp
  src/model/ground_sea.cpp
  src/model/trees.cpp
  src/model/tree_prototypes.cpp
  src/derive/edges.cpp
  src/tiles/partition.cpp
  src/tiles/shard_grid.cpp
  src/tiles/tileset_writer.cpp
  src/pipeline/prepare.cpp
  src/pipeline/build_tile.cpp
  src/pipeline/build_generalized_tile.cpp
  src/pipeline/build_ground_tile.cpp
  src/pipeline/build_terrain.cpp
  src/pipeline/build_tree_tile.cpp
  src/pipeline/report.cpp
  src/pipeline/output_dir.cpp
  src/pipeline/output_guard.cpp
  src/pipeline/manifest.cpp
  src/pipeline/interrupt.cpp
  src/pipeline/run.cpp
  src/pipeline/merge.cpp)
target_include_directories(merian_tiler_core PUBLIC include)
target_include_directories(merian_tiler_core SYSTEM PRIVATE ${GeographicLib_INCLUDE_DIRS})
target_compile_definitions(merian_tiler_core PUBLIC MERIAN_VERSION="${PROJECT_VERSION}")
target_link_libraries(merian_tiler_core PUBLIC merian_ground merian_tiles_io merian_triangulate merian_skeleton merian_cells merian_sun
  ${GeographicLib_LIBRARIES} GDAL::GDAL ZLIB::ZLIB BZip2::BZip2 EXPAT::EXPAT OpenSSL::Crypto Threads::Threads)
merian_target(merian_tiler_core)

# merian_cli: the option table and exit codes every merian program shares
# (merian/option_table.h, merian/exit_codes.h); the server links it too.
add_library(merian_cli STATIC src/cli/option_table.cpp)
target_include_directories(merian_cli PUBLIC include)
merian_target(merian_cli)

add_executable(merian-tiler src/cli/main.cpp src/cli/options.cpp src/cli/progress.cpp)
target_link_libraries(merian-tiler PRIVATE merian_tiler_core merian_cli)
merian_target(merian-tiler)

# Measurements for scripts/bench/tiler.sh (not installed, not a test).
add_executable(merian-tiler-bench src/cli/bench_main.cpp)
target_link_libraries(merian-tiler-bench PRIVATE merian_tiler_core)
merian_target(merian-tiler-bench)

# What the skeleton's work bounds cost (merian-skeleton-bench; not a test).
add_executable(merian-skeleton-bench src/cli/skeleton_bench_main.cpp)
target_link_libraries(merian-skeleton-bench PRIVATE merian_tiler_core)
merian_target(merian-skeleton-bench)

# Roof accuracy against CityJSON LoD2 ground truth: merian-roof-bench
# (scripts/bench/roofs.sh) and the accuracy test link it.
add_library(merian_roof_accuracy STATIC src/bench/roof_accuracy.cpp)
target_link_libraries(merian_roof_accuracy PUBLIC merian_tiler_core)
merian_target(merian_roof_accuracy)
add_executable(merian-roof-bench src/cli/roof_bench_main.cpp)
target_link_libraries(merian-roof-bench PRIVATE merian_roof_accuracy)
merian_target(merian-roof-bench)
