#version 300 es
// Stylized strokes, fragment stage: the stroke atlas (shaders/strokes/README.md)
// mapped as start | middle repeated by length | end, distorted across by a
// seeded wobble, output premultiplied into the `strokes` target.
precision highp float;
precision highp int;
precision highp sampler2D;

uniform sampler2D u_atlas;
uniform vec3 u_color;
uniform float u_brightness;
uniform float u_alpha;
uniform float u_wobble;    // px

in vec2 v_uv;
flat in vec4 v_stroke;     // length px, atlas row, middle only, alpha
flat in vec2 v_shape;      // half-width px, wobble phase

#include "common_screen_door.glsl"

out vec4 o_stroke;

const float ROW = 32.0;          // texels across a stroke type
const float START = 64.0, MIDDLE = 128.0, END = 64.0;

float noise1(float x) {
  float i = floor(x), f = x - i;
  uint a = uint(int(i) & 1023), b = uint(int(i + 1.0) & 1023);
  a = a * 747796405u + 2891336453u; a = ((a >> ((a >> 28u) + 4u)) ^ a) * 277803737u;
  b = b * 747796405u + 2891336453u; b = ((b >> ((b >> 28u) + 4u)) ^ b) * 277803737u;
  float ha = float((a >> 22u) ^ a & 0xffffu) / 65535.0, hb = float((b >> 22u) ^ b & 0xffffu) / 65535.0;
  return mix(ha, hb, f * f * (3.0 - 2.0 * f));
}

// Bilinear with texelFetch (so both runners read the same texels); y clamped
// to the row, x clamped to [lo, hi].
vec4 atlas(vec2 t, float row, float lo, float hi) {
  vec2 b = t - 0.5;
  vec2 i = floor(b), f = b - i;
  float y0 = row * ROW, y1 = y0 + ROW - 1.0;
  ivec2 p00 = ivec2(clamp(i.x, lo, hi), clamp(i.y + y0, y0, y1));
  ivec2 p11 = ivec2(clamp(i.x + 1.0, lo, hi), clamp(i.y + 1.0 + y0, y0, y1));
  vec4 a = mix(texelFetch(u_atlas, p00, 0), texelFetch(u_atlas, ivec2(p11.x, p00.y), 0), f.x);
  vec4 c = mix(texelFetch(u_atlas, ivec2(p00.x, p11.y), 0), texelFetch(u_atlas, p11, 0), f.x);
  return mix(a, c, f.y);
}

void main() {
  if (faded_out()) discard;
  float hw = v_shape.x;
  float len = v_stroke.x;
  float x = v_uv.x;
  float across = (v_uv.y - u_wobble * (noise1(x / (8.0 * hw) + v_shape.y) * 2.0 - 1.0)) / hw;
  if (abs(across) > 1.0) discard;
  float s = 2.0 * hw / ROW;   // px per texel: the row's height is the stroke's width
  float tx, lo, hi;
  if (v_stroke.z > 0.5 || len < (START + END) * s) {
    tx = START + mod(x, MIDDLE * s) / s; lo = START; hi = START + MIDDLE - 1.0;
  } else if (x < START * s) {
    tx = x / s; lo = 0.0; hi = START + MIDDLE - 1.0;
  } else if (x > len - END * s) {
    tx = START + MIDDLE + (x - (len - END * s)) / s; lo = START; hi = START + MIDDLE + END - 1.0;
  } else {
    tx = START + mod(x - START * s, MIDDLE * s) / s; lo = START; hi = START + MIDDLE - 1.0;
  }
  vec4 tex = atlas(vec2(tx, (across * 0.5 + 0.5) * ROW), v_stroke.y, lo, hi);
  float a = tex.a * u_alpha * v_stroke.w;
  vec3 rgb = clamp(u_color * u_brightness * (0.5 + tex.r), 0.0, 1.0);
  o_stroke = vec4(rgb * a, a);
}
