#version 300 es
// Shadow mask: drawn where the stencil is not 0 (inside some shadow volume),
// so overlapping volumes give the same 1 ("darken once").
precision highp float;
out vec4 o_color;
void main() { o_color = vec4(1.0, 0.0, 0.0, 1.0); }
