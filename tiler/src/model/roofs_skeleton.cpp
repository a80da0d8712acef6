// Straight-skeleton roofs (Aichholzer, Aurenhammer, Alberts, Gärtner 1995,
// "A novel type of skeleton for polygons"): every skeleton face belongs to
// one footprint edge and is lifted by offset distance × slope, which gives a
// hipped roof with equal slopes. Gabled ends: the node of a triangular face
// (a short end) is moved along its ridge onto the end wall, so that face
// becomes vertical and joins the wall; half-hipped: the ridge stops short and
// a small hip sits on a gable wall of `half_hip_fraction` of the roof height.
//
// CGAL 5.5 is only safe on strictly simple input (CONTRIBUTING.md "Library
// pitfalls": null for a clockwise outer ring, silently wrong for a CCW hole,
// hangs or crashes on self-intersections), so the polygon is normalised first
// and the answer verified after.
#include <algorithm>
#include <cmath>
#include <map>
#include <set>

#include "geometry2d.h"
#include "roofs_internal.h"

namespace merian::roofs {
namespace {

using namespace geo2;

constexpr double kMinEdge = 0.01;        // m: shorter edges are collapsed
constexpr double kCollinearSine = 1e-3;  // |sin| of a turn treated as straight
constexpr double kClearance = 0.01;      // m between rings

bool clean(Ring& r) { return drop_straight(r, kCollinearSine, kMinEdge); }

double distance_to_line(const Vec2& p, const Vec2& a, const Vec2& b) {
  return cross(a, b, p) / std::hypot(b.x - a.x, b.y - a.y);
}

}  // namespace

Ring simplify_ring(const Ring& r, double tol) {
  const std::size_t n = r.size();
  if (n <= 3 || tol <= 0) return r;
  // split the closed ring at its two mutually farthest-ish vertices (0 and the
  // farthest from 0), then Douglas–Peucker both halves
  std::size_t far = 0;
  double best = -1;
  for (std::size_t i = 1; i < n; ++i) {
    const double d = std::hypot(r[i].x - r[0].x, r[i].y - r[0].y);
    if (d > best) best = d, far = i;
  }
  std::vector<char> keep(n, 0);
  keep[0] = keep[far] = 1;
  std::vector<std::pair<std::size_t, std::size_t>> stack{{0, far}, {far, n}};
  while (!stack.empty()) {
    auto [i, j] = stack.back();
    stack.pop_back();
    const Vec2& a = r[i];
    const Vec2& b = r[j % n];
    double dmax = 0;
    std::size_t k = i;
    for (std::size_t m = i + 1; m < j; ++m) {
      const double d = std::sqrt(point_segment_distance2(r[m], a, b));
      if (d > dmax) dmax = d, k = m;
    }
    if (dmax > tol) {
      keep[k] = 1;
      stack.push_back({i, k});
      stack.push_back({k, j});
    }
  }
  Ring out;
  for (std::size_t i = 0; i < n; ++i)
    if (keep[i]) out.push_back(r[i]);
  if (out.size() < 3 || std::fabs(signed_area(out)) < 0.5 * std::fabs(signed_area(r))) return r;
  return out;
}

bool skeleton_normalise(const Polygon& in, Polygon& fixed, Polygon& local, Vec2& origin, std::string& why) {
  fixed = in;
  if (!clean(fixed.outer)) return why = "outer ring degenerate", false;
  if (signed_area(fixed.outer) < 0) std::reverse(fixed.outer.begin(), fixed.outer.end());
  if (self_intersects(fixed.outer)) return why = "outer ring not simple", false;
  std::vector<Ring> holes;
  HoleSet kept(holes, mean_ring_extent(fixed.holes), kClearance);
  for (Ring h : fixed.holes) {
    if (!clean(h)) continue;  // a sliver hole: the roof covers it
    if (signed_area(h) > 0) std::reverse(h.begin(), h.end());
    if (self_intersects(h)) return why = "hole not simple", false;
    if (!inside(fixed.outer, h[0]) || rings_touch(fixed.outer, h, kClearance)) return why = "hole touches the shell", false;
    if (const Meet m = kept.clashes(h); m != Meet::no) return why = m == Meet::yes ? "holes touch" : "holes too complex to check", false;
    holes.push_back(std::move(h));
    kept.added(holes.size() - 1);
  }
  fixed.holes = std::move(holes);
  // local origin: the bounding-box centre, so CGAL works on small numbers
  double x0 = 1e300, y0 = 1e300, x1 = -1e300, y1 = -1e300;
  for (const auto& p : fixed.outer) x0 = std::min(x0, p.x), y0 = std::min(y0, p.y), x1 = std::max(x1, p.x), y1 = std::max(y1, p.y);
  origin = {std::round(0.5 * (x0 + x1)), std::round(0.5 * (y0 + y1))};
  auto shift = [&](const Ring& r) {
    Ring o;
    for (const auto& p : r) o.push_back({p.x - origin.x, p.y - origin.y});
    return o;
  };
  local.outer = shift(fixed.outer);
  local.holes.clear();
  for (const auto& h : fixed.holes) local.holes.push_back(shift(h));
  // shifting can merge vertices that were 1 ulp apart: check again
  std::set<std::pair<double, double>> seen;
  for (const Ring* r : {&local.outer})
    for (const auto& p : *r)
      if (!seen.insert({p.x, p.y}).second) return why = "duplicate vertex", false;
  for (const auto& h : local.holes)
    for (const auto& p : h)
      if (!seen.insert({p.x, p.y}).second) return why = "duplicate vertex", false;
  return true;
}

bool skeleton_verify(const Polygon& local, const Skeleton& sk, std::string& why) {
  std::vector<const Ring*> rings{&local.outer};
  for (const auto& h : local.holes) rings.push_back(&h);
  std::size_t edges = 0;
  for (const Ring* r : rings) edges += r->size();
  if (sk.faces.size() != edges) return why = "face count differs from edge count", false;
  std::set<std::pair<int, int>> seen;
  for (const auto& f : sk.faces) {
    if (!seen.insert({f.ring, f.edge}).second) return why = "two faces for one edge", false;
    if (f.nodes.size() < 3) return why = "face with fewer than 3 nodes", false;
    const Ring& r = *rings[f.ring];
    const Vec2& a = r[f.edge];
    const Vec2& b = r[(f.edge + 1) % r.size()];
    for (uint32_t ni : f.nodes) {
      if (ni >= sk.nodes.size()) return why = "bad node index", false;
      const SkeletonNode& n = sk.nodes[ni];
      const double d = distance_to_line({n.x, n.y}, a, b);
      if (std::fabs(d - n.time) > 1e-4 * (1 + n.time)) return why = "node time is not its distance from the face's edge", false;
    }
  }
  for (const auto& n : sk.nodes) {
    if (n.ring >= 0) continue;
    if (!std::isfinite(n.x) || !std::isfinite(n.y) || !(n.time > 0)) return why = "node time not positive", false;
    bool in = inside(local.outer, {n.x, n.y});
    for (const auto& h : local.holes) in = in && !inside(h, {n.x, n.y});
    if (!in) return why = "skeleton node outside the polygon", false;
  }
  return true;
}

bool skeleton_roof(const Polygon& fixed, const Vec2& origin, const Skeleton& sk_in, SkeletonRoof kind,
                   const Building& b, const RoofOptions& opt, Solid& s, std::string& why) {
  Skeleton sk = sk_in;
  std::vector<const Ring*> rings{&fixed.outer};
  for (const auto& h : fixed.holes) rings.push_back(&h);
  auto xy = [&](uint32_t i) { return Vec2{sk.nodes[i].x, sk.nodes[i].y}; };
  // faces by contour edge, and node neighbours (skeleton edges)
  std::map<std::pair<int, int>, std::size_t> face_of;
  for (std::size_t f = 0; f < sk.faces.size(); ++f) face_of[{sk.faces[f].ring, sk.faces[f].edge}] = f;
  std::vector<std::set<uint32_t>> nbr(sk.nodes.size());
  std::vector<int> faces_at(sk.nodes.size(), 0);
  for (const auto& f : sk.faces)
    for (std::size_t k = 0; k < f.nodes.size(); ++k) {
      const uint32_t u = f.nodes[k], w = f.nodes[(k + 1) % f.nodes.size()];
      nbr[u].insert(w), nbr[w].insert(u);
      ++faces_at[u];
    }
  std::vector<char> drop(sk.faces.size(), 0);
  if (kind != SkeletonRoof::hipped) {
    // gable candidates: triangular faces whose apex has exactly three
    // neighbours, shortest edges first (the ends of a long roof)
    std::vector<std::pair<double, std::size_t>> cand;
    for (std::size_t f = 0; f < sk.faces.size(); ++f) {
      const auto& F = sk.faces[f];
      if (F.nodes.size() != 3 || sk.nodes[F.nodes[2]].ring >= 0) continue;
      const Vec2 a = xy(F.nodes[0]), c = xy(F.nodes[1]);
      cand.push_back({std::hypot(c.x - a.x, c.y - a.y), f});
    }
    std::sort(cand.begin(), cand.end());
    std::vector<char> moved(sk.nodes.size(), 0);
    std::map<uint32_t, uint32_t> repl;  // a moved node → the node on the ridge that replaced it
    for (const auto& [len, f] : cand) {
      const SkeletonFace F = sk.faces[f];
      const uint32_t ia = F.nodes[0], ib = F.nodes[1], in = F.nodes[2];
      if (moved[in] || nbr[in].size() != 3 || faces_at[in] != 3) continue;
      uint32_t im = UINT32_MAX;
      for (uint32_t x : nbr[in])
        if (x != ia && x != ib) im = x;
      if (im == UINT32_MAX || sk.nodes[im].ring >= 0) continue;
      if (auto r = repl.find(im); r != repl.end()) im = r->second;  // the other end was moved along the same ridge
      // the ridge m→n extended onto the line a–b
      const Vec2 a = xy(ia), c = xy(ib), n = xy(in), m = xy(im);
      const Vec2 dir{n.x - m.x, n.y - m.y};
      const double ex = c.x - a.x, ey = c.y - a.y;
      const double den = dir.x * ey - dir.y * ex;
      if (std::fabs(den) < 1e-9) continue;
      const double s_ = ((a.x - n.x) * ey - (a.y - n.y) * ex) / den;  // n + s·dir on the line
      const Vec2 p{n.x + s_ * dir.x, n.y + s_ * dir.y};
      const double t = ((p.x - a.x) * ex + (p.y - a.y) * ey) / (ex * ex + ey * ey);
      if (s_ < 0 || t < 0.05 || t > 0.95) continue;
      const double tp = sk.nodes[in].time + s_ * (sk.nodes[in].time - sk.nodes[im].time);
      if (!(tp > 0)) continue;
      // the faces before and after the gable edge hold n right after a / right before b
      const int ring = F.ring, nr = static_cast<int>(rings[ring]->size());
      auto fp = face_of.find({ring, (F.edge + nr - 1) % nr});
      auto fn = face_of.find({ring, (F.edge + 1) % nr});
      if (fp == face_of.end() || fn == face_of.end()) continue;
      auto& prev = sk.faces[fp->second].nodes;
      auto& next = sk.faces[fn->second].nodes;
      auto ip = std::find(prev.begin(), prev.end(), in);
      auto inx = std::find(next.begin(), next.end(), in);
      if (ip == prev.end() || inx == next.end() || ip == prev.begin() || *(ip - 1) != ia) continue;
      if (*(inx + 1 == next.end() ? next.begin() : inx + 1) != ib) continue;
      const uint32_t pid = static_cast<uint32_t>(sk.nodes.size());
      if (kind == SkeletonRoof::gabled || !(opt.half_hip_fraction > 0 && opt.half_hip_fraction < 1)) {
        sk.nodes.push_back({p.x, p.y, tp, -1, -1});
        *ip = pid;
        *inx = pid;
        drop[f] = 1;
        repl[in] = pid;
      } else {
        const double h = opt.half_hip_fraction;
        const double lm = std::hypot(m.x - p.x, m.y - p.y), back = (1 - h) * tp;
        if (back >= lm) continue;
        const double lam = back / lm;
        const Vec2 np{p.x + lam * (m.x - p.x), p.y + lam * (m.y - p.y)};
        const double tn = tp + lam * (sk.nodes[im].time - tp);
        const Vec2 qa{a.x + h * (p.x - a.x), a.y + h * (p.y - a.y)}, qb{c.x + h * (p.x - c.x), c.y + h * (p.y - c.y)};
        const uint32_t iqa = pid, iqb = pid + 1, inn = pid + 2;
        sk.nodes.push_back({qa.x, qa.y, h * tp, -1, -1});
        sk.nodes.push_back({qb.x, qb.y, h * tp, -1, -1});
        sk.nodes.push_back({np.x, np.y, tn, -1, -1});
        *ip = iqa;
        prev.insert(ip + 1, inn);
        *inx = inn;
        next.insert(inx + 1, iqb);
        sk.faces[f].nodes = {iqa, iqb, inn};
        sk.faces[f].ring = -1;  // its first edge is no longer the contour edge
        repl[in] = inn;
      }
      moved[in] = 1;
    }
  }
  double run = 0;
  for (const auto& n : sk.nodes) run = std::max(run, n.time);
  if (!(run > 0)) return why = "flat skeleton", false;
  const Levels l = roof_levels(b, run, opt);
  const double slope = (l.top - l.eaves) / run;
  auto point = [&](uint32_t i) {
    const SkeletonNode& n = sk.nodes[i];
    if (n.ring >= 0) {
      const Vec2& v = (*rings[n.ring])[n.index];  // the caller's exact vertex
      return Vec3{v.x, v.y, l.eaves};
    }
    return Vec3{n.x + origin.x, n.y + origin.y, l.eaves + n.time * slope};
  };
  s.footprint = fixed;
  s.bottom = l.bottom;
  s.roof.clear();
  for (std::size_t f = 0; f < sk.faces.size(); ++f) {
    if (drop[f]) continue;
    RoofFace rf;
    for (uint32_t i : sk.faces[f].nodes) rf.outer.push_back(point(i));
    s.roof.push_back(std::move(rf));
  }
  return true;
}

}  // namespace merian::roofs
