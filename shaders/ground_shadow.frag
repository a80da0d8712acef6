#version 300 es
// Ground shadows, fragment stage: coverage 1 and the caster height (the
// largest wins where footprints overlap: MAX blending is not needed, the
// compose pass only asks "covered?" and "how far from the caster?").
precision highp float;
in float v_height;
#include "common_screen_door.glsl"

out vec4 o_color;
void main() {
  if (faded_out()) discard;
  o_color = vec4(1.0, v_height, 0.0, 1.0);
}
