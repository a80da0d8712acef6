#version 300 es
// Shadow volumes, vertex stage: extrusion of the light-independent form of
// docs/tile-format.md "Shadow-volume primitive" (each vertex carries its face's
// normal). A vertex whose face looks away from the sun goes to infinity along
// the light, w = 0 (Everitt & Kilgard, "Practical and Robust Stenciled Shadow
// Volumes", 2002); its depth is put just inside the far plane so that an
// ordinary projection keeps it (an infinite far plane for those vertices only,
// the others use the G-buffer's projection so depths match exactly).
layout(location = 0) in vec3 a_position;
layout(location = 1) in vec3 a_normal;   // the face normal of this vertex

uniform mat4 u_model_view;
uniform mat4 u_projection;
uniform mat4 u_view;
uniform vec3 u_light_dir;                // towards the sun, root frame

void main() {
  vec3 l = normalize(mat3(u_view) * u_light_dir);
  vec3 n = mat3(u_model_view) * a_normal;
  vec4 p = u_model_view * vec4(a_position, 1.0);
  if (dot(n, l) < 0.0) {
    vec4 c = u_projection * vec4(-l, 0.0);
    gl_Position = vec4(c.xy, c.w * (1.0 - 1e-6), c.w);
  } else {
    // Lit faces are the near cap: moved into the solid by more than the depth
    // buffer's step at this distance, so they never shadow themselves.
    float d = max(-p.z, 1.0);
    float near = u_projection[3][2] / (u_projection[2][2] - 1.0);
    float bias = 0.02 + 8.0 * d * d / (near * 16777216.0);
    gl_Position = u_projection * vec4(p.xyz - n * bias, 1.0);
  }
}
