// Shared fragment snippet (shaders/README.md "Includes"): the drawable's
// cross-fade, for every pass that draws tiles.
uniform float u_fade;  // the drawable's cross-fade (docs/rendering.md "Level transitions")

// Screen-door cross-fade (Mulder et al. 1998, "Pixel masks for screen-door
// transparency"): a 4x4 Bayer threshold per pixel; u_fade >= 0 keeps the pixels
// below it, u_fade < 0 those at or above 1 + u_fade, so a tile fading in at f and
// one fading out at -(1 - f) cover complementary pixels. 1 and -1 keep all.
bool faded_out() {
  const float B[16] = float[16](0., 8., 2., 10., 12., 4., 14., 6., 3., 11., 1., 9., 15., 7., 13., 5.);
  ivec2 p = ivec2(gl_FragCoord.xy) & 3;
  float t = (B[p.y * 4 + p.x] + 0.5) / 16.0;
  return u_fade >= 0.0 ? t >= u_fade : t < 1.0 + u_fade;
}
