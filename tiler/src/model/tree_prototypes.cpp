// The three tree prototypes (docs/tile-format.md "Trees"): closed low-poly
// solids of unit height and unit crown diameter, the trunk's foot at the
// origin, glTF frame (y up). Each is a few lathes (a profile of (y, r) rings
// turned about the y axis, n sides, aligned so that every side is a planar
// quad): few faces and clear principal edges, as the seed's vegetation
// prototypes (Döllner & Buchholz §5.3). Instances scale them by (crown,
// height, crown) and turn them by their yaw.
#include <algorithm>
#include <array>
#include <cmath>

#include "merian/pipeline.h"

namespace merian {
namespace {

constexpr double kPi = 3.14159265358979323846;

struct P3 {
  double x, y, z;
};
P3 sub(P3 a, P3 b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
P3 cross(P3 a, P3 b) { return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x}; }
double dot(P3 a, P3 b) { return a.x * b.x + a.y * b.y + a.z * b.z; }

// Appends one flat face (a fan over `poly`, planar) whose normal points along `out`.
void face(Mesh& m, std::vector<P3> poly, P3 out, Surface s) {
  P3 n = cross(sub(poly[1], poly[0]), sub(poly[2], poly[0]));
  if (dot(n, out) < 0) std::reverse(poly.begin() + 1, poly.end()), n = {-n.x, -n.y, -n.z};
  const double len = std::sqrt(dot(n, n));
  n = {n.x / len, n.y / len, n.z / len};
  const auto base = static_cast<uint32_t>(m.feature_ids.size());
  for (const P3& p : poly) {
    m.positions.insert(m.positions.end(), {float(p.x), float(p.y), float(p.z)});
    m.normals.insert(m.normals.end(), {float(n.x), float(n.y), float(n.z)});
    m.feature_ids.push_back(0);
    m.surfaces.push_back(static_cast<uint8_t>(s));
  }
  for (uint32_t k = 1; k + 1 < poly.size(); ++k) m.indices.insert(m.indices.end(), {base, base + k, base + k + 1});
}

// A closed lathe: rings (y, r) bottom to top; r = 0 at an end is an apex, else a flat cap.
void lathe(Mesh& m, const std::vector<std::array<double, 2>>& profile, int n, Surface s) {
  auto at = [&](std::size_t ring, int k) {
    const double a = 2 * kPi * (k % n) / n, r = profile[ring][1];  // k = n is k = 0, exactly (a closed seam)
    // + 0.0: an apex is at x = z = +0, never -0 (vertices weld by their bits)
    return P3{r * std::cos(a) + 0.0, profile[ring][0], r * std::sin(a) + 0.0};
  };
  for (std::size_t i = 0; i + 1 < profile.size(); ++i)
    for (int k = 0; k < n; ++k) {
      // outward: the profile's tangent (dr, dy) turned clockwise, so the
      // underside of an overhanging tier faces down and in
      const double a = 2 * kPi * (k + 0.5) / n;
      const double dr = profile[i + 1][1] - profile[i][1], dy = profile[i + 1][0] - profile[i][0];
      const P3 radial{std::cos(a) * dy, -dr, std::sin(a) * dy};
      std::vector<P3> q;
      q.push_back(at(i, k));
      q.push_back(at(i, k + 1));
      if (profile[i + 1][1] > 0) q.push_back(at(i + 1, k + 1));
      q.push_back(at(i + 1, k));
      if (profile[i][1] == 0) q.erase(q.begin());  // bottom apex: a triangle
      face(m, q, radial, s);
    }
  for (const bool top : {false, true}) {
    const std::size_t ring = top ? profile.size() - 1 : 0;
    if (profile[ring][1] == 0) continue;
    std::vector<P3> cap;
    for (int k = 0; k < n; ++k) cap.push_back(at(ring, k));
    face(m, cap, {0, top ? 1.0 : -1.0, 0}, s);
  }
}

Mesh make(TreeKind k) {
  Mesh m;
  switch (k) {
    case TreeKind::conifer:
      // trunk into the lowest tier; three tiers, each overhanging the next one up
      lathe(m, {{0, 0.05}, {0.3, 0.05}}, 6, Surface::wall);
      lathe(m, {{0.2, 0.5}, {0.5, 0.2}, {0.45, 0.36}, {0.75, 0.12}, {0.7, 0.24}, {1.0, 0}}, 7, Surface::roof);
      break;
    case TreeKind::broadleaf:
      lathe(m, {{0, 0.06}, {0.45, 0.06}}, 6, Surface::wall);
      lathe(m, {{0.32, 0}, {0.42, 0.38}, {0.62, 0.5}, {0.85, 0.4}, {1.0, 0.16}}, 8, Surface::roof);
      break;
    case TreeKind::shrub:
      lathe(m, {{0, 0.38}, {0.45, 0.5}, {0.85, 0.32}, {1.0, 0.1}}, 7, Surface::roof);
      break;
  }
  return m;
}

}  // namespace

const Mesh& tree_prototype(TreeKind k) {
  static const std::array<Mesh, kTreeKinds> protos = {make(TreeKind::conifer), make(TreeKind::broadleaf), make(TreeKind::shrub)};
  return protos[static_cast<int>(k)];
}

}  // namespace merian
