// CPU ground truth for shadow masks: rays from the eye through each pixel to the
// first surface (scene triangles or the ground plane z = 0), then a ray from
// there towards the sun against the same triangles (CGAL AABB tree, in its own
// TU: shadow_truth_cgal.cpp).
#pragma once
#include <memory>
#include <vector>

#include <glm/glm.hpp>

namespace merian::render::test {

class ShadowTruth {
 public:
  // triangles: root frame xyz, 9 floats per triangle
  explicit ShadowTruth(const std::vector<float>& triangles);
  ~ShadowTruth();
  // 1 = shadowed, per pixel (rows top-down); `hit_ground` (optional) marks
  // pixels whose first surface is the ground. Pixels seeing the sky are 0.
  std::vector<uint8_t> mask(const glm::dmat4& view, const glm::dmat4& projection, int width, int height,
                            const glm::dvec3& to_sun, std::vector<uint8_t>* hit_ground = nullptr) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace merian::render::test
