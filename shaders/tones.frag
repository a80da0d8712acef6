#version 300 es
// Tones: the buildings' 2-/3-tone shading by N·L bands (Döllner & Walther 2003).
// Inside a shadow volume a lit surface takes the darkest band tinted by the shadow
// colour — never black, still readable (shadows never hide geometry). Writes
// `lit` where a building was drawn; the ground pass writes the rest.
precision highp float;
precision highp int;
precision highp sampler2D;

uniform sampler2D u_color;
uniform sampler2D u_normal;
uniform sampler2D u_shadow;      // 1 inside a shadow volume

uniform mat4 u_view;
uniform vec3 u_light_dir;        // towards the light, root frame
uniform int u_tone_count;        // 2 or 3
uniform float u_tone_thresholds[2];
uniform vec3 u_tone_colors[3];   // dark → light, multiplied with the base colour

uniform float u_shadow_volumes;    // 0 off, 1 on
uniform float u_shadow_intensity;  // 0..1
uniform vec3 u_shadow_color;

out vec4 o_lit;

void main() {
  ivec2 p = ivec2(gl_FragCoord.xy);
  vec4 base = texelFetch(u_color, p, 0);
  // no building, or a ground feature (surface tag >= 3): the ground pass's
  if (base.a < 0.5 || texelFetch(u_normal, p, 0).w > 3.5) discard;
  vec3 n = normalize(texelFetch(u_normal, p, 0).xyz);
  vec3 l = normalize(mat3(u_view) * u_light_dir);
  float ndl = dot(n, l);
  int band = 0;
  for (int i = 0; i < 2; ++i) {
    if (i < u_tone_count - 1 && ndl > u_tone_thresholds[i]) band = i + 1;
  }
  vec3 color = base.rgb * u_tone_colors[band];
  float volume = u_shadow_volumes * step(0.5, texelFetch(u_shadow, p, 0).r);
  if (volume > 0.5 && ndl > 0.0) {
    // in another building's shadow: the darkest band, tinted — still readable
    vec3 shaded = base.rgb * u_tone_colors[0] * mix(vec3(1.0), u_shadow_color, u_shadow_intensity);
    color = min(color, shaded);
  }
  o_lit = vec4(color, 1.0);
}
