#version 300 es
// Ground: where no building was drawn, the ground (the ellipsoid, common_ground.glsl)
// or the sky; ground features (surface tag >= 3,
// docs/rendering.md "Ground features") are the ground in their class colour. The ground carries the shadows:
// the stencil shadow-volume mask and the ground shadows (hard, soft, hatched), a
// tint of the shadow colour, never black. Writes the colour to `lit` and the
// ground's distance along the view ray to gb_depth, which the fog pass reads (the
// sky keeps 0: no fog, its gradient already ends in the fog colour).
precision highp float;
precision highp int;
precision highp sampler2D;

uniform sampler2D u_color;
uniform sampler2D u_normal;        // w: 1 + surface tag (gbuffer.frag)
uniform sampler2D u_shadow;        // 1 inside a shadow volume
uniform sampler2D u_ground_shadow; // r coverage, g caster height (m)

uniform mat4 u_view;
uniform mat4 u_inv_projection;
uniform mat4 u_projection;
uniform vec3 u_eye;              // root frame
uniform vec2 u_viewport;
uniform vec3 u_light_dir;        // towards the light, root frame

uniform vec3 u_fog_color;
uniform vec3 u_sky_color;
uniform vec3 u_ground_color;

uniform float u_shadow_volumes;    // 0 off, 1 on
uniform int u_ground_mode;         // 0 none, 1 hard, 2 soft, 3 hatched
uniform float u_shadow_intensity;  // 0..1
uniform vec3 u_shadow_color;
uniform float u_softness;          // penumbra radius across the light per metre of caster height
uniform float u_hatch_spacing;     // metres on the ground
uniform float u_hatch_angle;       // degrees from east

#include "common_ground.glsl"

layout(location = 0) out vec4 o_lit;
layout(location = 1) out float o_depth;

// Soft ground shadows' taps (constants, so both GL implementations take the same
// ones): 8 texels on a ring of 6 px that find the nearest caster's height, and 16
// points of a golden-angle spiral over the unit disc, sqrt((i + 0.5) / 16) ×
// (cos, sin)(i × 2.3999632).
const ivec2 RING[8] = ivec2[8](ivec2(6, 0), ivec2(4, 4), ivec2(0, 6), ivec2(-4, 4),
                               ivec2(-6, 0), ivec2(-4, -4), ivec2(0, -6), ivec2(4, -4));
const vec2 SPIRAL[16] = vec2[16](
  vec2(0.1767767, 0.0), vec2(-0.2257722, 0.2068259), vec2(0.0345580, -0.3937712), vec2(0.2845714, 0.3711726),
  vec2(-0.5222232, -0.0923737), vec2(0.4946953, -0.3146848), vec2(-0.1654653, 0.6155252), vec2(-0.3155620, -0.6075941),
  vec2(0.6846423, 0.2500297), vec2(-0.7122559, 0.2940094), vec2(0.3433542, -0.7337287), vec2(0.2537305, 0.8089319),
  vec2(-0.7647468, -0.4431843), vec2(0.8971336, -0.1972341), vec2(-0.5475056, 0.7787732), vec2(-0.1264883, -0.9760895));

// Window coordinates (pixels) of a point of the ground plane z = 0.
vec2 groundToScreen(vec2 g) {
  vec4 c = u_projection * (u_view * vec4(g, 0.0, 1.0));
  return (c.xy / max(c.w, 1e-6) * 0.5 + 0.5) * u_viewport;
}

