// /thumbnail.png parameters against the shared case file tests/data/params/cases.json
// (docs/server.md "Parameters"); tests/client/params.test.mjs runs the same cases
// through the viewer's parser.
#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>

#include "http/thumbnail_params.h"

using namespace merian::server;
using nlohmann::json;

namespace {

json load_cases() {
  std::ifstream in(std::string(MERIAN_SOURCE_DIR) + "/tests/data/params/cases.json");
  return json::parse(in).at("cases");
}

// The thumbnail's result in the case file's terms.
json canonical(const ThumbnailQuery& q) {
  json j;
  j["tileset"] = q.tileset;
  j["style"] = q.style.empty() ? json(nullptr) : json(q.style);
  j["camera"] = q.use_bbox ? json(nullptr)
                           : json{{"lon", q.camera.lon},         {"lat", q.camera.lat},
                                  {"height", q.camera.height},   {"heading", q.camera.heading},
                                  {"pitch", q.camera.pitch}};
  j["bbox"] = q.use_bbox ? json{q.bbox[0], q.bbox[1], q.bbox[2], q.bbox[3]} : json(nullptr);
  j["fov"] = q.camera.fov;
  if (q.sun_time) {
    const auto& t = *q.sun_time;
    j["time"] = {{"year", t.year},     {"month", t.month},   {"day", t.day},          {"hour", t.hour},
                 {"minute", t.minute}, {"second", t.second}, {"timezone", t.timezone}};
  } else {
    j["time"] = nullptr;
  }
  j["size"] = {q.width, q.height};
  return j;
}

// Numbers compare by value (the file writes 400 where the parser has 400.0).
bool same(const json& a, const json& b) {
  if (a.is_number() && b.is_number()) return a.get<double>() == b.get<double>();
  if (a.type() != b.type() || a.size() != b.size()) return false;
  if (a.is_object()) {
    for (auto& [k, v] : a.items())
      if (!b.contains(k) || !same(v, b[k])) return false;
    return true;
  }
  if (a.is_array()) {
    for (size_t i = 0; i < a.size(); ++i)
      if (!same(a[i], b[i])) return false;
    return true;
  }
  return a == b;
}

TEST(ParamsCases, TheThumbnailParsesEachQueryAsTheCaseFileSays) {
  const json cases = load_cases();
  ASSERT_GT(cases.size(), 50u);
  for (const json& c : cases) {
    const std::string name = c.at("name");
    std::multimap<std::string, std::string> params;
    for (const json& p : c.at("params")) params.emplace(p.at(0).get<std::string>(), p.at(1).get<std::string>());
    const json use = c.value("thumbnail", json::object());
    const auto r = parse_thumbnail_params(params, ThumbnailLimits{});
    std::string error = use.value("error", use.empty() ? c.value("error", "") : "");
    if (!error.empty()) {
      const auto* e = std::get_if<ParamError>(&r);
      ASSERT_NE(e, nullptr) << name << ": accepted";
      EXPECT_EQ(e->reason, error) << name;
      continue;
    }
    const auto* q = std::get_if<ThumbnailQuery>(&r);
    ASSERT_NE(q, nullptr) << name << ": " << std::get<ParamError>(r).reason;
    json want = c.value("expect", json::object());
    want.update(use);
    const json got = canonical(*q);
    for (auto& [k, v] : want.items()) EXPECT_TRUE(same(v, got.at(k))) << name << ": " << k << " is " << got.at(k) << ", want " << v;
  }
}

}  // namespace
