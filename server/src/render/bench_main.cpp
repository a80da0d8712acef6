// merian-render-bench: renders a tileset view with the OSMesa renderer, prints
// ms/frame medians per size as JSON (scripts/bench/render.mjs runs it), and can
// write the PNG (for looking at it, and for the reference test's debugging).
#include <array>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iostream>
#include <string>
#include <vector>

#include "bench_scenes.h"
#include "feature_attributes.h"
#include "merian/tile_reader.h"
#include "offscreen.h"
#include "png.h"
#include "thumbnail.h"
#include "tileset.h"

namespace {

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.empty() ? 0 : v.size() % 2 ? v[v.size() / 2] : 0.5 * (v[v.size() / 2 - 1] + v[v.size() / 2]);
}

// The synthetic scene of tests/e2e/reference_box.test.mjs (same boxes, same camera
// in tests/e2e/reference_page/box.js): parity of the two runners without any tiles.
// scene: boxes | cube | cylinder; eye/heading/pitch/fov override the boxes' camera
// when `camera` is set; strokes_alpha: also write the strokes target's alpha (grey PNG).
struct SceneOptions {
  std::string scene = "boxes", strokes_alpha, edges_mask;
  bool camera = false;
  glm::dvec3 eye{0, 0, 0};
  double heading = 0, pitch = 0, fov = 45;
};

