cmake_minimum_required(VERSION 3.25)
project(merian VERSION 0.1.0 LANGUAGES C CXX)

# One place for compiler settings (after cesium-native's configure_cesium_library).
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "" FORCE)
endif()
option(MERIAN_WERROR "Treat warnings as errors" OFF)
option(MERIAN_TESTS "Build the C++ tests" ON)

function(merian_target target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wno-unused-parameter)
  if(MERIAN_WERROR)
    target_compile_options(${target} PRIVATE -Werror)
  endif()
endfunction()

list(APPEND CMAKE_MODULE_PATH /usr/share/cmake/geographiclib)
find_package(PkgConfig REQUIRED)
find_package(Threads REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(draco REQUIRED)
find_package(Eigen3 REQUIRED)

add_subdirectory(tiler)
add_subdirectory(server)

# Every shader of shaders/ is compiled at build time (after filament): one that
# does not compile fails the build, not a draw in the client or the renderer.
# glslangValidator (Debian glslang-tools) takes the stage from the extension and
# the language from `#version 300 es`; each stage file compiles alone once its
# `#include "NAME.glsl"` lines are expanded (shaders/README.md "Includes";
# cmake/shader_check.cmake).
find_program(GLSLANG_VALIDATOR glslangValidator REQUIRED)
file(GLOB MERIAN_SHADERS CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/shaders/*.vert ${PROJECT_SOURCE_DIR}/shaders/*.frag)
file(GLOB MERIAN_SHADER_SNIPPETS CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/shaders/*.glsl)
set(MERIAN_SHADER_STAMPS)
foreach(shader ${MERIAN_SHADERS})
  get_filename_component(name ${shader} NAME)
  set(stamp ${CMAKE_BINARY_DIR}/shader-check/${name}.ok)
  add_custom_command(OUTPUT ${stamp}
    COMMAND ${CMAKE_COMMAND} -DSHADER=${shader} -DOUT=${CMAKE_BINARY_DIR}/shader-check/${name}
            -DVALIDATOR=${GLSLANG_VALIDATOR} -P ${PROJECT_SOURCE_DIR}/cmake/shader_check.cmake
    COMMAND ${CMAKE_COMMAND} -E touch ${stamp}
    DEPENDS ${shader} ${MERIAN_SHADER_SNIPPETS} ${PROJECT_SOURCE_DIR}/cmake/shader_check.cmake
    COMMENT "glslangValidator shaders/${name}"
    VERBATIM)
  list(APPEND MERIAN_SHADER_STAMPS ${stamp})
endforeach()
add_custom_target(merian_shaders ALL DEPENDS ${MERIAN_SHADER_STAMPS})
if(MERIAN_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
