#version 300 es
// Stylized strokes, vertex stage (Döllner & Walther 2003, "Real-Time Expressive
// Rendering of City Models", §4: principal edges as camera-facing billboards with
// stroke textures). 6 vertices per stroke quad, ceil(strokes.count) (at most 3)
// strokes per principal edge (MERIAN_npr_edges), drawn without instancing: the
// edge's record comes from u_edge_records by gl_VertexID (passes.json "strokes";
// SwiftShader runs every instance of an instanced draw as a draw of its own, which
// cost more than the strokes themselves). Everything random comes from the edge's
// seed, never from the frame, so strokes don't flicker when the camera moves.
precision highp float;
precision highp int;
precision highp sampler2D;

// 4 RGBA32F texels per edge, 1024 edges per row: (p0, info) (p1, 0) (nA, 0) (nB, 0);
// endpoints in the glTF tile frame, nA the normal of the face whose triangle holds
// the pair, nB = nA for borders, info = class | smooth << 3 | seed << 4.
uniform sampler2D u_edge_records;
uniform mat4 u_model_view;
uniform mat4 u_projection;
uniform vec2 u_viewport;
uniform float u_width;           // px
uniform float u_count;           // strokes per edge, 1..3
uniform float u_length_jitter;   // px: each end over/undershoots by up to this
uniform float u_tilt;            // px: each end is offset across by up to this
uniform float u_wobble;          // px: distortion amplitude (fragment stage)
uniform float u_depth_offset;    // in stroke half-widths, towards the eye
uniform float u_creases;         // 1: draw creases facing the camera; 0: silhouettes and borders only
uniform float u_min_length;      // px: shorter strokes use the middle segment only
uniform float u_cull_length;     // px: fade out below 2x this, gone below it
uniform float u_fade_start;      // m
uniform float u_fade_end;        // m
uniform float u_class_texture[8];  // atlas row per edge class
uniform float u_class_width[8];    // width factor per edge class

out vec2 v_uv;             // x: px along the stroke from its start; y: px across from its axis
flat out vec4 v_stroke;    // stroke length px, atlas row, middle only (0/1), alpha
flat out vec2 v_shape;     // half-width px, wobble phase

const vec2 QUAD[6] = vec2[6](vec2(0.0, -1.0), vec2(1.0, -1.0), vec2(1.0, 1.0),
                             vec2(0.0, -1.0), vec2(1.0, 1.0), vec2(0.0, 1.0));

// integer hash → [0, 1) (no trigonometry: both GL implementations agree bit for bit)
float rand(uint x) {
  x ^= x >> 16; x *= 0x7feb352du; x ^= x >> 15; x *= 0x846ca68bu; x ^= x >> 16;
  return float(x >> 8) / 16777216.0;
}

void cull() { gl_Position = vec4(2.0, 2.0, 2.0, 1.0); v_uv = vec2(0.0); v_stroke = vec4(0.0); v_shape = vec2(0.0); }

vec2 toScreen(vec4 q) { vec4 c = u_projection * q; return (c.xy / c.w * 0.5 + 0.5) * u_viewport; }