int render_boxes(const std::string& shaders, const nlohmann::json& style, int w, int h, const std::string& png_path,
                 const SceneOptions& so) {
  using namespace merian::render;
  auto graph = load_pass_graph(shaders);
  if (!graph.ok()) { std::cerr << graph.errors[0] << "\n"; return 1; }
  auto gl = Offscreen::create(*graph.value);
  if (!gl.ok() || !(*gl.value)->bind(w, h).ok()) { std::cerr << "OSMesa context failed\n"; return 1; }
  std::vector<Drawable> drawables;
  if (so.scene == "cube" || so.scene == "cylinder") {
    auto mesh = (*gl.value)->mesh(so.scene, [&] {
      return merian::Result<MeshData>::success(so.scene == "cube" ? prism(ngon(4, 10 * std::sqrt(2.0f)), 20, 0)
                                                                  : prism(ngon(16, 10), 20, 0));
    });
    if (!mesh.ok()) return 1;
    drawables.push_back({*mesh.value, glm::dmat4(1.0)});
  }
  for (int i = 0; i < 5 && so.scene == "boxes"; ++i) {
    auto mesh = (*gl.value)->mesh("box" + std::to_string(i), [i] {
      MeshData m;
      const float x0 = float(i) * 30.0f - 70.0f, x1 = x0 + 20.0f, y0 = float(i % 2) * 25.0f - 10.0f, y1 = y0 + 20.0f;
      const float z1 = 10.0f + 12.0f * float(i);
      // Faces: +x, -x, +y, -y, +z, -z; corners counter-clockwise seen from outside.
      const float f[6][4][3] = {{{x1, y0, 0}, {x1, y1, 0}, {x1, y1, z1}, {x1, y0, z1}},
                                {{x0, y1, 0}, {x0, y0, 0}, {x0, y0, z1}, {x0, y1, z1}},
                                {{x1, y1, 0}, {x0, y1, 0}, {x0, y1, z1}, {x1, y1, z1}},
                                {{x0, y0, 0}, {x1, y0, 0}, {x1, y0, z1}, {x0, y0, z1}},
                                {{x0, y0, z1}, {x1, y0, z1}, {x1, y1, z1}, {x0, y1, z1}},
                                {{x0, y1, 0}, {x1, y1, 0}, {x1, y0, 0}, {x0, y0, 0}}};
      const float n[6][3] = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
      for (int k = 0; k < 6; ++k) {
        const uint32_t b = uint32_t(m.positions.size() / 3);
        for (int c = 0; c < 4; ++c) {
          m.positions.insert(m.positions.end(), {f[k][c][0], f[k][c][1], f[k][c][2]});
          m.normals.insert(m.normals.end(), {n[k][0], n[k][1], n[k][2]});
          m.feature_ids.push_back(float(i));
        }
        m.indices.insert(m.indices.end(), {b, b + 1, b + 2, b, b + 2, b + 3});
      }
      // The 12 edges as MERIAN_npr_edges records (same order as box.js boxEdges):
      // along x, along y (4 each: first coordinate low/high × z 0/top), then the verticals.
      int k = 0;
      auto edge = [&](std::array<float, 3> p0, std::array<float, 3> p1, std::array<float, 3> na, std::array<float, 3> nb, unsigned cls) {
        m.edges.insert(m.edges.end(), p0.begin(), p0.end());
        m.edges.insert(m.edges.end(), p1.begin(), p1.end());
        m.edges.insert(m.edges.end(), na.begin(), na.end());
        m.edges.insert(m.edges.end(), nb.begin(), nb.end());
        m.edges.push_back(float(cls | ((unsigned(i * 12 + k++) * 37u) & 0xFFFu) << 4));
      };
      for (float y : {y0, y1}) for (float z : {0.0f, z1})
        edge({x0, y, z}, {x1, y, z}, {0, y == y0 ? -1.0f : 1.0f, 0}, {0, 0, z == 0 ? -1.0f : 1.0f}, z == 0 ? 5u : 3u);
      for (float x : {x0, x1}) for (float z : {0.0f, z1})
        edge({x, y0, z}, {x, y1, z}, {x == x0 ? -1.0f : 1.0f, 0, 0}, {0, 0, z == 0 ? -1.0f : 1.0f}, z == 0 ? 5u : 3u);
      for (float x : {x0, x1}) for (float y : {y0, y1})
        edge({x, y, 0}, {x, y, z1}, {x == x0 ? -1.0f : 1.0f, 0, 0}, {0, y == y0 ? -1.0f : 1.0f, 0}, 4u);
      return merian::Result<MeshData>::success(std::move(m));
    });
    if (!mesh.ok()) return 1;
    drawables.push_back({*mesh.value, glm::dmat4(1.0)});
  }
  const FrameCamera cam = so.camera ? camera_at(so.eye, so.heading, so.pitch, so.fov, w, h)
                                    : camera_at({10, -160, 80}, 5, -25, 45, w, h);
  auto img = (*gl.value)->render(drawables, cam, style);
  if (!img.ok()) { std::cerr << img.errors[0] << "\n"; return 1; }
  // One channel of a target as a grey PNG: strokes alpha, edge-map weight.
  auto dump = [&](const std::string& target, int channel, const std::string& file) {
    const std::vector<float> s = (*gl.value)->runner().read_float(target, 4);
    std::vector<uint8_t> grey(size_t(w) * size_t(h) * 4, 255);
    for (size_t i = 0; i < size_t(w) * size_t(h); ++i)
      grey[4 * i] = grey[4 * i + 1] = grey[4 * i + 2] = uint8_t(std::lround(std::clamp(s[4 * i + size_t(channel)], 0.0f, 1.0f) * 255));
    auto spng = encode_png(grey, w, h);
    std::ofstream(file, std::ios::binary).write(reinterpret_cast<const char*>(spng.data()), long(spng.size()));
  };
  if (!so.strokes_alpha.empty()) dump("strokes", 3, so.strokes_alpha);
  if (!so.edges_mask.empty()) dump("edges", 0, so.edges_mask);
  auto png = encode_png(*img.value, w, h);
  std::ofstream(png_path, std::ios::binary).write(reinterpret_cast<const char*>(png.data()), long(png.size()));
  (*gl.value)->unbind();
  return 0;
}

