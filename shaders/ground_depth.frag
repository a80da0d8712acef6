#version 300 es
// Ground depth: writes the depth of the ground (common_ground.glsl) where
// nothing was drawn, so that shadow volumes (stencil z-fail) shadow the ground
// too. Buildings keep their depth (the ground lies behind them: depth LESS).
precision highp float;

uniform mat4 u_view;
uniform mat4 u_projection;
uniform mat4 u_inv_projection;
uniform vec2 u_viewport;

out vec4 o_color;

#include "common_ground.glsl"


void main() {
  vec2 ndc = gl_FragCoord.xy / u_viewport * 2.0 - 1.0;
  vec4 v = u_inv_projection * vec4(ndc, -1.0, 1.0);  // on the near plane (no far plane: docs/rendering.md)
  vec3 dir = v.xyz / v.w;                   // view space, from the eye
  mat3 toRoot = transpose(mat3(u_view));    // view → root frame (rotation)
  float t = groundHit(-(toRoot * u_view[3].xyz), toRoot * dir);
  if (t <= 0.0) discard;                    // sky
  vec4 c = u_projection * vec4(dir * t, 1.0);
  float z = c.z / c.w;
  if (z >= 1.0) discard;                    // beyond the far plane
  gl_FragDepth = z * 0.5 + 0.5;
  o_color = vec4(0.0);
}
