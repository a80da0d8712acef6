// Cap triangulation: CGAL 5.5 constrained Delaunay triangulation of a polygon
// with holes, inside faces found by nesting level (flood fill from the
// infinite face, crossing a constraint raises the level; odd = inside), as in
// the CGAL 2D triangulation manual's "polygon with holes" example; the same
// with cut segments as constraints for draping ground features on the
// terrain's triangles. Kept in its own TU: CGAL is heavy to compile.
#include <CGAL/Constrained_Delaunay_triangulation_2.h>
#include <CGAL/Exact_predicates_exact_constructions_kernel.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Spatial_sort_traits_adapter_2.h>
#include <CGAL/property_map.h>
#include <CGAL/spatial_sort.h>
#include <CGAL/Triangulation_face_base_with_info_2.h>
#include <CGAL/Triangulation_vertex_base_with_info_2.h>

#include <algorithm>
#include <array>
#include <deque>

#include "merian/pipeline.h"

namespace merian {
namespace {

struct VInfo {
  uint32_t id = UINT32_MAX;  // UINT32_MAX: a vertex CGAL added (constraints crossed)
};
struct FInfo {
  int nesting = -1;
  bool inside() const { return nesting % 2 == 1; }
};

using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using Vb = CGAL::Triangulation_vertex_base_with_info_2<VInfo, K>;
using Fbi = CGAL::Triangulation_face_base_with_info_2<FInfo, K>;
using Fb = CGAL::Constrained_triangulation_face_base_2<K, Fbi>;
using Tds = CGAL::Triangulation_data_structure_2<Vb, Fb>;
using CDT = CGAL::Constrained_Delaunay_triangulation_2<K, Tds, CGAL::Exact_predicates_tag>;

void mark_domains(CDT& cdt) {
  for (auto f = cdt.all_faces_begin(); f != cdt.all_faces_end(); ++f) f->info().nesting = -1;
  std::deque<std::pair<CDT::Face_handle, int>> border{{cdt.infinite_face(), 0}};
  while (!border.empty()) {
    auto [start, level] = border.front();
    border.pop_front();
    if (start->info().nesting != -1) continue;
    std::deque<CDT::Face_handle> queue{start};
    while (!queue.empty()) {
      CDT::Face_handle fh = queue.front();
      queue.pop_front();
      if (fh->info().nesting != -1) continue;
      fh->info().nesting = level;
      for (int i = 0; i < 3; ++i) {
        CDT::Face_handle n = fh->neighbor(i);
        if (n->info().nesting != -1) continue;
        if (cdt.is_constrained({fh, i})) border.emplace_back(n, level + 1);
        else queue.push_back(n);
      }
    }
  }
}

}  // namespace

// Above this many vertices the points go in spatially sorted first (CGAL's
// spatial_sort, as its range insert does): inserted one by one along the
// ring, a 100,000-vertex near-circle took 260 s of edge flips. Below, the
// ring order is kept, so the triangles of every ordinary footprint (whose
// cocircular corners make the Delaunay choice depend on that order) stay
// as they were.
constexpr std::size_t kSortedInsertVertices = 1000;

bool triangulate_polygon(const Polygon& poly, std::vector<uint32_t>& out) {
  CDT cdt;
  uint32_t next = 0;
  bool clean = true;
  std::vector<const Ring*> rings{&poly.outer};
  for (const auto& h : poly.holes) rings.push_back(&h);
  std::size_t total = 0;
  for (const Ring* r : rings) total += r->size() >= 3 ? r->size() : 0;
  if (total > kSortedInsertVertices) {
    std::vector<K::Point_2> pts;
    for (const Ring* r : rings)
      if (r->size() >= 3)
        for (const auto& p : *r) pts.emplace_back(p.x, p.y);
    std::vector<std::size_t> order(pts.size());
    for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
    using Pmap = CGAL::Pointer_property_map<K::Point_2>::type;
    CGAL::spatial_sort(order.begin(), order.end(),
                       CGAL::Spatial_sort_traits_adapter_2<K, Pmap>(CGAL::make_property_map(pts)));
    std::vector<CDT::Vertex_handle> handle(pts.size());
    CDT::Face_handle hint;
    for (std::size_t i : order) {
      CDT::Vertex_handle v = cdt.insert(pts[i], hint);
      hint = v->face();
      const uint32_t id = static_cast<uint32_t>(i);
      if (v->info().id == UINT32_MAX) v->info().id = id;
      else v->info().id = std::min(v->info().id, id), clean = false;  // the same point twice: its first id, as below
      handle[i] = v;
    }
    std::size_t base = 0;
    for (const Ring* r : rings) {
      if (r->size() < 3) continue;
      for (std::size_t i = 0; i < r->size(); ++i) {
        CDT::Vertex_handle a = handle[base + i], b = handle[base + (i + 1) % r->size()];
        if (a != b) cdt.insert_constraint(a, b);
      }
      base += r->size();
    }
  } else {
    for (const Ring* r : rings) {
      if (r->size() < 3) continue;
      CDT::Vertex_handle first, prev;
      for (std::size_t i = 0; i < r->size(); ++i) {
        CDT::Vertex_handle v = cdt.insert(K::Point_2((*r)[i].x, (*r)[i].y));
        if (v->info().id == UINT32_MAX) v->info().id = next;
        else clean = false;  // the same point twice (touching rings)
        ++next;
        if (i == 0) first = v;
        else if (prev != v) cdt.insert_constraint(prev, v);
        prev = v;
      }
      if (prev != first) cdt.insert_constraint(prev, first);
    }
  }
  for (auto v = cdt.finite_vertices_begin(); v != cdt.finite_vertices_end(); ++v)
    if (v->info().id == UINT32_MAX) return false;  // constraints intersected
  mark_domains(cdt);
  for (auto f = cdt.finite_faces_begin(); f != cdt.finite_faces_end(); ++f) {
    if (!f->info().inside()) continue;
    for (int k = 0; k < 3; ++k) out.push_back(f->vertex(k)->info().id);
  }
  return clean;
}

}  // namespace merian

