#version 300 es
// G-buffer pass, fragment stage: writes the four MRT targets of passes.json
// (base colour, view-space normal + 1 + surface tag, linear depth, feature id + drawable id).
precision highp float;
precision highp int;

uniform vec3 u_base_colors[8];   // style.base_colors, chosen by feature id
uniform int u_base_color_count;
uniform uint u_drawable_id;      // 1-based drawable index, 0 = background
uniform vec3 u_ground_colors[6]; // style ground.colors: street, rail, pedestrian, water, green, wood
uniform mat4 u_projection;
uniform vec2 u_viewport;

in vec3 v_normal;
in float v_depth;
flat in uint v_feature;
in vec4 v_style_colour;
flat in float v_show;
flat in uint v_surface;

#include "common_screen_door.glsl"
#include "common_facade.glsl"

layout(location = 0) out vec4 o_color;
layout(location = 1) out vec4 o_normal;
layout(location = 2) out float o_depth;
layout(location = 3) out uvec2 o_feature;

void main() {
  if (faded_out() || v_show < 0.5) discard;  // a feature style's show: false
  uint n = uint(clamp(u_base_color_count, 1, 8));
  vec3 base = u_base_colors[int(v_feature % n)];
  // thematic data onto a graphics parameter: the feature style's colour, weighted
  // by its alpha so a map keeps its palette (alpha 0: the palette alone)
  o_color = vec4(mix(base, v_style_colour.rgb, v_style_colour.a), 1.0);
  // the façade on walls (docs/rendering.md "Façades"); metres per pixel at this depth
  if (v_surface == 1u) o_color.rgb = facade_colour(o_color.rgb, v_feature, v_depth * 2.0 / (u_projection[1][1] * u_viewport.y));
  // ground features (surface tags 3..8) take their class colour, not the buildings' palette
  if (v_surface >= 3u) o_color = vec4(u_ground_colors[min(int(v_surface) - 3, 5)], 1.0);
  // w: 1 + the surface tag (0 where nothing was drawn), for the edge map's ground rule
  o_normal = vec4(normalize(v_normal), 1.0 + float(v_surface));
  o_depth = v_depth;
  o_feature = uvec2(v_feature, u_drawable_id);
}
