// Explicit façade level of detail (docs/rendering.md "Façades"): per building, from
// the screen size of one floor, 2 windows, 1 floor bands, 0 a plain wall, with a
// hysteresis band against shimmer in motion. client/src/core/facade_lod.js is the
// twin. The OSMesa runner draws single frames: no previous level, the thresholds decide.
#pragma once
#include <cstdint>
#include <vector>

#include <glm/glm.hpp>
#include <nlohmann/json.hpp>

namespace merian::render {

struct FacadeLodSettings {
  double window_px = 0, band_px = 0, hysteresis = 0;
};
// A style's facades fields over the style schema's defaults.
FacadeLodSettings facade_lod_settings(const nlohmann::json& style);

constexpr int kFacadeLodVec4 = 64;  // u_facade_lod[64]: 8 levels of 2 bits per float

// One building's level from its floor's size on screen (px); previous -1: none.
int facade_level(double px, const FacadeLodSettings& s, int previous = -1);

// Levels of a mesh's buildings (MeshData::facade_features, 7 per feature) seen from
// `eye` in the mesh frame with focal length `focal_px`, packed as u_facade_lod.
std::vector<float> facade_lod_uniform(const std::vector<float>& features, const glm::dvec3& eye, double focal_px,
                                      const FacadeLodSettings& s);

}  // namespace merian::render