// Shadow amount (0..1) of the ground at pixel p, ground point g (root frame):
// the shadow-volume mask `volume` with the style's ground shadows — hard and
// soft add to it, hatching draws both hatched.
float groundShadow(ivec2 p, vec2 g, float volume) {
  vec2 cov = texelFetch(u_ground_shadow, p, 0).rg;
  if (u_ground_mode == 1) return max(volume, step(0.5, cov.r));
  if (u_ground_mode == 3) {
    if (cov.r < 0.5 && volume < 0.5) return 0.0;
    // Lines fixed to the ground (world space), a third of the spacing wide. Where
    // they would come closer than 4 pixels on screen, every other line fades
    // out, level by level (the spacing doubles, as in tonal art maps, Praun et
    // al. 2001), so the hatching neither shimmers nor turns grey far away.
    float a = radians(u_hatch_angle);
    vec2 across = vec2(-sin(a), cos(a));
    float spacing = max(u_hatch_spacing, 1e-3);
    float px = length(groundToScreen(g + across * spacing) - groundToScreen(g));  // pixels per spacing
    float level = log2(max(4.0 / max(px, 1e-6), 1.0));
    float k = floor(level), f = level - k;
    float s = dot(g, across) / spacing;
    float fine = fract(s / exp2(k)) < 0.34 ? 1.0 : 0.0;
    float coarse = fract(s / exp2(k + 1.0)) < 0.34 ? 1.0 : 0.0;
    return 0.25 + 0.75 * mix(fine, coarse, f);
  }
  if (u_ground_mode == 2) {
    // Penumbra of a disc light (after PCSS, Fernando 2005): the hard coverage
    // averaged over the light's footprint on the ground around g — an ellipse of
    // radius softness × h across the light and softness × h / sin(elevation)
    // along it, where h is the height of the caster point (so the penumbra grows
    // with the distance from the caster: zero at a wall's foot). It equals the
    // visible fraction of a sun disc of angular radius softness × sin(elevation)
    // (tests/server/render_shadow.test.cpp "SoftPenumbra").
    float h = cov.g;
    for (int i = 0; i < 8; ++i) h = max(h, texelFetch(u_ground_shadow, p + RING[i], 0).g);
    // No caster point near: every tap would land on g itself, so the average is
    // the coverage at p (most ground pixels: the 16 taps only where a shadow is near).
    if (h <= 0.0) return max(volume, step(0.5, cov.r));
    vec3 l = normalize(u_light_dir);
    float flat_len = length(l.xy);
    vec2 along = flat_len > 1e-4 ? l.xy / flat_len : vec2(1.0, 0.0);
    vec2 across = vec2(-along.y, along.x);
    float r = u_softness * h;
    float stretch = 1.0 / max(l.z, 0.05);
    // The taps lie on the plane z = 0, where clip coordinates are affine in the
    // ground point: clip(g + a x + b y) = clip(g) + x clip_a + y clip_b.
    mat4 m = u_projection * u_view;
    vec4 cg = m * vec4(g, 0.0, 1.0);
    vec4 ca = (m[0] * along.x + m[1] * along.y) * (r * stretch);
    vec4 cb = (m[0] * across.x + m[1] * across.y) * r;
    float sum = 0.0;
    for (int i = 0; i < 16; ++i) {
      vec4 c = cg + ca * SPIRAL[i].x + cb * SPIRAL[i].y;
      ivec2 s = ivec2(floor((c.xy / max(c.w, 1e-6) * 0.5 + 0.5) * u_viewport));
      bool inside = c.w > 0.0 && all(greaterThanEqual(s, ivec2(0))) && all(lessThan(s, ivec2(u_viewport)));
      sum += inside ? step(0.5, texelFetch(u_ground_shadow, s, 0).r) : 0.0;
    }
    return max(volume, sum / 16.0);
  }
  return volume;
}

void main() {
  ivec2 p = ivec2(gl_FragCoord.xy);
  vec4 base = texelFetch(u_color, p, 0);
  bool feature = texelFetch(u_normal, p, 0).w > 3.5;  // a ground feature: the ground, in its colour
  if (base.a >= 0.5 && !feature) discard;  // a building: the tones pass's
  vec3 ground = feature ? base.rgb : u_ground_color;
  float volume = u_shadow_volumes * step(0.5, texelFetch(u_shadow, p, 0).r);
  vec2 ndc = gl_FragCoord.xy / u_viewport * 2.0 - 1.0;
  vec4 v = u_inv_projection * vec4(ndc, -1.0, 1.0);  // on the near plane (no far plane: docs/rendering.md)
  vec3 dirView = normalize(v.xyz / v.w);
  vec3 dir = transpose(mat3(u_view)) * dirView;  // view → root frame (rotation)
  float t = groundHit(u_eye, dir);
  if (t > 0.0) {
    vec3 g = u_eye + dir * t;
    float s = groundShadow(p, g.xy, volume);
    o_lit = vec4(mix(ground, ground * u_shadow_color, u_shadow_intensity * s), 1.0);
    o_depth = t;
  } else {
    o_lit = vec4(mix(u_fog_color, u_sky_color, clamp(dir.z * 4.0, 0.0, 1.0)), 1.0);
    o_depth = 0.0;
  }
}
