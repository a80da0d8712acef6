# merian_render: OSMesa thumbnails running shaders/ and shaders/passes.json
# (docs/rendering.md). Linked by the server and by the tests in tests/server.
find_package(GeographicLib REQUIRED)
pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET osmesa)
find_package(ZLIB REQUIRED)

# The CSS colour keywords of color() are client/src/style/css_colors.json, compiled in.
file(READ ${PROJECT_SOURCE_DIR}/client/src/style/css_colors.json MERIAN_CSS_COLORS)
configure_file(css_color.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/css_color.cpp @ONLY)
# The style schema likewise (client/src/gl/style.js imports the same file).
file(READ ${PROJECT_SOURCE_DIR}/client/src/style/style.schema.json MERIAN_STYLE_SCHEMA)
configure_file(style.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/style.cpp @ONLY)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS
  ${PROJECT_SOURCE_DIR}/client/src/style/css_colors.json ${PROJECT_SOURCE_DIR}/client/src/style/style.schema.json)

add_library(merian_render STATIC
  ${CMAKE_CURRENT_BINARY_DIR}/css_color.cpp
  feature_attributes.cpp
  feature_style.cpp
  style_expr_eval.cpp
  style_expr_parse.cpp
  camera.cpp
  facade_lod.cpp
  offscreen.cpp
  pass_graph.cpp
  pass_runner.cpp
  pass_schema.cpp
  png.cpp
  ${CMAKE_CURRENT_BINARY_DIR}/style.cpp
  thumbnail.cpp
  tile_mesh.cpp
  tileset.cpp)
merian_target(merian_render)
target_include_directories(merian_render
  PUBLIC ${CMAKE_CURRENT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/tiler/include
  PRIVATE ${GeographicLib_INCLUDE_DIRS})
# valijson (Debian libvalijson-dev): header-only JSON Schema validation of passes.json.
find_path(VALIJSON_INCLUDE_DIR valijson/validator.hpp REQUIRED)
target_include_directories(merian_render SYSTEM PRIVATE /usr/include/stb ${VALIJSON_INCLUDE_DIR})
target_compile_definitions(merian_render PUBLIC GL_GLEXT_PROTOTYPES=1 GLM_FORCE_CXX17)
# libOSMesa exports every gl* function: never link libGL as well.
target_link_libraries(merian_render
  PUBLIC nlohmann_json::nlohmann_json PkgConfig::OSMESA Threads::Threads
  PRIVATE ${GeographicLib_LIBRARIES} ZLIB::ZLIB)
# Tiles are decoded with the tile contract's own reader.
target_link_libraries(merian_render PRIVATE merian_tiles_io)
# The ground of a terrain tileset (extras.merian_ground) through the tiler's one ground_height.
target_link_libraries(merian_render PUBLIC merian_ground)

# Benchmark and picture dump (scripts/bench/render.mjs runs it).
add_executable(merian-render-bench bench_main.cpp bench_scenes.cpp)
target_link_libraries(merian-render-bench PRIVATE merian_render)
target_compile_definitions(merian-render-bench PRIVATE MERIAN_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
merian_target(merian-render-bench)
