// CGAL 5.5 interior straight skeleton (Aichholzer et al. 1995; CGAL's
// Straight_skeleton_2 package, Cacciola) → plain data (skeleton.h). Its own
// TU: CGAL is slow to compile. Contour nodes are mapped back to the input
// ring vertices by their exact coordinates, so the caller can reuse its own
// bit-identical vertices (walls and roof then weld exactly).
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_2.h>
#include <CGAL/create_straight_skeleton_2.h>

#include <map>
#include <stdexcept>
#include <unordered_map>

#include "skeleton.h"

namespace merian {
namespace {

using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using Poly2 = CGAL::Polygon_2<K>;
using Ss = CGAL::Straight_skeleton_2<K>;

// Counts the events CGAL creates and processes; past the bound it throws,
// which CGAL's construct_skeleton catches (it then returns null). The count
// depends on the polygon only, so the bound gives the same answer on a busy
// machine as on an idle one (the wall clock of skeleton_pool.h is only the
// last guard against a hang).
struct Work {
  long events = 0;
  bool over = false;
};
struct CountingVisitor : CGAL::Dummy_straight_skeleton_builder_2_visitor<Ss> {
  Work* work = nullptr;
  void tick() const {
    if (++work->events > kSkeletonMaxEvents) {
      work->over = true;
      throw std::runtime_error("skeleton event bound");
    }
  }
  void on_edge_event_created(const Vertex_const_handle&, const Vertex_const_handle&) const { tick(); }
  void on_split_event_created(const Vertex_const_handle&) const { tick(); }
  void on_pseudo_split_event_created(const Vertex_const_handle&, const Vertex_const_handle&) const { tick(); }
  void on_vertex_processed(const Vertex_const_handle&) const { tick(); }
};

}  // namespace

SkeletonWork skeleton_work(const Polygon& local) {
  SkeletonWork w;
  auto ring = [&](const Ring& r, bool hole) {
    const std::size_t n = r.size();
    w.vertices += n;
    for (std::size_t i = 0; i < n; ++i) {
      const Vec2 &a = r[(i + n - 1) % n], &b = r[i], &c = r[(i + 1) % n];
      const double turn = (b.x - a.x) * (c.y - b.y) - (b.y - a.y) * (c.x - b.x);
      // reflex: a right turn on the CCW outer, a left turn on a CW hole
      if (hole ? turn > 0 : turn < 0) ++w.reflex;
    }
  };
  ring(local.outer, false);
  for (const auto& h : local.holes) ring(h, true);
  return w;
}

std::string skeleton_over_bound(const SkeletonWork& w) {
  if (w.vertices > kSkeletonMaxVertices)
    return std::to_string(w.vertices) + " vertices, over the skeleton bound of " + std::to_string(kSkeletonMaxVertices);
  if (static_cast<double>(w.reflex) * static_cast<double>(w.vertices) > kSkeletonMaxSplitTests)
    return std::to_string(w.reflex) + " reflex of " + std::to_string(w.vertices) +
           " vertices, over the skeleton bound of " + std::to_string(static_cast<long>(kSkeletonMaxSplitTests)) +
           " split tests";
  return "";
}

SkeletonStatus compute_skeleton(const Polygon& local, Skeleton& out, std::string& error, long* events) {
  out = {};
  if (error = skeleton_over_bound(skeleton_work(local)); !error.empty()) return SkeletonStatus::bounded;
  std::vector<const Ring*> rings{&local.outer};
  for (const auto& h : local.holes) rings.push_back(&h);
  Poly2 outer;
  for (const auto& p : local.outer) outer.push_back(K::Point_2(p.x, p.y));
  std::vector<Poly2> holes;
  for (const auto& h : local.holes) {
    holes.emplace_back();
    for (const auto& p : h) holes.back().push_back(K::Point_2(p.x, p.y));
  }
  std::map<std::pair<double, double>, std::pair<int, int>> contour;
  for (int r = 0; r < static_cast<int>(rings.size()); ++r)
    for (int i = 0; i < static_cast<int>(rings[r]->size()); ++i)
      if (!contour.emplace(std::make_pair((*rings[r])[i].x, (*rings[r])[i].y), std::make_pair(r, i)).second) {
        error = "repeated vertex";
        return SkeletonStatus::failed;
      }
  // create_interior_straight_skeleton_2 (create_straight_skeleton_2.h) with our visitor
  Work work;
  CountingVisitor visitor;
  visitor.work = &work;
  CGAL::Straight_skeleton_builder_2<CGAL::Straight_skeleton_builder_traits_2<K>, Ss, CountingVisitor> builder(
      boost::none, {}, visitor);
  builder.enter_contour(outer.vertices_begin(), outer.vertices_end());
  for (const auto& h : holes) builder.enter_contour(h.vertices_begin(), h.vertices_end());
  auto ss = builder.construct_skeleton();
  if (events) *events = work.events;
  if (work.over) {
    error = "over the skeleton bound of " + std::to_string(kSkeletonMaxEvents) + " events";
    return SkeletonStatus::bounded;
  }
  if (!ss) {
    error = "CGAL returned no skeleton";
    return SkeletonStatus::failed;
  }
  std::unordered_map<const void*, uint32_t> index;
  for (auto v = ss->vertices_begin(); v != ss->vertices_end(); ++v) {
    SkeletonNode n;
    n.x = v->point().x();
    n.y = v->point().y();
    n.time = v->is_contour() ? 0.0 : v->time();
    if (v->is_contour()) {
      auto it = contour.find({n.x, n.y});
      if (it == contour.end()) {
        error = "contour node not on the input";
        return SkeletonStatus::failed;
      }
      n.ring = it->second.first;
      n.index = it->second.second;
    }
    index[&*v] = static_cast<uint32_t>(out.nodes.size());
    out.nodes.push_back(n);
  }
  for (auto f = ss->faces_begin(); f != ss->faces_end(); ++f) {
    auto h0 = f->halfedge();
    // the face's defining contour edge: its start is the opposite's target
    auto src = h0->opposite()->vertex(), dst = h0->vertex();
    if (!src->is_contour() || !dst->is_contour()) {
      error = "face without a contour edge";
      return SkeletonStatus::failed;
    }
    SkeletonFace face;
    const SkeletonNode& a = out.nodes[index[&*src]];
    const SkeletonNode& b = out.nodes[index[&*dst]];
    const int n = static_cast<int>(rings[a.ring]->size());
    if (a.ring != b.ring || (a.index + 1) % n != b.index) {
      error = "face edge is not an input edge (orientation?)";
      return SkeletonStatus::failed;
    }
    face.ring = a.ring;
    face.edge = a.index;
    face.nodes.push_back(index[&*src]);
    auto h = h0;
    std::size_t guard = 0;
    do {
      face.nodes.push_back(index[&*h->vertex()]);
      h = h->next();
      if (++guard > out.nodes.size() + 2) {
        error = "face boundary does not close";
        return SkeletonStatus::failed;
      }
    } while (h != h0);
    face.nodes.pop_back();  // the loop came back to the start vertex
    out.faces.push_back(std::move(face));
  }
  return SkeletonStatus::ok;
}

}  // namespace merian
