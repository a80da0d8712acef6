// Façade parameters derived from a decoded primitive (merian/facade.h,
// docs/tile-format.md "Façades"); client/src/core/facades.js is the twin.
#include "merian/facade.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <map>
#include <numeric>


namespace merian {

int facade_floors(int levels, double wall_height, const FacadeRule& rule) {
  if (!(wall_height >= rule.min_height)) return 0;
  if (levels > 0) return levels;
  return std::max(1, int(std::lround(wall_height / rule.storey)));
}

int facade_bays(double length, const FacadeRule& rule) {
  if (!(length >= rule.min_bay)) return 0;
  return std::max(1, int(std::lround(length / rule.bay)));
}

std::vector<float> entrance_metres(const nlohmann::json& row) {
  std::vector<float> out;
  if (!row.is_array()) return out;
  auto decimetres = [](const nlohmann::json& v) { return v.is_number_integer() && v.get<int64_t>() >= -32767 && v.get<int64_t>() <= 32767; };
  for (const auto& e : row)
    if (e.is_array() && e.size() == 2 && decimetres(e[0]) && decimetres(e[1]))
      out.push_back(static_cast<float>(e[0].get<int64_t>() / 10.0)), out.push_back(static_cast<float>(e[1].get<int64_t>() / 10.0));
  return out;
}

namespace {

uint32_t bits(float f) {
  uint32_t b;
  std::memcpy(&b, &f, 4);
  return b;
}

uint32_t find(std::vector<uint32_t>& parent, uint32_t a) {
  while (parent[a] != a) a = parent[a] = parent[parent[a]];
  return a;
}

struct Wall {
  uint32_t feature = 0;
  float nx = 0, nz = 0, d = 0;  // outward horizontal normal and plane offset
  float u0 = std::numeric_limits<float>::max(), u1 = -std::numeric_limits<float>::max();
  float top = -std::numeric_limits<float>::max();
  float door = -1;
  std::vector<uint32_t> vertices;
};

}  // namespace

Facades derive_facades(const FacadeInput& in, const FacadeRule& rule) {
  const auto& pos = *in.positions;
  const auto& nrm = *in.normals;
  const auto& fid = *in.feature_ids;
  const auto& idx = *in.indices;
  const bool tagged = in.surfaces && !in.surfaces->empty();
  const std::size_t nv = pos.size() / 3;
  Facades out;
  out.vertex.assign(8 * nv, 0.0f);
  std::size_t nf = in.levels.size();
  for (uint32_t f : fid) nf = std::max<std::size_t>(nf, f + 1);
  const float inf = std::numeric_limits<float>::max();
  std::vector<float> box(6 * nf);
  for (std::size_t f = 0; f < nf; ++f)
    for (int c = 0; c < 3; ++c) box[6 * f + c] = inf, box[6 * f + 3 + c] = -inf;
  for (std::size_t v = 0; v < nv; ++v)
    for (int c = 0; c < 3; ++c) {
      float& lo = box[6 * fid[v] + c];
      float& hi = box[6 * fid[v] + 3 + c];
      lo = std::min(lo, pos[3 * v + c]), hi = std::max(hi, pos[3 * v + c]);
    }

  // Wall faces: wall triangles joined through vertices of the same feature, exact
  // position and normal (flat normals: the vertices of one face, however Draco split them).
  std::map<std::array<uint32_t, 7>, uint32_t> keys;
  std::vector<uint32_t> key_of(nv, UINT32_MAX), parent;
  auto key = [&](uint32_t v) {
    if (key_of[v] != UINT32_MAX) return key_of[v];
    std::array<uint32_t, 7> k{fid[v]};
    for (int c = 0; c < 3; ++c) k[1 + c] = bits(pos[3 * v + c]), k[4 + c] = bits(nrm[3 * v + c]);
    auto [it, fresh] = keys.emplace(k, uint32_t(parent.size()));
    if (fresh) parent.push_back(it->second);
    return key_of[v] = it->second;
  };
  std::vector<uint32_t> wall_tris;
  for (std::size_t t = 0; 3 * t + 2 < idx.size(); ++t) {
    const uint32_t a = idx[3 * t];
    const bool wall = tagged ? (*in.surfaces)[a] == 1 : std::fabs(nrm[3 * a + 1]) < 0.1f;
    if (!wall) continue;
    wall_tris.push_back(uint32_t(t));
    const uint32_t ka = key(a), kb = key(idx[3 * t + 1]), kc = key(idx[3 * t + 2]);
    parent[find(parent, kb)] = find(parent, ka);
    parent[find(parent, kc)] = find(parent, ka);
  }
  std::vector<uint32_t> wall_of(parent.size(), UINT32_MAX);
  std::vector<Wall> walls;
  std::vector<uint8_t> seen(nv, 0);
  for (uint32_t t : wall_tris) {
    const uint32_t root = find(parent, key_of[idx[3 * t]]);
    if (wall_of[root] == UINT32_MAX) {
      const uint32_t a = idx[3 * t];
      const float len = std::hypot(nrm[3 * a], nrm[3 * a + 2]);
      wall_of[root] = uint32_t(walls.size());
      Wall w;
      w.feature = fid[a];
      if (len > 0.5f) w.nx = nrm[3 * a] / len, w.nz = nrm[3 * a + 2] / len;
      w.d = w.nx * pos[3 * a] + w.nz * pos[3 * a + 2];
      walls.push_back(w);
    }
    Wall& w = walls[wall_of[root]];
    for (int k = 0; k < 3; ++k) {
      const uint32_t v = idx[3 * t + k];
      if (seen[v]) continue;
      seen[v] = 1;
      w.vertices.push_back(v);
      // along the wall: the horizontal tangent (-nz, nx) of its outward normal
      const float u = -w.nz * pos[3 * v] + w.nx * pos[3 * v + 2];
      w.u0 = std::min(w.u0, u), w.u1 = std::max(w.u1, u), w.top = std::max(w.top, pos[3 * v + 1]);
    }
  }

  // The building's walls reach its eaves: the lowest top of its walls long enough
  // for a bay (a gable's apex is above them), of any wall if none is.
  std::vector<float> eave(nf, inf), eave_any(nf, inf);
  for (const Wall& w : walls) {
    if (w.nx == 0 && w.nz == 0) continue;
    eave_any[w.feature] = std::min(eave_any[w.feature], w.top);
    if (w.u1 - w.u0 >= rule.min_bay) eave[w.feature] = std::min(eave[w.feature], w.top);
  }
  std::vector<int> floors(nf, 0);
  std::vector<float> floor_h(nf, 0.0f), seed(nf, 0.0f);
  out.features.assign(7 * nf, 0.0f);
  for (std::size_t f = 0; f < nf; ++f) {
    const float top = eave[f] < inf ? eave[f] : eave_any[f];
    const float base = box[6 * f + 1];
    if (top < inf && base < inf) {
      const double h = double(top) - double(base);
      floors[f] = facade_floors(f < in.levels.size() ? in.levels[f] : -1, h, rule);
      floor_h[f] = floors[f] ? float(h / floors[f]) : 0.0f;
    }
    if (f < in.source_ids.size()) seed[f] = float(seed_of(in.source_ids[f], 0) & 0xFFFFu) / 65536.0f;
    for (int c = 0; c < 6; ++c) out.features[7 * f + c] = box[6 * f + c] < inf && box[6 * f + c] > -inf ? box[6 * f + c] : 0.0f;
    out.features[7 * f + 6] = floor_h[f];
  }

  // Doors: each entrance goes to the nearest wall of its building within 1 m of it
  // (the outline's walls: the node lies on one), one door per wall.
  for (std::size_t f = 0; f < in.doors.size() && f < nf; ++f) {
    const auto& d = in.doors[f];
    for (std::size_t k = 0; k + 1 < d.size(); k += 2) {
      float best = 1.0f;
      Wall* at = nullptr;
      for (Wall& w : walls) {
        if (w.feature != f || (w.nx == 0 && w.nz == 0)) continue;
        const float u = -w.nz * d[k] + w.nx * d[k + 1];
        const float off = std::fabs(w.nx * d[k] + w.nz * d[k + 1] - w.d) + std::max({0.0f, w.u0 - u, u - w.u1});
        if (off < best) best = off, at = &w;
      }
      const float half = 0.6f;  // half a door's width, m
      if (!at || at->door >= 0 || at->u1 - at->u0 < 2 * half) continue;
      const float u = -at->nz * d[k] + at->nx * d[k + 1] - at->u0;
      at->door = std::clamp(u, half, at->u1 - at->u0 - half);
    }
  }

  for (const Wall& w : walls) {
    if (w.nx == 0 && w.nz == 0) continue;
    const float length = w.u1 - w.u0;
    const int bays = facade_bays(length, rule);
    const float bay = bays ? length / float(bays) : 0.0f;
    const float base = box[6 * w.feature + 1];
    for (uint32_t v : w.vertices) {
      float* o = &out.vertex[8 * v];
      o[0] = -w.nz * pos[3 * v] + w.nx * pos[3 * v + 2] - w.u0;
      o[1] = pos[3 * v + 1] - base;
      o[2] = bay, o[3] = floor_h[w.feature];
      o[4] = float(floors[w.feature]), o[5] = w.door, o[6] = length, o[7] = seed[w.feature];
    }
    out.walls.push_back({w.feature, length, floors[w.feature], bays, floor_h[w.feature], w.door >= 0});
  }
  return out;
}

}  // namespace merian
