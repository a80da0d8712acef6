# owned by the tiler work; see docs/tile-format.md

# merian_tiles_io: the tile contract's reader and writer. RENDER's server code
# links it; it holds the project's one tinygltf implementation (with Draco).
add_library(merian_tiles_io STATIC
  src/tiles/tinygltf_impl.cpp
  src/tiles/tile_reader.cpp
  src/tiles/gltf_writer.cpp)
target_include_directories(merian_tiles_io PUBLIC include)
target_include_directories(merian_tiles_io SYSTEM PRIVATE /usr/include/stb)
target_link_libraries(merian_tiles_io PUBLIC draco::draco nlohmann_json::nlohmann_json)
set_target_properties(merian_tiles_io PROPERTIES POSITION_INDEPENDENT_CODE ON)
merian_target(merian_tiles_io)
# tinygltf and stb are third-party code: don't drown our warnings in theirs.
set_source_files_properties(src/tiles/tinygltf_impl.cpp PROPERTIES COMPILE_OPTIONS "-w")

if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/CMakeLists.core.cmake)
  include(CMakeLists.core.cmake)
endif()
