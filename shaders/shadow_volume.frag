#version 300 es
// Shadow volumes, fragment stage: nothing to write — only the stencil counts
// (z-fail: back faces behind the scene +1, front faces behind the scene -1).
precision highp float;
#include "common_screen_door.glsl"

out vec4 o_color;
void main() {
  if (faded_out()) discard;
  o_color = vec4(0.0);
}
