#version 300 es
// Image-space edge map (Saito & Takahashi 1990 style G-buffer discontinuities, as
// used by Döllner & Walther 2003): normal creases, depth steps, feature borders.
// Weight fades out between edges.fade_start and edges.fade_end metres.
// texelFetch only: both GL implementations read exactly the same texels.
precision highp float;
precision highp int;
precision highp sampler2D;
precision highp usampler2D;

uniform sampler2D u_color;
uniform sampler2D u_normal;
uniform sampler2D u_depth;
uniform usampler2D u_feature;
uniform float u_normal_threshold;  // 1 - cos(angle) between neighbouring normals
uniform float u_depth_threshold;   // |second difference of depth| / depth
uniform float u_fade_start;
uniform float u_fade_end;
uniform float u_far;

out vec4 o_edge;

ivec2 g_size;

ivec2 clampTexel(ivec2 p) { return clamp(p, ivec2(0), g_size - 1); }

bool isGeometry(ivec2 p) { return texelFetch(u_color, clampTexel(p), 0).a > 0.5; }

float depthAt(ivec2 p) {
  p = clampTexel(p);
  return texelFetch(u_color, p, 0).a > 0.5 ? texelFetch(u_depth, p, 0).r : u_far;
}

void main() {
  g_size = textureSize(u_depth, 0);
  ivec2 p = ivec2(gl_FragCoord.xy);
  ivec2 offs[4] = ivec2[4](ivec2(1, 0), ivec2(-1, 0), ivec2(0, 1), ivec2(0, -1));

  bool geo = isGeometry(p);
  vec3 n = texelFetch(u_normal, p, 0).xyz;
  uvec2 f = texelFetch(u_feature, p, 0).xy;
  float d = depthAt(p);

  float edge = 0.0;
  float nearest = d;
  for (int i = 0; i < 4; ++i) {
    ivec2 q = clampTexel(p + offs[i]);
    float dq = depthAt(q);
    nearest = min(nearest, dq);
    if (texelFetch(u_feature, q, 0).xy != f) edge = 1.0;
    if (geo && isGeometry(q)) {
      vec3 nq = texelFetch(u_normal, q, 0).xyz;
      if (1.0 - dot(n, nq) > u_normal_threshold) edge = 1.0;
    }
  }
  // Second differences: zero on planes seen head-on, large at depth steps.
  float lx = abs(depthAt(p + offs[0]) + depthAt(p + offs[1]) - 2.0 * d);
  float ly = abs(depthAt(p + offs[2]) + depthAt(p + offs[3]) - 2.0 * d);
  if (max(lx, ly) > u_depth_threshold * nearest) edge = 1.0;

  float fade = 1.0 - smoothstep(u_fade_start, u_fade_end, nearest);
  o_edge = vec4(edge * fade, 0.0, 0.0, 1.0);
}
