#version 300 es
// Ground shadows, vertex stage: every vertex of the building mesh projected
// along the light onto its tile's ground plane, z = 0 of the tile's own frame
// (glTF y = 0: tangent to the ellipsoid under the tile's centre, docs/tile-format.md
// "Frames"; the footprint's shadow on the reference surface). v_height: the
// vertex's height above the ground, so that soft shadows can widen their
// penumbra with distance from the caster.
layout(location = 0) in vec3 a_position;

uniform mat4 u_model_view;
uniform mat4 u_projection;
uniform mat4 u_view;
uniform vec3 u_light_dir;

out float v_height;

void main() {
  vec3 l = normalize(mat3(u_view) * u_light_dir);
  vec3 n = normalize(mat3(u_model_view) * vec3(0.0, 1.0, 0.0));
  float d0 = -dot(n, u_model_view[3].xyz);  // ground plane: dot(n, x) + d0 = 0
  vec3 p = (u_model_view * vec4(a_position, 1.0)).xyz;
  float h = max(dot(n, p) + d0, 0.0);
  // a sun at or below the horizon casts no ground shadow (and would divide by 0)
  float up = max(dot(n, l), 1e-3);
  v_height = h;
  gl_Position = u_projection * vec4(p - l * (h / up), 1.0);
}
