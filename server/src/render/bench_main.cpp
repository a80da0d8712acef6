// merian-render-bench: renders a tileset view with the OSMesa renderer, prints
// ms/frame medians per size as JSON (scripts/bench/render.mjs runs it), and can
// write the PNG (for looking at it, and for the reference test's debugging).
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iostream>
#include <string>
#include <vector>

#include "thumbnail.h"

namespace {

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.empty() ? 0 : v.size() % 2 ? v[v.size() / 2] : 0.5 * (v[v.size() / 2 - 1] + v[v.size() / 2]);
}

int usage() {
  std::cerr << "usage: merian-render-bench --tileset DIR [--shaders DIR] [--style FILE] [--lon L --lat L --height H\n"
               "       --heading H --pitch P --fov F] [--size WxH]... [--frames N] [--png FILE] [--json FILE]\n";
  return 2;
}

}  // namespace

int main(int argc, char** argv) {
  using namespace merian::render;
  std::string shaders = MERIAN_SOURCE_DIR "/shaders", style_path = MERIAN_SOURCE_DIR "/config/styles/default.json";
  std::string png_path, json_path;
  ThumbnailRequest req;
  req.camera = {24.9443, 60.1626, 600, 0, -35, 45};
  std::vector<std::pair<int, int>> sizes;
  int frames = 10;
  for (int i = 1; i < argc; ++i) {
    std::string a = argv[i];
    if (i + 1 >= argc) return usage();
    std::string v = argv[++i];
    if (a == "--tileset") req.tileset_dir = v;
    else if (a == "--shaders") shaders = v;
    else if (a == "--style") style_path = v;
    else if (a == "--lon") req.camera.lon = std::stod(v);
    else if (a == "--lat") req.camera.lat = std::stod(v);
    else if (a == "--height") req.camera.height = std::stod(v);
    else if (a == "--heading") req.camera.heading = std::stod(v);
    else if (a == "--pitch") req.camera.pitch = std::stod(v);
    else if (a == "--fov") req.camera.fov = std::stod(v);
    else if (a == "--frames") frames = std::max(1, std::atoi(v.c_str()));
    else if (a == "--png") png_path = v;
    else if (a == "--json") json_path = v;
    else if (a == "--size") {
      int w = 0, h = 0;
      if (std::sscanf(v.c_str(), "%dx%d", &w, &h) != 2) return usage();
      sizes.emplace_back(w, h);
    } else return usage();
  }
  if (req.tileset_dir.empty()) return usage();
  if (sizes.empty()) sizes = {{512, 512}, {1280, 720}};
  std::ifstream in(style_path);
  req.style = nlohmann::json::parse(in, nullptr, false);
  auto renderer = create_renderer(shaders);
  if (!renderer.ok()) {
    std::cerr << "merian-render-bench: " << renderer.errors[0] << "\n";
    return 1;
  }
  nlohmann::json out = {{"renderer", "osmesa"}, {"tileset", req.tileset_dir}, {"frames", frames}, {"results", nlohmann::json::array()}};
  out["camera"] = {{"lon", req.camera.lon}, {"lat", req.camera.lat}, {"height", req.camera.height},
                   {"heading", req.camera.heading}, {"pitch", req.camera.pitch}, {"fov", req.camera.fov}};
  for (auto [w, h] : sizes) {
    req.width = w;
    req.height = h;
    auto first = (*renderer.value)->render_png(req);  // cold: loads and uploads the tiles
    if (!first.ok()) {
      std::cerr << "merian-render-bench: " << first.errors[0] << "\n";
      return 1;
    }
    std::vector<double> rgba_ms, png_ms;
    for (int f = 0; f < frames; ++f) {
      auto t0 = std::chrono::steady_clock::now();
      auto r = (*renderer.value)->render_rgba(req);
      auto t1 = std::chrono::steady_clock::now();
      auto p = (*renderer.value)->render_png(req);
      auto t2 = std::chrono::steady_clock::now();
      if (!r.ok() || !p.ok()) return 1;
      rgba_ms.push_back(std::chrono::duration<double, std::milli>(t1 - t0).count());
      png_ms.push_back(std::chrono::duration<double, std::milli>(t2 - t1).count());
    }
    out["results"].push_back({{"width", w}, {"height", h}, {"median_ms_rgba", median(rgba_ms)},
                              {"median_ms_png", median(png_ms)}, {"png_bytes", first.value->size()}});
    if (!png_path.empty() && w == sizes.front().first && h == sizes.front().second) {
      std::ofstream(png_path, std::ios::binary).write(reinterpret_cast<const char*>(first.value->data()), long(first.value->size()));
    }
  }
  const std::string text = out.dump(2) + "\n";
  std::cout << text;
  if (!json_path.empty()) {
    const std::string tmp = json_path + ".tmp";
    std::ofstream(tmp) << text;
    std::rename(tmp.c_str(), json_path.c_str());
  }
  return 0;
}
