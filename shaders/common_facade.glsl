// Shared fragment snippet (shaders/README.md "Includes"): procedural NPR façades after
// Döllner & Buchholz, "Non-Photorealism in 3D Geovirtual Environments", §6.5 — a wall
// material wrapped onto the wall, windows on the estimated floors and bays, doors, an
// irregular blend between the façade colour and the material, and an explicit level
// of detail that leaves details out instead of blurring them (docs/rendering.md
// "Façades"). The parameters are derived by the readers (docs/tile-format.md
// "Façades"); the level per building is chosen on the CPU (u_facade_lod).
uniform int u_facade_style;      // 0 none, 1 sketch, 2 architectural (style facades.style)
uniform vec4 u_facade_lod[64];   // per feature 2 bits: 0 plain, 1 floor bands, 2 windows; 8 per float
uniform vec3 u_facade_material;
uniform float u_facade_blend;
uniform vec3 u_facade_window;

in vec4 v_facade;             // along the wall (m), above the base (m), bay width (m), floor height (m)
flat in vec4 v_facade_wall;   // floors, door along the wall (m, -1 none), wall length (m), seed in [0, 1)

int facade_level(uint f) {
  if (f >= 2048u) return 0;
  vec4 q = u_facade_lod[f >> 5u];
  uint k = (f >> 3u) & 3u;
  float word = k == 0u ? q.x : k == 1u ? q.y : k == 2u ? q.z : q.w;
  return int((uint(word + 0.5) >> (2u * (f & 7u))) & 3u);
}

// Integer hash (a 3D PCG variant, Jarzynski & Olano 2020): the same bits in every GL.
uint facade_hash(uvec3 v) {
  v = v * 1664525u + 1013904223u;
  v.x += v.y * v.z; v.y += v.z * v.x; v.z += v.x * v.y;
  v ^= v >> 16u;
  v.x += v.y * v.z; v.y += v.z * v.x; v.z += v.x * v.y;
  return v.x ^ v.y ^ v.z;
}
float facade_rand(ivec2 c, uint seed) { return float(facade_hash(uvec3(uvec2(c + 32768), seed)) & 0xFFFFu) / 65535.0; }

// Value noise, bilinear with a smooth fade, seeded by the building: an irregular
// pattern that is the same on every frame and in both runners.
float facade_noise(vec2 p, uint seed) {
  vec2 i = floor(p), f = p - i;
  f = f * f * (3.0 - 2.0 * f);
  ivec2 c = ivec2(i);
  float a = facade_rand(c, seed), b = facade_rand(c + ivec2(1, 0), seed);
  float d = facade_rand(c + ivec2(0, 1), seed), e = facade_rand(c + ivec2(1, 1), seed);
  return mix(mix(a, b, f.x), mix(d, e, f.x), f.y);
}

// 1 inside the rectangle [lo, hi], by the distance to its border: `line` m wide outlines
// (sketch) or the whole inside (fill).
float facade_box(vec2 p, vec2 lo, vec2 hi) { return step(lo.x, p.x) * step(p.x, hi.x) * step(lo.y, p.y) * step(p.y, hi.y); }
float facade_outline(vec2 p, vec2 lo, vec2 hi, float line) {
  return facade_box(p, lo, hi) * (1.0 - facade_box(p, lo + line, hi - line));
}

