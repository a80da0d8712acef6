#version 300 es
// Compose: 2-/3-tone shading by N·L bands (Döllner & Walther 2003), edge-map
// darkening, stylized strokes (premultiplied, weighted), linear distance fog, and a background of ground plane (z = 0 in the
// root frame) and sky.
precision highp float;
precision highp int;
precision highp sampler2D;

uniform sampler2D u_color;
uniform sampler2D u_normal;
uniform sampler2D u_depth;
uniform sampler2D u_edges;
uniform sampler2D u_strokes;     // premultiplied RGBA from the strokes pass

uniform mat4 u_view;
uniform mat4 u_inv_projection;
uniform vec3 u_eye;              // root frame
uniform vec2 u_viewport;

uniform vec3 u_light_dir;        // towards the light, root frame
uniform int u_tone_count;        // 2 or 3
uniform float u_tone_thresholds[2];
uniform vec3 u_tone_colors[3];   // dark → light, multiplied with the base colour

uniform vec3 u_edge_color;
uniform float u_edge_strength;
uniform float u_stroke_weight;   // 0 off .. 1 full

uniform vec3 u_fog_color;
uniform float u_fog_start;
uniform float u_fog_end;
uniform vec3 u_sky_color;
uniform vec3 u_ground_color;

out vec4 o_color;

float fogAmount(float dist) {
  return clamp((dist - u_fog_start) / max(u_fog_end - u_fog_start, 1e-3), 0.0, 1.0);
}

vec3 background() {
  vec2 ndc = gl_FragCoord.xy / u_viewport * 2.0 - 1.0;
  vec4 v = u_inv_projection * vec4(ndc, 1.0, 1.0);
  vec3 dirView = normalize(v.xyz / v.w);
  vec3 dir = transpose(mat3(u_view)) * dirView;  // view → root frame (rotation)
  if (dir.z < -1e-4 && u_eye.z > 0.0) {
    float t = -u_eye.z / dir.z;
    return mix(u_ground_color, u_fog_color, fogAmount(t));
  }
  return mix(u_fog_color, u_sky_color, clamp(dir.z * 4.0, 0.0, 1.0));
}

void main() {
  ivec2 p = ivec2(gl_FragCoord.xy);
  vec4 base = texelFetch(u_color, p, 0);
  float edge = texelFetch(u_edges, p, 0).r * u_edge_strength;
  vec3 color;
  if (base.a < 0.5) {
    color = background();
  } else {
    vec3 n = normalize(texelFetch(u_normal, p, 0).xyz);
    vec3 l = normalize(mat3(u_view) * u_light_dir);
    float ndl = dot(n, l);
    int band = 0;
    for (int i = 0; i < 2; ++i) {
      if (i < u_tone_count - 1 && ndl > u_tone_thresholds[i]) band = i + 1;
    }
    color = base.rgb * u_tone_colors[band];
    float dist = texelFetch(u_depth, p, 0).r;
    color = mix(color, u_fog_color, fogAmount(dist));
  }
  color = mix(color, u_edge_color, clamp(edge, 0.0, 1.0));
  vec4 stroke = texelFetch(u_strokes, p, 0) * clamp(u_stroke_weight, 0.0, 1.0);
  color = color * (1.0 - stroke.a) + stroke.rgb;
  o_color = vec4(color, 1.0);
}
