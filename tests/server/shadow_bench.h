// The shadow benchmark's measurement, shared by the box scene and the Helsinki
// tiles (scripts/bench/shadows.sh): for each method — none, ground only, volumes,
// both — ms per frame (OSMesa) and the IoU of what that method shades against the
// ray-cast truth.
#pragma once
#include <chrono>
#include <cstdio>
#include <vector>

#include <nlohmann/json.hpp>

#include "offscreen.h"

namespace merian::render::test {

// `drawables` carry their shadow volumes; the methods without volumes draw them
// with shadow = nullptr, so their passes cost nothing.
inline nlohmann::json shadow_method_rows(Offscreen& gl, const std::vector<Drawable>& drawables, const FrameCamera& cam,
                                         nlohmann::json style, const std::vector<uint8_t>& truth, double elevation,
                                         int frames) {
  static const char* kMethods[] = {"none", "ground", "volumes", "both"};
  nlohmann::json rows = nlohmann::json::array();
  for (int m = 0; m < 4; ++m) {
    const bool volumes = m >= 2, ground = m == 1 || m == 3;
    style["shadows"] = {{"volumes", volumes ? 1 : 0}, {"ground", ground ? 1 : 0}};
    std::vector<Drawable> ds = drawables;
    if (!volumes)
      for (auto& d : ds) d.shadow = nullptr;
    if (!gl.bind(cam.width, cam.height).ok() || !gl.render(ds, cam, style).ok()) return nullptr;  // + warm-up
    const auto t0 = std::chrono::steady_clock::now();
    for (int f = 0; f < frames; ++f)
      if (!gl.render(ds, cam, style).ok()) return nullptr;
    const double ms =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count() / frames;
    const auto vol = gl.runner().read_float("shadow_mask", 4);
    const auto gnd = gl.runner().read_float("ground_shadow", 4);
    const auto col = gl.runner().read_float("gb_color", 4);
    size_t inter = 0, uni = 0;
    for (size_t i = 0; i < truth.size(); ++i) {
      const bool on_ground = col[4 * i + 3] < 0.5f;
      const bool r = (volumes && vol[4 * i] > 0.5f) || (ground && on_ground && gnd[4 * i] > 0.5f);
      inter += r && truth[i];
      uni += r || truth[i];
    }
    const double iou = uni ? double(inter) / double(uni) : 1.0;
    rows.push_back({{"elevation", elevation}, {"method", kMethods[m]}, {"ms_per_frame", ms}, {"iou", iou}});
    std::printf("el %4.0f  %-8s %7.2f ms  IoU %.4f\n", elevation, kMethods[m], ms, iou);
  }
  return rows;
}

}  // namespace merian::render::test
