#version 300 es
// G-buffer pass, vertex stage. Attribute locations are part of the drawable
// contract (client/src/gl/README.md): 0 position, 1 normal, 2 feature id,
// 3 style colour (RGBA8 normalized: the feature style's color, or roofColor on roof
// vertices; alpha the weight over the palette), 4 style flags (x: shown);
// docs/styling.md "In the passes"; 5 surface tag (docs/tile-format.md "Surface tags",
// 0 when the tile has none; docs/rendering.md "Ground features"); 6, 7 the façade
// parameters (docs/tile-format.md "Façades"; (0, 0, 0, 0) — no floors — without them).
layout(location = 0) in vec3 a_position;
layout(location = 1) in vec3 a_normal;
layout(location = 2) in float a_feature_id;
layout(location = 3) in vec4 a_style_colour;
layout(location = 4) in vec4 a_style_flags;
layout(location = 5) in float a_surface;
layout(location = 6) in vec4 a_facade;
layout(location = 7) in vec4 a_facade_wall;

uniform mat4 u_model_view;   // tile → root frame → view, composed in double on the CPU
uniform mat4 u_projection;

const float GROUND_FEATURE_DEPTH_STEPS = 8.0;

out vec3 v_normal;           // view space
out float v_depth;           // linear view depth, metres
flat out uint v_feature;
out vec4 v_style_colour;
flat out float v_show;
flat out uint v_surface;
out vec4 v_facade;
flat out vec4 v_facade_wall;

void main() {
  vec4 p = u_model_view * vec4(a_position, 1.0);
  // model_view is rigid (translations and rotations only), so its 3x3 part
  // transforms normals as well.
  v_normal = mat3(u_model_view) * a_normal;
  v_depth = -p.z;
  v_feature = uint(a_feature_id + 0.5);
  v_style_colour = a_style_colour;
  v_show = a_style_flags.x;
  v_surface = uint(a_surface + 0.5);
  v_facade = a_facade;
  v_facade_wall = a_facade_wall;
  gl_Position = u_projection * p;
  // Ground features (surface tags 3..8) lie 5 cm over the terrain they are draped
  // on, less than one step of a 24-bit depth buffer beyond about 900 m (a step is
  // d² 2^-24 / near): pulled 8 steps towards the eye in window depth, a polygon
  // offset's "units" done here so that both runners do the same (docs/rendering.md
  // "Ground features").
  if (v_surface >= 3u) gl_Position.z -= GROUND_FEATURE_DEPTH_STEPS * (2.0 / 16777216.0) * gl_Position.w;
}