// The wall's colour: `base` (the façade colour) with the façade of feature f drawn on it;
// mpp = metres per pixel at the fragment, for lines of at least a pixel.
vec3 facade_colour(vec3 base, uint f, float mpp) {
  float floors = v_facade_wall.x;
  if (u_facade_style == 0 || floors < 0.5) return base;
  int level = facade_level(f);
  vec2 p = v_facade.xy;
  float bay = v_facade.z, fh = v_facade.w, door = v_facade_wall.y, len = v_facade_wall.z;
  uint seed = uint(v_facade_wall.w * 65536.0);
  bool sketch = u_facade_style == 1;
  // each octave fades to its mean where its cells shrink below a few pixels, so a far
  // wall takes an even blend instead of aliased (shimmering) noise
  float d1 = 1.0 - smoothstep(0.25, 0.6, mpp), d2 = 1.0 - smoothstep(0.08, 0.2, mpp);
  float n = 0.5 + 0.65 * d1 * (facade_noise(p / 2.7, seed) - 0.5) + 0.35 * d2 * (facade_noise(p / 0.9, seed + 7u) - 0.5);
  float blend = u_facade_blend * smoothstep(0.25, 0.75, n);
  vec3 wall;
  if (sketch) {
    // an irregular wash: the façade colour thinned towards the paper
    wall = mix(base, vec3(1.0), 0.45 * blend);
  } else {
    // the material, wrapped on the wall: courses 0.6 m high, stones 1.2 m long, every
    // other course set off by half (joints only where the windows are drawn: level 2)
    vec3 material = u_facade_material;
    if (level >= 2) {
      float course = floor(p.y / 0.6);
      float sx = p.x / 1.2 + 0.5 * mod(course, 2.0);
      float jw = max(0.03, 0.7 * mpp);
      float joint = max(step(p.y - course * 0.6, jw), step((sx - floor(sx)) * 1.2, jw));
      material *= 1.0 - 0.12 * joint;
    }
    wall = mix(base, material, blend);
  }
  if (level == 0) return wall;
  float k = floor(p.y / fh);
  if (k >= floors) return wall;  // above the eaves: a gable
  float y = p.y - k * fh;
  float line = max(0.07, 1.2 * mpp);
  vec3 ink = u_facade_window;
  if (level == 1) {
    // floor bands: the windows of a floor merged into one band, inset from the wall's ends
    float band = facade_box(vec2(p.x, y), vec2(0.5, 0.34 * fh), vec2(len - 0.5, 0.74 * fh));
    if (sketch) band = max(step(abs(y - 0.34 * fh), 0.5 * line), step(abs(y - 0.74 * fh), 0.5 * line)) * step(0.5, p.x) * step(p.x, len - 0.5);
    return mix(wall, ink, band * (sketch ? 0.85 : 0.55));
  }
  // windows: one per bay and floor, centred; the door takes its bay's ground-floor window
  float i = floor(p.x / bay);
  float x = p.x - i * bay;
  bool has_door = door >= 0.0 && k == 0.0;
  bool door_bay = has_door && floor(door / bay) == i;
  vec3 c = wall;
  uint cell = facade_hash(uvec3(uint(i), uint(k), seed));
  // a hand's unevenness: corners moved by up to 4 cm, per window (sketch)
  vec2 jit = sketch ? (vec2(float(cell & 255u), float((cell >> 8u) & 255u)) / 255.0 - 0.5) * 0.08 : vec2(0.0);
  float ww = min(0.46 * bay, 1.5);
  vec2 lo = vec2(0.5 * (bay - ww), 0.32 * fh) + jit, hi = vec2(0.5 * (bay + ww), 0.78 * fh) - jit.yx;
  if (!door_bay) {
    if (sketch) {
      c = mix(c, ink, 0.9 * facade_outline(vec2(x, y), lo, hi, line));
    } else {
      float inside = facade_box(vec2(x, y), lo, hi);
      float frame = facade_outline(vec2(x, y), lo, hi, max(0.08, mpp));
      // glass: the window colour, a little lighter or darker per window (reflections)
      vec3 glass = ink * (0.85 + 0.3 * float((cell >> 16u) & 255u) / 255.0);
      c = mix(c, glass, inside);
      c = mix(c, mix(wall, vec3(1.0), 0.55), frame);
      // the sill
      c = mix(c, wall * 0.8, facade_box(vec2(x, y), vec2(lo.x - 0.08, lo.y - 0.1), vec2(hi.x + 0.08, lo.y - 0.02)));
    }
  }
  if (has_door) {
    vec2 dlo = vec2(door - 0.6, 0.0), dhi = vec2(door + 0.6, min(2.2, 0.8 * fh));
    float d = sketch ? facade_outline(p, dlo, dhi + vec2(0.0, line), line) : facade_box(p, dlo, dhi);
    c = mix(c, sketch ? ink : ink * 0.7, d);
  }
  return c;
}