void main() {
  int perEdge = 6 * clamp(int(ceil(u_count)), 1, 3);
  int e = gl_VertexID / perEdge, v = gl_VertexID - e * perEdge;
  int stroke = v / 6;
  vec2 corner = QUAD[v % 6];
  ivec2 r = ivec2((e % 1024) * 4, e / 1024);
  vec4 r0 = texelFetch(u_edge_records, r, 0);
  vec3 a_p0 = r0.xyz, a_p1 = texelFetch(u_edge_records, r + ivec2(1, 0), 0).xyz;
  vec3 a_n0 = texelFetch(u_edge_records, r + ivec2(2, 0), 0).xyz;
  vec3 a_n1 = texelFetch(u_edge_records, r + ivec2(3, 0), 0).xyz;
  uint info = uint(r0.w + 0.5);
  uint cls = info & 7u;
  bool smoothSeam = (info & 8u) != 0u;
  uint seed = info >> 4;
  if (float(stroke) >= u_count) { cull(); return; }

  vec4 q0 = u_model_view * vec4(a_p0, 1.0);
  vec4 q1 = u_model_view * vec4(a_p1, 1.0);
  // Silhouette test per frame: faces towards the eye (view space, eye at 0).
  vec3 mid = 0.5 * (q0.xyz + q1.xyz);
  bool f0 = dot(mat3(u_model_view) * a_n0, -mid) > 0.0;
  bool f1 = dot(mat3(u_model_view) * a_n1, -mid) > 0.0;
  bool border = cls == 6u;
  bool silhouette = f0 != f1;
  if (!(border || silhouette || (!smoothSeam && u_creases > 0.5 && (f0 || f1)))) { cull(); return; }

  // Clip the segment to the near plane (view z = -near).
  float near = u_projection[3][2] / (u_projection[2][2] - 1.0);
  float zc = -near * 1.001;
  if (q0.z > zc && q1.z > zc) { cull(); return; }
  if (q0.z > zc) q0 = mix(q0, q1, (q0.z - zc) / (q0.z - q1.z));
  if (q1.z > zc) q1 = mix(q1, q0, (q1.z - zc) / (q1.z - q0.z));

  vec2 s0 = toScreen(q0), s1 = toScreen(q1);
  float len = length(s1 - s0);
  // Importance: short on screen or far away → faded (and middle segment only).
  float dist = length(mid);
  float alpha = (1.0 - smoothstep(u_fade_start, u_fade_end, dist)) *
                clamp((len - u_cull_length) / max(u_cull_length, 1e-3), 0.0, 1.0);
  if (alpha <= 0.0 || len < 1e-3) { cull(); return; }

  // Seeded jitter: ends over/undershoot along and shift across (tilt).
  uint key = seed * 4u + uint(stroke);
  float e0 = max((rand(key * 8u + 1u) * 2.0 - 1.0) * u_length_jitter, -0.25 * len);
  float e1 = max((rand(key * 8u + 2u) * 2.0 - 1.0) * u_length_jitter, -0.25 * len);
  float t0 = (rand(key * 8u + 3u) * 2.0 - 1.0) * u_tilt;
  float t1 = (rand(key * 8u + 4u) * 2.0 - 1.0) * u_tilt;
  vec2 dir = (s1 - s0) / len;
  vec2 perp = vec2(-dir.y, dir.x);
  vec2 a = s0 - dir * e0 + perp * t0;
  vec2 b = s1 + dir * e1 + perp * t1;
  float hw = 0.5 * u_width * u_class_width[cls];
  float reach = hw + abs(u_wobble) + 1.0;   // quad half-height: stroke plus wobble plus 1 px for filtering
  vec2 sdir = normalize(b - a), sperp = vec2(-sdir.y, sdir.x);
  vec2 p = mix(a, b, corner.x) + sperp * corner.y * reach;

  // Depth of the quad: the edge's view point at the extended parameter, moved
  // towards the eye by u_depth_offset half-widths of screen size at that depth.
  // Why: within hw px of a concave edge the adjacent faces come nearer by up to
  // hw px × cot(angle between face and view ray); an offset of k half-widths
  // keeps the stroke in front of faces down to atan(1/k) (k = 2: 27°). Convex
  // edges lie in front of their faces anyway. The price: an occluder less than
  // that offset in front of an edge does not hide its stroke.
  float t = corner.x < 0.5 ? -e0 / len : 1.0 + e1 / len;
  vec3 q = mix(q0.xyz, q1.xyz, t);
  float pixel = -q.z * 2.0 / (u_projection[1][1] * u_viewport.y);  // metres per px at that depth
  q *= max(1.0 - u_depth_offset * hw * pixel / max(length(q), 1e-6), 0.0);
  vec4 c = u_projection * vec4(q, 1.0);
  gl_Position = vec4((p / u_viewport * 2.0 - 1.0) * c.w, c.z, c.w);

  float slen = length(b - a);
  v_uv = vec2(corner.x * slen, corner.y * reach);
  v_stroke = vec4(slen, u_class_texture[cls], len < u_min_length ? 1.0 : 0.0, alpha);
  v_shape = vec2(hw, rand(key * 8u + 5u) * 64.0);
}
