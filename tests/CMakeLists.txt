find_package(GTest REQUIRED)
include(GoogleTest)
add_subdirectory(tiler)
add_subdirectory(server)
