// Façade parameters (merian/facade.h, docs/tile-format.md "Façades") on the shared
// cases of tests/data/facades/window_cases.json, which the JS reader runs too
// (tests/client/facades.test.mjs, whose facade_cases.mjs builds the same boxes).
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <fstream>

#include <nlohmann/json.hpp>

#include "merian/facade.h"
#include "merian/pipeline.h"

namespace {

using nlohmann::json;

struct CaseMesh {
  std::vector<float> positions, normals;
  std::vector<uint32_t> feature_ids, indices;
  std::vector<uint8_t> surfaces;
  void face(const std::vector<std::array<float, 3>>& pts, std::array<float, 3> n, uint8_t tag) {
    const uint32_t base = uint32_t(positions.size() / 3);
    for (const auto& p : pts) {
      positions.insert(positions.end(), p.begin(), p.end());
      normals.insert(normals.end(), n.begin(), n.end());
      surfaces.push_back(tag), feature_ids.push_back(0);
    }
    for (uint32_t i = 1; i + 1 < pts.size(); ++i) indices.insert(indices.end(), {base, base + i, base + i + 1});
  }
};

// The box of a case (facade_cases.mjs caseMesh, the same faces in the same order).
CaseMesh case_mesh(const json& c) {
  const float w = c["size"][0], d = c["size"][1], e = c["eave"];
  const float r = c.value("ridge", 0.0f);
  CaseMesh m;
  m.face({{0, 0, 0}, {w, 0, 0}, {w, e, 0}, {0, e, 0}}, {0, 0, -1}, 1);
  if (r > 0) m.face({{w, 0, 0}, {w, 0, d}, {w, e, d}, {w, r, d / 2}, {w, e, 0}}, {1, 0, 0}, 1);
  else m.face({{w, 0, 0}, {w, 0, d}, {w, e, d}, {w, e, 0}}, {1, 0, 0}, 1);
  m.face({{w, 0, d}, {0, 0, d}, {0, e, d}, {w, e, d}}, {0, 0, 1}, 1);
  if (r > 0) m.face({{0, 0, d}, {0, 0, 0}, {0, e, 0}, {0, r, d / 2}, {0, e, d}}, {-1, 0, 0}, 1);
  else m.face({{0, 0, d}, {0, 0, 0}, {0, e, 0}, {0, e, d}}, {-1, 0, 0}, 1);
  m.face({{0, 0, 0}, {0, 0, d}, {w, 0, d}, {w, 0, 0}}, {0, -1, 0}, 0);
  if (r > 0) {
    const float s = std::hypot(d / 2, r - e);
    m.face({{0, e, 0}, {w, e, 0}, {w, r, d / 2}, {0, r, d / 2}}, {0, (d / 2) / s, -(r - e) / s}, 2);
    m.face({{0, r, d / 2}, {w, r, d / 2}, {w, e, d}, {0, e, d}}, {0, (d / 2) / s, (r - e) / s}, 2);
  } else {
    m.face({{0, e, 0}, {0, e, d}, {w, e, d}, {w, e, 0}}, {0, 1, 0}, 2);
  }
  return m;
}

json cases() {
  std::ifstream in(MERIAN_TEST_DATA "/facades/window_cases.json");
  return json::parse(in);
}

TEST(Facades, RuleIsTheCaseFiles) {
  const json r = cases()["rule"];
  const merian::FacadeRule rule;
  EXPECT_EQ(rule.storey, r["storey"].get<double>());
  EXPECT_EQ(rule.bay, r["bay"].get<double>());
  EXPECT_EQ(rule.min_bay, r["min_bay"].get<double>());
  EXPECT_EQ(rule.min_height, r["min_height"].get<double>());
}

TEST(Facades, WindowCases) {
  for (const json& c : cases()["cases"]) {
    SCOPED_TRACE(c["name"].get<std::string>());
    CaseMesh m = case_mesh(c);
    merian::FacadeInput in;
    in.positions = &m.positions, in.normals = &m.normals, in.feature_ids = &m.feature_ids;
    in.surfaces = &m.surfaces, in.indices = &m.indices;
    in.levels = {c["levels"].get<int>()};
    in.source_ids = {"way/1"};
    std::vector<float> doors;
    for (const auto& d : c["doors"]) doors.push_back(d[0]), doors.push_back(d[1]);
    in.doors = {doors};
    const merian::Facades f = merian::derive_facades(in);
    ASSERT_EQ(f.walls.size(), c["walls"].size());
    int windows = 0;
    for (size_t i = 0; i < f.walls.size(); ++i) {
      const json& w = c["walls"][i];
      EXPECT_NEAR(f.walls[i].length, w["length"].get<double>(), 1e-4) << "wall " << i;
      EXPECT_EQ(f.walls[i].bays, w["bays"].get<int>()) << "wall " << i;
      EXPECT_EQ(f.walls[i].floors, c["floors"].get<int>()) << "wall " << i;
      EXPECT_EQ(f.walls[i].door, w.value("door", false)) << "wall " << i;
      windows += f.walls[i].windows();
    }
    EXPECT_EQ(windows, c["windows"].get<int>());
    for (size_t v = 0; v < m.surfaces.size(); ++v) {
      if (m.surfaces[v] != 1) {
        EXPECT_EQ(f.vertex[8 * v + 4], 0.0f);
        continue;
      }
      EXPECT_GE(f.vertex[8 * v], -1e-5f);
      EXPECT_LE(f.vertex[8 * v], f.vertex[8 * v + 6] + 1e-5f);
      EXPECT_NEAR(f.vertex[8 * v + 1], m.positions[3 * v + 1], 1e-5);
    }
  }
}

// The entrances column (tests/data/facades/entrance_cases.json, which the JS reader runs too).
TEST(Facades, EntranceCases) {
  std::ifstream in(MERIAN_TEST_DATA "/facades/entrance_cases.json");
  for (const json& c : json::parse(in)["cases"]) {
    const std::vector<float> m = merian::entrance_metres(c["row"]);
    ASSERT_EQ(m.size(), c["metres"].size()) << c["name"];
    for (std::size_t k = 0; k < m.size(); ++k) EXPECT_EQ(m[k], c["metres"][k].get<float>()) << c["name"] << " " << k;
  }
}

// The writer's side of the column: metres to INT16 decimetres, a coordinate beyond
// ±3276.7 m (after rounding) refused, never wrapped; -32768 is left unused.
TEST(Facades, EntranceDecimetresGuardTheInt16Range) {
  int16_t d = 0;
  ASSERT_TRUE(merian::entrance_decimetres(12.34, d));
  EXPECT_EQ(d, 123);
  ASSERT_TRUE(merian::entrance_decimetres(-0.06, d));
  EXPECT_EQ(d, -1);
  ASSERT_TRUE(merian::entrance_decimetres(3276.74, d));
  EXPECT_EQ(d, 32767);
  ASSERT_TRUE(merian::entrance_decimetres(-3276.7, d));
  EXPECT_EQ(d, -32767);
  d = 7;
  EXPECT_FALSE(merian::entrance_decimetres(3276.76, d));
  EXPECT_FALSE(merian::entrance_decimetres(-3276.76, d));
  EXPECT_FALSE(merian::entrance_decimetres(1e9, d));
  EXPECT_FALSE(merian::entrance_decimetres(std::nan(""), d));
  EXPECT_EQ(d, 7) << "a refused coordinate leaves the output alone";
}

}  // namespace
