#version 300 es
// Shadow volumes, vertex stage: extrusion of the light-independent form of
// docs/tile-format.md "Shadow-volume primitive" (each vertex carries its face's
// normal; Everitt & Kilgard, "Practical and Robust Stenciled Shadow Volumes",
// 2002). A vertex whose face looks away from the sun is moved along the light
// until it lies below the ground plane z = 0 of the root frame: every receiver
// (ground and buildings) is at or above it, so nothing beyond can be shadowed,
// and the volume stays finite. Extruding to infinity (w = 0) instead made every
// side triangle reach the clip boundary; the clipped long edges did not
// rasterize watertight and left lines of false shadow along the light.
layout(location = 0) in vec3 a_position;
layout(location = 1) in vec3 a_normal;   // the face normal of this vertex

uniform mat4 u_model_view;
uniform mat4 u_projection;
uniform mat4 u_view;
uniform vec3 u_light_dir;                // towards the sun, root frame

// How far below the ground the far cap lies (m): more than a depth step where
// the ground is seen at a grazing angle, far away.
const float kBelowGround = 4.0;
// The longest extrusion (m), for a sun at or below the horizon.
const float kMaxExtrusion = 20000.0;

void main() {
  vec3 l = normalize(mat3(u_view) * u_light_dir);
  vec3 n = mat3(u_model_view) * a_normal;
  vec4 p = u_model_view * vec4(a_position, 1.0);
  if (dot(n, l) < 0.0) {
    vec3 up = mat3(u_view) * vec3(0.0, 0.0, 1.0);       // root z in view space
    float height = dot(up, p.xyz - u_view[3].xyz);       // above z = 0 (u_view[3]: the root origin)
    float rise = dot(up, l);                             // sin(sun elevation)
    float t = rise > 0.0 ? min((height + kBelowGround) / rise, kMaxExtrusion) : kMaxExtrusion;
    gl_Position = u_projection * vec4(p.xyz - l * max(t, 0.0), 1.0);
  } else {
    // Lit faces are the near cap: pushed away from the eye, along the view ray,
    // by more than the depth buffer's step at this distance, so they never
    // shadow the surface they lie on. The push depends on the position only:
    // the copies of a corner in its faces (one per face normal) stay one point,
    // so the volume stays closed there — pushing each face along its own normal
    // opened a thin slit from every such corner to the extruded one, and rays
    // through it drew dotted lines of false shadow.
    float d = max(length(p.xyz), 1.0);
    float near = u_projection[3][2] / (u_projection[2][2] - 1.0);
    float bias = 0.02 + 8.0 * d * d / (near * 16777216.0);
    gl_Position = u_projection * vec4(p.xyz * (1.0 + bias / d), 1.0);
  }
}
