// The vertex cap of a footprint after repair (footprint_cap.h).
// Visvalingam & Whyatt 1993, "Line generalisation by repeated elimination of
// points": the vertex whose triangle with its two neighbours has the least
// area goes first, then its neighbours' triangles are measured again. A heap
// with stale entries skipped makes it O(n log n).
#include "footprint_cap.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <queue>
#include <tuple>

#include "geometry2d.h"

namespace merian {

std::size_t footprint_vertices(const std::vector<Polygon>& polys) {
  std::size_t n = 0;
  for (const auto& p : polys) {
    n += p.outer.size();
    for (const auto& h : p.holes) n += h.size();
  }
  return n;
}

std::pair<std::vector<Ring>, std::vector<Ring>> simplify_to_vertex_cap(const std::vector<Polygon>& polys,
                                                                       std::size_t cap) {
  // every ring, outers first, in footprint order
  std::vector<Ring> rings;
  std::vector<bool> is_hole;
  for (const auto& p : polys) rings.push_back(p.outer), is_hole.push_back(false);
  for (const auto& p : polys)
    for (const auto& h : p.holes) rings.push_back(h), is_hole.push_back(true);
  // a ring keeps at least a triangle: when even that does not fit, the
  // rings of least area go (a stable order, so ties go by position)
  const std::size_t max_rings = std::max<std::size_t>(1, cap / 3);
  std::vector<std::size_t> order(rings.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    return std::fabs(geo2::signed_area(rings[a])) > std::fabs(geo2::signed_area(rings[b]));
  });
  std::vector<bool> kept(rings.size(), false);
  for (std::size_t k = 0; k < order.size() && k < max_rings; ++k) kept[order[k]] = true;

  // one doubly linked list per ring over a shared index
  std::vector<std::size_t> first(rings.size()), count(rings.size(), 0), prev, next, ring_of;
  std::vector<Vec2> pts;
  std::size_t total = 0;
  for (std::size_t r = 0; r < rings.size(); ++r) {
    first[r] = pts.size();
    if (!kept[r]) continue;
    const std::size_t n = rings[r].size();
    for (std::size_t i = 0; i < n; ++i) {
      pts.push_back(rings[r][i]);
      prev.push_back(first[r] + (i + n - 1) % n);
      next.push_back(first[r] + (i + 1) % n);
      ring_of.push_back(r);
    }
    count[r] = n, total += n;
  }
  std::vector<bool> gone(pts.size(), false);
  std::vector<double> area(pts.size());
  auto measure = [&](std::size_t v) {
    return std::fabs(geo2::cross(pts[prev[v]], pts[v], pts[next[v]])) / 2;
  };
  using Entry = std::tuple<double, std::size_t>;  // area, vertex (ties by vertex: deterministic)
  std::priority_queue<Entry, std::vector<Entry>, std::greater<>> heap;
  for (std::size_t v = 0; v < pts.size(); ++v) heap.emplace(area[v] = measure(v), v);
  while (total > cap && !heap.empty()) {
    const auto [a, v] = heap.top();
    heap.pop();
    if (gone[v] || a != area[v] || count[ring_of[v]] <= 3) continue;  // stale, or the ring is a triangle
    gone[v] = true, --count[ring_of[v]], --total;
    const std::size_t p = prev[v], n = next[v];
    next[p] = n, prev[n] = p;
    heap.emplace(area[p] = measure(p), p);
    heap.emplace(area[n] = measure(n), n);
  }

  std::pair<std::vector<Ring>, std::vector<Ring>> out;
  for (std::size_t r = 0; r < rings.size(); ++r) {
    if (!kept[r]) continue;
    Ring ring;
    for (std::size_t v = first[r]; v < first[r] + rings[r].size(); ++v)
      if (!gone[v]) ring.push_back(pts[v]);
    if (!ring.empty()) ring.push_back(ring.front());  // closed, as readers give rings to repair
    (is_hole[r] ? out.second : out.first).push_back(std::move(ring));
  }
  return out;
}

}  // namespace merian