// The feature style's cost (docs/styling.md "In the passes"): feature_attributes over
// every tile of the tileset (decoded once, outside the clock), `rounds` times; prints
// microseconds per feature and per vertex (medians of the rounds) as JSON.
int style_eval(const std::string& dir, const nlohmann::json& style, int rounds) {
  using namespace merian::render;
  if (!style.contains("features")) { std::cerr << "merian-render-bench: the style has no features block\n"; return 2; }
  auto compiled = merian::style::compile_feature_style(style["features"], style.value("name", ""));
  if (!compiled.errors.empty()) { std::cerr << compiled.errors[0] << "\n"; return 1; }
  auto ts = load_tileset(dir);
  if (!ts.ok()) { std::cerr << ts.errors[0] << "\n"; return 1; }
  std::vector<merian::DecodedTile> tiles;
  size_t features = 0, vertices = 0;
  for (const auto& n : ts.value->nodes) {
    if (n.content.empty()) continue;
    auto t = merian::read_glb_file(n.content);
    if (!t.ok()) { std::cerr << t.errors[0] << "\n"; return 1; }
    features += t.value->properties.value("count", size_t(0));
    for (const auto& p : t.value->primitives) vertices += p.positions.size() / 3;
    tiles.push_back(std::move(*t.value));
  }
  std::vector<double> ms;
  for (int r = 0; r < rounds; ++r) {
    auto t0 = std::chrono::steady_clock::now();
    for (const auto& t : tiles) {
      const nlohmann::json& table = t.properties.contains("properties") ? t.properties["properties"] : nlohmann::json();
      for (const auto& p : t.primitives) {
        auto a = feature_attributes(p.positions.size() / 3, p.surfaces, p.feature_ids, table, compiled.style);
        if (a.colours.empty() && !p.positions.empty()) return 1;
      }
    }
    ms.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
  }
  const double m = median(ms);
  std::cout << nlohmann::json{{"runner", "osmesa"}, {"style", style.value("name", "")}, {"tiles", tiles.size()},
                              {"features", features}, {"vertices", vertices}, {"rounds", rounds}, {"median_ms", m},
                              {"us_per_feature", features ? 1000 * m / double(features) : 0.0},
                              {"us_per_vertex", vertices ? 1000 * m / double(vertices) : 0.0}}
                   .dump(2)
            << "\n";
  return 0;
}

int usage() {
  std::cerr << "usage: merian-render-bench --tileset DIR [--select | --style-eval] | --boxes OUT.png [--scene boxes|cube|cylinder]\n"
               "       [--eye X,Y,Z (root frame; with --heading --pitch --fov)] [--strokes-alpha OUT.png] [--edges-mask OUT.png]\n"
               "       [--shaders DIR] [--style FILE] [--lon L --lat L --height H\n"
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
  bool boxes = false, select = false, eval_style = false;
  SceneOptions so;
  for (int i = 1; i < argc; ++i) {
    std::string a = argv[i];
    if (a == "--select") { select = true; continue; }
    if (a == "--style-eval") { eval_style = true; continue; }
    if (i + 1 >= argc) return usage();
    std::string v = argv[++i];
    if (a == "--boxes") { boxes = true; png_path = v; }
    else if (a == "--scene") so.scene = v;
    else if (a == "--strokes-alpha") so.strokes_alpha = v;
    else if (a == "--edges-mask") so.edges_mask = v;
    else if (a == "--eye") {
      so.camera = std::sscanf(v.c_str(), "%lf,%lf,%lf", &so.eye.x, &so.eye.y, &so.eye.z) == 3;
      if (!so.camera) return usage();
    }
    else if (a == "--tileset") req.tileset_dir = v;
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
  std::ifstream in(style_path);
  req.style = nlohmann::json::parse(in, nullptr, false);
  if (boxes) {
    so.heading = req.camera.heading, so.pitch = req.camera.pitch, so.fov = req.camera.fov;
    return render_boxes(shaders, req.style, sizes.empty() ? 320 : sizes[0].first, sizes.empty() ? 240 : sizes[0].second,
                        png_path, so);
  }
  if (req.tileset_dir.empty()) return usage();
  if (eval_style) return style_eval(req.tileset_dir, req.style, frames);
  if (sizes.empty()) sizes = {{512, 512}, {1280, 720}};
  if (select) {  // the tiles the thumbnail would draw, for tests/e2e/reference_selection.test.mjs
    auto ts = load_tileset(req.tileset_dir);
    if (!ts.ok()) { std::cerr << ts.errors[0] << "\n"; return 1; }
    const FrameCamera cam = make_camera(req.camera, ts.value->root_transform, sizes[0].first, sizes[0].second);
    nlohmann::json list = nlohmann::json::array();
    for (int i : select_tiles(*ts.value, cam, req.style.value("max_sse", req.max_sse)).selected)
      list.push_back(ts.value->nodes[size_t(i)].content.substr(req.tileset_dir.size() + 1));
    std::cout << nlohmann::json{{"selected", list}}.dump() << "\n";
    return 0;
  }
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
