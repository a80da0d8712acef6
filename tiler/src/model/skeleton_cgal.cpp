// CGAL 5.5 interior straight skeleton (Aichholzer et al. 1995; CGAL's
// Straight_skeleton_2 package, Cacciola) → plain data (skeleton.h). Its own
// TU: CGAL is slow to compile. Contour nodes are mapped back to the input
// ring vertices by their exact coordinates, so the caller can reuse its own
// bit-identical vertices (walls and roof then weld exactly).
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_2.h>
#include <CGAL/create_straight_skeleton_2.h>

#include <map>
#include <unordered_map>

#include "skeleton.h"

namespace merian {
namespace {

using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using Poly2 = CGAL::Polygon_2<K>;

}  // namespace

bool compute_skeleton(const Polygon& local, Skeleton& out, std::string& error) {
  out = {};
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
        return false;
      }
  auto ss = CGAL::create_interior_straight_skeleton_2(outer.vertices_begin(), outer.vertices_end(), holes.begin(),
                                                      holes.end(), K());
  if (!ss) {
    error = "CGAL returned no skeleton";
    return false;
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
        return false;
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
      return false;
    }
    SkeletonFace face;
    const SkeletonNode& a = out.nodes[index[&*src]];
    const SkeletonNode& b = out.nodes[index[&*dst]];
    const int n = static_cast<int>(rings[a.ring]->size());
    if (a.ring != b.ring || (a.index + 1) % n != b.index) {
      error = "face edge is not an input edge (orientation?)";
      return false;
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
        return false;
      }
    } while (h != h0);
    face.nodes.pop_back();  // the loop came back to the start vertex
    out.faces.push_back(std::move(face));
  }
  return true;
}

}  // namespace merian
