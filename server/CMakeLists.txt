# merian-server: static tiles, client, styles, and OSMesa thumbnails, on its own
# epoll HTTP/1.1 core (src/http/http_server.h).
find_package(ZLIB REQUIRED)

# The thumbnail renderer (merian_render: OSMesa, the pass graph of shaders/).
add_subdirectory(src/render)

# Everything but main(): the unit tests link it too.
add_library(merian_http STATIC
  src/http/options.cpp
  src/http/message.cpp
  src/http/request_parser.cpp
  src/http/http_server.cpp
  src/http/paths.cpp
  src/http/mime.cpp
  src/http/http_util.cpp
  src/http/metrics.cpp
  src/http/access_log.cpp
  src/http/render_queue.cpp
  src/http/thumbnail_params.cpp
  src/http/static_files.cpp
  src/http/server.cpp)
target_include_directories(merian_http PUBLIC
  ${CMAKE_CURRENT_SOURCE_DIR}/src
  ${PROJECT_SOURCE_DIR}/tiler/include)
target_link_libraries(merian_http PUBLIC
  nlohmann_json::nlohmann_json ZLIB::ZLIB Threads::Threads merian_sun merian_cli)
target_compile_definitions(merian_http PUBLIC MERIAN_VERSION="${PROJECT_VERSION}")
target_link_libraries(merian_http PUBLIC merian_render)
merian_target(merian_http)

add_executable(merian-server src/main.cpp)
target_link_libraries(merian-server PRIVATE merian_http)
merian_target(merian-server)
