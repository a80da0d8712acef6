#version 300 es
// Image-space edge map (Saito & Takahashi 1990 style G-buffer discontinuities, as
// used by Döllner & Walther 2003): normal creases, depth steps, feature borders,
// ground class borders (docs/rendering.md "Ground features").
// Weight fades out between edges.fade_start and edges.fade_end metres.
// texelFetch only: both GL implementations read exactly the same texels.
precision highp float;
precision highp int;
precision highp sampler2D;
precision highp usampler2D;

uniform sampler2D u_normal;
uniform sampler2D u_depth;       // 0 where no geometry was drawn (cleared)
uniform usampler2D u_feature;
uniform float u_normal_threshold;  // 1 - cos(angle) between neighbouring normals
uniform float u_depth_threshold;   // |second difference of depth| / depth
uniform float u_fade_start;
uniform float u_fade_end;
uniform float u_far;

out vec4 o_edge;

void main() {
  ivec2 size = textureSize(u_depth, 0);
  ivec2 p = ivec2(gl_FragCoord.xy);
  // Right, left, up, down — clamped at the border (an image edge is no edge).
  ivec2 q[4] = ivec2[4](ivec2(min(p.x + 1, size.x - 1), p.y), ivec2(max(p.x - 1, 0), p.y),
                        ivec2(p.x, min(p.y + 1, size.y - 1)), ivec2(p.x, max(p.y - 1, 0)));

  float raw = texelFetch(u_depth, p, 0).r;
  bool geo = raw > 0.0;
  float d = geo ? raw : u_far;
  vec4 nw = texelFetch(u_normal, p, 0);
  vec3 n = nw.xyz;
  float s = nw.w;  // 1 + surface tag, 0 where nothing was drawn (gbuffer.frag)
  uvec2 f = texelFetch(u_feature, p, 0).xy;

  float edge = 0.0;
  float nearest = d;
  float dq[4];
  for (int i = 0; i < 4; ++i) {
    float r = texelFetch(u_depth, q[i], 0).r;
    dq[i] = r > 0.0 ? r : u_far;
    nearest = min(nearest, dq[i]);
    // Ground features (surface tag >= 3) border where the class changes: the
    // street network reads as one area and ground tile seams draw nothing;
    // elsewhere every feature (and drawable) has its outline.
    vec4 nq = texelFetch(u_normal, q[i], 0);  // one fetch for the normal and the tag
    if (s > 3.5 || nq.w > 3.5) {
      if (abs(s - nq.w) > 0.5) edge = 1.0;
    } else if (texelFetch(u_feature, q[i], 0).xy != f) {
      edge = 1.0;
    }
    if (geo && r > 0.0 && 1.0 - dot(n, nq.xyz) > u_normal_threshold) edge = 1.0;
  }
  // Second differences: zero on planes seen head-on, large at depth steps.
  float lap = max(abs(dq[0] + dq[1] - 2.0 * d), abs(dq[2] + dq[3] - 2.0 * d));
  if (lap > u_depth_threshold * nearest) edge = 1.0;

  float fade = 1.0 - smoothstep(u_fade_start, u_fade_end, nearest);
  o_edge = vec4(edge * fade, 0.0, 0.0, 1.0);
}
