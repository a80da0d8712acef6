// Shared fragment snippet (shaders/README.md "Includes"): the ground without a
// DEM is the ellipsoid, which the tiles' frames follow (docs/tile-format.md
// "Frames"); in the root frame it is the paraboloid z = -(x² + y²) / 2R to the
// d⁴ term, R the mean Earth radius (its sag is the ellipsoid's within 0.5 %:
// 4 cm at 10 km, where a plane z = 0 would lie 7.8 m above the tiles' ground).

// Ray parameter t of the first point eye + t·dir (root frame) on the ground, or
// -1 when the ray misses it (sky) or the eye is not above it.
float groundHit(vec3 eye, vec3 dir) {
  const float R = 6371000.0;
  float a = dot(dir.xy, dir.xy) / (2.0 * R);
  float b = dir.z + dot(eye.xy, dir.xy) / R;
  float c = eye.z + dot(eye.xy, eye.xy) / (2.0 * R);  // the eye's height above the ground
  float disc = b * b - 4.0 * a * c;
  if (c <= 0.0 || b >= 0.0 || disc < 0.0) return -1.0;
  return 2.0 * c / (-b + sqrt(disc));  // the nearer root, without cancellation
}
