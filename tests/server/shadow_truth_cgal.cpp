// CGAL AABB tree ray casting for tests/server/shadow_truth.h.
#include "shadow_truth.h"

#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/AABB_triangle_primitive.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>

namespace merian::render::test {

using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using Tri = K::Triangle_3;
using Iter = std::vector<Tri>::const_iterator;
using Primitive = CGAL::AABB_triangle_primitive<K, Iter>;
using Tree = CGAL::AABB_tree<CGAL::AABB_traits<K, Primitive>>;

struct ShadowTruth::Impl {
  std::vector<Tri> tris;
  Tree tree;
};

ShadowTruth::ShadowTruth(const std::vector<float>& t) : impl_(std::make_unique<Impl>()) {
  for (size_t i = 0; i + 8 < t.size(); i += 9)
    impl_->tris.emplace_back(K::Point_3(t[i], t[i + 1], t[i + 2]), K::Point_3(t[i + 3], t[i + 4], t[i + 5]),
                             K::Point_3(t[i + 6], t[i + 7], t[i + 8]));
  impl_->tree.insert(impl_->tris.begin(), impl_->tris.end());
  impl_->tree.accelerate_distance_queries();
}

ShadowTruth::~ShadowTruth() = default;

std::vector<uint8_t> ShadowTruth::mask(const glm::dmat4& view, const glm::dmat4& projection, int w, int h,
                                       const glm::dvec3& to_sun, std::vector<uint8_t>* hit_ground) const {
  const glm::dmat4 inv = glm::inverse(projection * view);
  const glm::dvec3 eye = glm::dvec3(glm::inverse(view)[3]);
  const glm::dvec3 sun = glm::normalize(to_sun);
  std::vector<uint8_t> out(size_t(w) * size_t(h), 0);
  if (hit_ground) hit_ground->assign(out.size(), 0);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      // pixel centre on the near plane, rows top-down (the projection may have no far plane)
      const glm::dvec4 ndc((x + 0.5) / w * 2 - 1, 1 - (y + 0.5) / h * 2, -1, 1);
      glm::dvec4 near = inv * ndc;
      const glm::dvec3 dir = glm::normalize(glm::dvec3(near) / near.w - eye);
      double best = 1e300;
      glm::dvec3 normal(0, 0, 1);
      bool ground = false;
      if (dir.z < 0 && eye.z > 0) best = -eye.z / dir.z, ground = true;
      const K::Ray_3 ray(K::Point_3(eye.x, eye.y, eye.z), K::Vector_3(dir.x, dir.y, dir.z));
      std::vector<Tree::Intersection_and_primitive_id<K::Ray_3>::Type> hits;
      impl_->tree.all_intersections(ray, std::back_inserter(hits));
      for (const auto& hit : hits) {
        const K::Point_3* p = boost::get<K::Point_3>(&hit.first);
        if (!p) continue;
        const double d = std::sqrt(CGAL::to_double(CGAL::squared_distance(ray.source(), *p)));
        if (d < best) {
          best = d;
          ground = false;
          const auto n = CGAL::normal(hit.second->vertex(0), hit.second->vertex(1), hit.second->vertex(2));
          normal = glm::normalize(glm::dvec3(n.x(), n.y(), n.z()));
        }
      }
      if (best > 1e299) continue;  // sky
      if (hit_ground) (*hit_ground)[size_t(y) * size_t(w) + size_t(x)] = ground;
      // faces away from the sun: in its own shadow (a face parallel to the light is
      // neither: its ray to the sun decides, as the shaders treat it as lit)
      if (glm::dot(normal, sun) < -1e-9 && !ground) {
        out[size_t(y) * size_t(w) + size_t(x)] = 1;
        continue;
      }
      if (sun.z <= 0 && ground) {
        out[size_t(y) * size_t(w) + size_t(x)] = 1;
        continue;
      }
      const glm::dvec3 p = eye + dir * best + normal * 1e-3;
      const K::Ray_3 shadow(K::Point_3(p.x, p.y, p.z), K::Vector_3(sun.x, sun.y, sun.z));
      if (impl_->tree.do_intersect(shadow)) out[size_t(y) * size_t(w) + size_t(x)] = 1;
    }
  return out;
}

}  // namespace merian::render::test
