#version 300 es
// G-buffer pass, fragment stage: writes the four MRT targets of passes.json
// (base colour, view-space normal, linear depth, feature id + drawable id).
precision highp float;
precision highp int;

uniform vec3 u_base_colors[8];   // style.base_colors, chosen by feature id
uniform int u_base_color_count;
uniform uint u_drawable_id;      // 1-based drawable index, 0 = background
uniform float u_roof_colour;     // style thematic.roof_colour: weight of a tagged roof colour

in vec3 v_normal;
in float v_depth;
flat in uint v_feature;
in vec4 v_roof_colour;

#include "common_screen_door.glsl"

layout(location = 0) out vec4 o_color;
layout(location = 1) out vec4 o_normal;
layout(location = 2) out float o_depth;
layout(location = 3) out uvec2 o_feature;

void main() {
  if (faded_out()) discard;
  uint n = uint(clamp(u_base_color_count, 1, 8));
  vec3 base = u_base_colors[int(v_feature % n)];
  // thematic data onto a graphics parameter: the tagged roof colour, weighted
  // by the style so a map keeps its palette (alpha is 0 off roofs)
  o_color = vec4(mix(base, v_roof_colour.rgb, u_roof_colour * step(0.5, v_roof_colour.a)), 1.0);
  o_normal = vec4(normalize(v_normal), 1.0);
  o_depth = v_depth;
  o_feature = uvec2(v_feature, u_drawable_id);
}
