#version 300 es
// Compose: the lit, fogged scene (`lit`: tones, ground, shadows, fog) with the
// edge map's darkening and the stylized strokes (premultiplied, weighted) on top —
// edges stay above shadows and fog, so geometry stays readable.
precision highp float;
precision highp sampler2D;

uniform sampler2D u_lit;
uniform sampler2D u_edges;
uniform sampler2D u_strokes;     // premultiplied RGBA from the strokes pass

uniform vec3 u_edge_color;
uniform float u_edge_strength;
uniform float u_stroke_weight;   // 0 off .. 1 full

out vec4 o_color;

void main() {
  ivec2 p = ivec2(gl_FragCoord.xy);
  vec3 color = texelFetch(u_lit, p, 0).rgb;
  float edge = texelFetch(u_edges, p, 0).r * u_edge_strength;
  color = mix(color, u_edge_color, clamp(edge, 0.0, 1.0));
  vec4 stroke = texelFetch(u_strokes, p, 0) * clamp(u_stroke_weight, 0.0, 1.0);
  color = color * (1.0 - stroke.a) + stroke.rgb;
  o_color = vec4(color, 1.0);
}
