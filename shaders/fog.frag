#version 300 es
// Fog: linear distance fog over every surface of `lit`, by gb_depth (a building's
// linear view depth, the ground's distance along the view ray; 0, the sky: none).
// Drawn with premultiplied-alpha blending onto `lit`: (fog · f, f) over c gives
// mix(c, fog, f).
precision highp float;
precision highp sampler2D;

uniform sampler2D u_depth;
uniform vec3 u_fog_color;
uniform float u_fog_start;
uniform float u_fog_end;

out vec4 o_color;

void main() {
  float dist = texelFetch(u_depth, ivec2(gl_FragCoord.xy), 0).r;
  if (dist <= 0.0) discard;
  float f = clamp((dist - u_fog_start) / max(u_fog_end - u_fog_start, 1e-3), 0.0, 1.0);
  o_color = vec4(u_fog_color * f, f);
}