namespace merian {
namespace {

// Even-odd point in polygon over the outer ring and the holes.
bool inside_polygon(const Polygon& poly, double x, double y) {
  bool in = false;
  auto ring = [&](const Ring& r) {
    for (std::size_t i = 0, j = r.size() - 1; i < r.size(); j = i++)
      if ((r[i].y > y) != (r[j].y > y) && x < (r[j].x - r[i].x) * (y - r[i].y) / (r[j].y - r[i].y) + r[i].x) in = !in;
  };
  if (poly.outer.size() >= 3) ring(poly.outer);
  for (const auto& h : poly.holes)
    if (h.size() >= 3) ring(h);
  return in;
}

// Cuts cross the rings and run through the rings' vertices and along their
// edges (a street edge on a grid line): exact constructions, so that a
// crossing lies exactly on both segments (with inexact ones a crossing next
// to a vertex can leave a triangle across a cut).
using EK = CGAL::Exact_predicates_exact_constructions_kernel;
using EVb = CGAL::Triangulation_vertex_base_with_info_2<VInfo, EK>;
using EFb = CGAL::Constrained_triangulation_face_base_2<EK, CGAL::Triangulation_face_base_2<EK>>;
using ETds = CGAL::Triangulation_data_structure_2<EVb, EFb>;
using ECDT = CGAL::Constrained_Delaunay_triangulation_2<EK, ETds, CGAL::Exact_intersections_tag>;

}  // namespace

// The polygon's rings and the cuts are all constraints, so no triangle crosses
// a cut; CGAL's Exact_predicates_tag inserts the crossing points of
// intersecting constraints. The cuts break the nesting flood fill, so a face
// is inside when its centroid is (a face never crosses a ring edge).
bool triangulate_polygon_cut(const Polygon& poly, const std::vector<std::array<Vec2, 2>>& cuts, std::vector<Vec2>& points,
                             std::vector<uint32_t>& triangles) {
  points.clear();
  triangles.clear();
  ECDT cdt;
  std::vector<const Ring*> rings{&poly.outer};
  for (const auto& h : poly.holes) rings.push_back(&h);
  for (const Ring* r : rings) {
    if (r->size() < 3) continue;
    ECDT::Vertex_handle first, prev;
    for (std::size_t i = 0; i < r->size(); ++i) {
      ECDT::Vertex_handle v = cdt.insert(EK::Point_2((*r)[i].x, (*r)[i].y));
      if (i == 0) first = v;
      else if (prev != v) cdt.insert_constraint(prev, v);
      prev = v;
    }
    if (prev != first) cdt.insert_constraint(prev, first);
  }
  if (cdt.number_of_vertices() < 3) return false;
  for (const auto& c : cuts) {
    const EK::Point_2 a(c[0].x, c[0].y), b(c[1].x, c[1].y);
    if (a != b) cdt.insert_constraint(a, b);
  }
  uint32_t next = 0;
  for (auto f = cdt.finite_faces_begin(); f != cdt.finite_faces_end(); ++f) {
    const EK::Point_2 c = CGAL::centroid(f->vertex(0)->point(), f->vertex(1)->point(), f->vertex(2)->point());
    if (!inside_polygon(poly, CGAL::to_double(c.x()), CGAL::to_double(c.y()))) continue;
    for (int k = 0; k < 3; ++k) {
      auto v = f->vertex(k);
      if (v->info().id == UINT32_MAX) {
        v->info().id = next++;
        points.push_back({CGAL::to_double(v->point().x()), CGAL::to_double(v->point().y())});
      }
      triangles.push_back(v->info().id);
    }
  }
  return !triangles.empty();
}

}  // namespace merian
