// Façade level of detail (facade_lod.h); client/src/core/facade_lod.js is the twin.
#include "facade_lod.h"

#include <algorithm>
#include <cmath>

#include "style.h"

namespace merian::render {

FacadeLodSettings facade_lod_settings(const nlohmann::json& style) {
  const auto& d = style_schema()["properties"]["facades"]["properties"];
  const nlohmann::json f = style.is_object() ? style.value("facades", nlohmann::json::object()) : nlohmann::json::object();
  auto get = [&](const char* k) { return f.contains(k) ? f[k].get<double>() : d[k]["default"].get<double>(); };
  return {get("window_px"), get("band_px"), get("hysteresis")};
}

int facade_level(double px, const FacadeLodSettings& s, int previous) {
  int level = 0;
  const double t[2] = {s.band_px, s.window_px};
  for (int k = 1; k <= 2; ++k) {
    const double need = previous < 0 ? t[k - 1] : previous >= k ? t[k - 1] * (1 - s.hysteresis) : t[k - 1] * (1 + s.hysteresis);
    if (px >= need) level = k;
    else break;
  }
  return level;
}

std::vector<float> facade_lod_uniform(const std::vector<float>& features, const glm::dvec3& eye, double focal_px,
                                      const FacadeLodSettings& s) {
  std::vector<float> out(4 * kFacadeLodVec4, 0.0f);
  const size_t n = std::min<size_t>(features.size() / 7, size_t(4 * kFacadeLodVec4 * 8));
  for (size_t f = 0; f < n; ++f) {
    const float* o = &features[7 * f];
    if (!(o[6] > 0)) continue;
    double d2 = 0;
    for (int c = 0; c < 3; ++c) {
      const double q = std::clamp(eye[c], double(o[c]), double(o[3 + c])) - eye[c];
      d2 += q * q;
    }
    const double px = double(o[6]) * focal_px / std::max(1.0, std::sqrt(d2));
    out[f >> 3] += float(facade_level(px, s) * std::pow(2.0, 2 * double(f & 7)));
  }
  return out;
}

}  // namespace merian::render
