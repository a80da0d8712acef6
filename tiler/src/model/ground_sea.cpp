// The sea from OSM's coastline (docs/tile-format.md "Ground features"). A
// natural=coastline way has the land on its left and the water on its
// right (OSM wiki, Tag:natural=coastline), so a sea polygon is traversed
// clockwise along the coastline. The ways are joined end to end into
// chains. An extract clips the coastline: an open chain is extended from
// both ends straight to the nearest side of the extent, and the sea ring
// goes on from a chain's end clockwise along the extent's border to the next
// chain's start (the approach of osmcoastline, on one box). Closed chains
// are islands (counter-clockwise) cut out of the sea, or clockwise water rings.
#include <algorithm>
#include <cmath>
#include <map>

#include "../generalize/bg.h"
#include "merian/pipeline.h"

namespace merian {
namespace {

namespace bg = boost::geometry;
using bgx::Multi;
using bgx::Poly;

bool same(const Vec2& a, const Vec2& b) { return a.x == b.x && a.y == b.y; }

double signed_area(const Ring& r) {
  double a = 0;
  for (std::size_t i = 0; i < r.size(); ++i) {
    const Vec2& p = r[i];
    const Vec2& q = r[(i + 1) % r.size()];
    a += p.x * q.y - q.x * p.y;
  }
  return a / 2;
}

// Coastline ways joined by shared end points into maximal chains.
std::vector<Ring> chains_of(const std::vector<Line>& lines) {
  std::vector<Ring> open;
  for (const auto& l : lines)
    if (l.kind == "natural=coastline" && l.points.size() >= 2) open.push_back(l.points);
  bool joined = true;
  while (joined) {
    joined = false;
    for (std::size_t i = 0; i < open.size() && !joined; ++i) {
      if (same(open[i].front(), open[i].back())) continue;
      for (std::size_t j = 0; j < open.size(); ++j) {
        if (i == j || same(open[j].front(), open[j].back())) continue;
        if (same(open[i].back(), open[j].front())) {
          open[i].insert(open[i].end(), open[j].begin() + 1, open[j].end());
          open.erase(open.begin() + static_cast<std::ptrdiff_t>(j));
          joined = true;
          break;
        }
      }
    }
  }
  return open;
}

// Position along the extent's border, clockwise from the north-west corner.
struct Border {
  double x0, y0, x1, y1;
  double w() const { return x1 - x0; }
  double h() const { return y1 - y0; }
  double perimeter() const { return 2 * (w() + h()); }
  // the nearest point of the border
  Vec2 project(const Vec2& p) const {
    const double d[4] = {y1 - p.y, x1 - p.x, p.y - y0, p.x - x0};  // north, east, south, west
    const int side = static_cast<int>(std::min_element(d, d + 4) - d);
    const double x = std::clamp(p.x, x0, x1), y = std::clamp(p.y, y0, y1);
    switch (side) {
      case 0: return {x, y1};
      case 1: return {x1, y};
      case 2: return {x, y0};
      default: return {x0, y};
    }
  }
  double t(const Vec2& p) const {
    if (p.y >= y1) return p.x - x0;
    if (p.x >= x1) return w() + (y1 - p.y);
    if (p.y <= y0) return w() + h() + (x1 - p.x);
    return 2 * w() + h() + (p.y - y0);
  }
  // the corners passed going clockwise from t_a to t_b
  void walk(double ta, double tb, Ring& out) const {
    const Vec2 corners[4] = {{x1, y1}, {x1, y0}, {x0, y0}, {x0, y1}};
    const double tc[4] = {w(), w() + h(), 2 * w() + h(), perimeter()};
    const double len = std::fmod(tb - ta + perimeter(), perimeter());
    for (int lap = 0; lap < 2; ++lap)
      for (int k = 0; k < 4; ++k) {
        const double tk = tc[k] + lap * perimeter();
        const double along = tk - ta;
        if (along > 0 && along < len) out.push_back(corners[k]);
      }
  }
};

}  // namespace

std::vector<Polygon> make_sea(const std::vector<Line>& lines, const Box& extent) {
  const std::vector<Ring> chains = chains_of(lines);
  if (chains.empty() || extent.empty()) return {};
  // The rings are closed along a border 1 m outside the extent: the extent is
  // made from the lines, so the coastline touches its sides at its extreme
  // points, and a ring walking along a side it touches is not simple (Monaco's
  // gave no sea at all). The sea is clipped to the extent itself below.
  const double margin = 1.0;
  const Border border{extent.lo.x - margin, extent.lo.y - margin, extent.hi.x + margin, extent.hi.y + margin};
  Poly box;
  bgx::to_ring(Ring{{extent.lo.x, extent.lo.y}, {extent.hi.x, extent.lo.y}, {extent.hi.x, extent.hi.y}, {extent.lo.x, extent.hi.y}},
               box.outer());
  bg::correct(box);

  Multi islands, water;
  struct Open {
    Ring pts;     // the chain with its two extensions to the border
    double t_in;  // border position of its start
  };
  std::vector<Open> open;
  for (const Ring& c : chains) {
    if (same(c.front(), c.back())) {
      Ring r(c.begin(), c.end() - 1);
      if (r.size() < 3) continue;
      Poly p;
      bgx::to_ring(r, p.outer());
      bg::correct(p);
      Multi u;
      bg::union_(signed_area(r) > 0 ? islands : water, p, u);
      (signed_area(r) > 0 ? islands : water) = std::move(u);
      continue;
    }
    Open o;
    const Vec2 in = border.project(c.front()), out = border.project(c.back());
    o.pts.push_back(in);
    o.pts.insert(o.pts.end(), c.begin(), c.end());
    o.pts.push_back(out);
    o.t_in = border.t(in);
    open.push_back(std::move(o));
  }
  Multi sea;
  if (open.empty()) {
    // islands alone: the water is all around them
    if (islands.empty()) sea = water;
    else bg::union_(Multi{box}, water, sea);
  } else {
    std::vector<bool> used(open.size(), false);
    for (std::size_t first = 0; first < open.size(); ++first) {
      if (used[first]) continue;
      Ring ring;
      std::size_t cur = first;
      for (std::size_t guard = 0; guard <= open.size(); ++guard) {
        used[cur] = true;
        ring.insert(ring.end(), open[cur].pts.begin(), open[cur].pts.end());
        const double t_out = border.t(open[cur].pts.back());
        // the next chain start clockwise from here (possibly this chain's own)
        std::size_t next = cur;
        double best = 1e300;
        for (std::size_t k = 0; k < open.size(); ++k) {
          const double along = std::fmod(open[k].t_in - t_out + 2 * border.perimeter(), border.perimeter());
          if (along < best && (!used[k] || k == first)) best = along, next = k;
        }
        border.walk(t_out, open[next].t_in, ring);
        if (next == first) break;
        cur = next;
      }
      Poly p;
      bgx::to_ring(ring, p.outer());
      bg::correct(p);  // the ring is clockwise (sea on the right); Boost wants it counter-clockwise
      if (!bg::is_valid(p)) {
        // a coastline crossing itself: keep what the ring's valid parts cover
        Multi fixed;
        bg::buffer(p, fixed, bg::strategy::buffer::distance_symmetric<double>(0.0), bg::strategy::buffer::side_straight(),
                   bg::strategy::buffer::join_miter(), bg::strategy::buffer::end_flat(), bg::strategy::buffer::point_square());
        Multi u;
        bg::union_(sea, fixed, u);
        sea = std::move(u);
        continue;
      }
      Multi u;
      bg::union_(sea, p, u);
      sea = std::move(u);
    }
    Multi u;
    bg::union_(sea, water, u);
    sea = std::move(u);
  }
  Multi clipped, out;
  bg::intersection(sea, box, clipped);
  if (islands.empty()) out = std::move(clipped);
  else bg::difference(clipped, islands, out);
  return bgx::from_bg(out);
}

long cut_sea(Ground& g, const std::vector<Polygon>& sea) {
  if (g.flat() || sea.empty()) return 0;
  const Multi water = bgx::to_bg(sea);
  long lowered = 0;
  for (int j = 0; j < g.ny; ++j)
    for (int i = 0; i < g.nx; ++i) {
      float& z = g.heights[std::size_t(j) * g.nx + i];
      if (z <= 0) continue;
      if (!bg::within(bgx::Pt(g.x0 + i * g.spacing, g.y0 + j * g.spacing), water)) continue;
      z = 0;
      ++lowered;
    }
  return lowered;
}

}  // namespace merian
