#include "style.h"

#include <cmath>
#include <set>

namespace merian::render {
namespace {

using nlohmann::json;

struct Checker {
  std::vector<std::string> errors;

  void fail(const std::string& path, const std::string& why) { errors.push_back("style." + path + ": " + why); }

  static bool is_number(const json& v) { return v.is_number() && std::isfinite(v.get<double>()); }

  // Object with exactly the allowed keys (required ones present). Returns false if not an object.
  bool object(const json& v, const std::string& path, const std::set<std::string>& required,
              const std::set<std::string>& optional = {}) {
    if (!v.is_object()) { fail(path, "expected an object"); return false; }
    for (const auto& key : required)
      if (!v.contains(key)) fail(path.empty() ? key : path + "." + key, "missing");
    for (const auto& [key, _] : v.items())
      if (!required.count(key) && !optional.count(key))
        fail(path.empty() ? key : path + "." + key, "unknown key");
    return true;
  }

  bool number(const json& v, const std::string& path, double lo, double hi, bool lo_open = false) {
    if (!is_number(v)) { fail(path, "expected a number"); return false; }
    double x = v.get<double>();
    if (x < lo || x > hi || (lo_open && x == lo)) {
      fail(path, "must be in " + std::string(lo_open ? "(" : "[") + fmt(lo) + ", " + fmt(hi) + "], got " + fmt(x));
      return false;
    }
    return true;
  }

  static std::string fmt(double x) {
    if (std::isinf(x)) return x > 0 ? "inf" : "-inf";
    std::string s = std::to_string(x);
    while (s.size() > 1 && s.back() == '0') s.pop_back();
    if (!s.empty() && s.back() == '.') s.pop_back();
    return s;
  }

  void color(const json& v, const std::string& path) {
    if (!v.is_array() || v.size() != 3) { fail(path, "expected a colour [r, g, b]"); return; }
    for (size_t i = 0; i < 3; ++i) number(v[i], path + "[" + std::to_string(i) + "]", 0, 1);
  }

  void colors(const json& v, const std::string& path, size_t lo, size_t hi) {
    if (!v.is_array() || v.size() < lo || v.size() > hi) {
      fail(path, "expected " + std::to_string(lo) + " to " + std::to_string(hi) + " colours");
      return;
    }
    for (size_t i = 0; i < v.size(); ++i) color(v[i], path + "[" + std::to_string(i) + "]");
  }
};

constexpr double kInf = INFINITY;

}  // namespace

std::vector<std::string> validate_style(const json& s) {
  Checker c;
  if (!c.object(s, "", {"tones", "base_colors", "edges", "light", "background", "fog", "strokes"},
                {"name", "description", "max_sse", "shadows", "thematic"})) {
    c.errors = {"style: expected a JSON object"};
    return c.errors;
  }
  if (s.contains("name") && !s["name"].is_string()) c.fail("name", "expected a string");
  if (s.contains("description") && !s["description"].is_string()) c.fail("description", "expected a string");
  if (s.contains("max_sse")) c.number(s["max_sse"], "max_sse", 0, kInf, true);

  if (s.contains("tones") && c.object(s["tones"], "tones", {"thresholds", "colors"})) {
    const json& t = s["tones"];
    if (t.contains("colors")) c.colors(t["colors"], "tones.colors", 2, 3);
    if (t.contains("colors") && t.contains("thresholds") && t["colors"].is_array()) {
      const json& th = t["thresholds"];
      size_t want = t["colors"].size() - 1;
      if (!th.is_array() || th.size() != want) {
        c.fail("tones.thresholds", "expected " + std::to_string(want) + " numbers for " +
                                       std::to_string(want + 1) + " tones");
      } else {
        for (size_t i = 0; i < th.size(); ++i) {
          std::string p = "tones.thresholds[" + std::to_string(i) + "]";
          if (c.number(th[i], p, -1, 1) && i > 0 && Checker::is_number(th[i - 1]) &&
              th[i].get<double>() <= th[i - 1].get<double>())
            c.fail(p, "thresholds must increase");
        }
      }
    }
  }
  if (s.contains("base_colors")) c.colors(s["base_colors"], "base_colors", 1, 8);

  if (s.contains("edges") &&
      c.object(s["edges"], "edges",
               {"color", "strength", "normal_threshold", "depth_threshold", "fade_start", "fade_end"})) {
    const json& e = s["edges"];
    if (e.contains("color")) c.color(e["color"], "edges.color");
    if (e.contains("strength")) c.number(e["strength"], "edges.strength", 0, 1);
    if (e.contains("normal_threshold")) c.number(e["normal_threshold"], "edges.normal_threshold", 0, 2);
    if (e.contains("depth_threshold")) c.number(e["depth_threshold"], "edges.depth_threshold", 0, kInf, true);
    bool a = e.contains("fade_start") && c.number(e["fade_start"], "edges.fade_start", 0, kInf);
    bool b = e.contains("fade_end") && c.number(e["fade_end"], "edges.fade_end", 0, kInf);
    if (a && b && e["fade_end"].get<double>() <= e["fade_start"].get<double>())
      c.fail("edges.fade_end", "must be greater than edges.fade_start");
  }

  if (s.contains("light") && c.object(s["light"], "light", {"direction"}) && s["light"].contains("direction")) {
    const json& d = s["light"]["direction"];
    bool ok = d.is_array() && d.size() == 3;
    double len2 = 0;
    for (size_t i = 0; ok && i < 3; ++i) {
      ok = Checker::is_number(d[i]);
      if (ok) len2 += d[i].get<double>() * d[i].get<double>();
    }
    if (!ok) c.fail("light.direction", "expected 3 numbers [east, north, up]");
    else if (len2 < 1e-12) c.fail("light.direction", "must not be the zero vector");
  }

  if (s.contains("background") && c.object(s["background"], "background", {"sky", "ground"})) {
    if (s["background"].contains("sky")) c.color(s["background"]["sky"], "background.sky");
    if (s["background"].contains("ground")) c.color(s["background"]["ground"], "background.ground");
  }

  if (s.contains("fog") && c.object(s["fog"], "fog", {"color", "start", "end"})) {
    const json& f = s["fog"];
    if (f.contains("color")) c.color(f["color"], "fog.color");
    bool a = f.contains("start") && c.number(f["start"], "fog.start", 0, kInf);
    bool b = f.contains("end") && c.number(f["end"], "fog.end", 0, kInf);
    if (a && b && f["end"].get<double>() <= f["start"].get<double>()) c.fail("fog.end", "must be greater than fog.start");
  }
  if (s.contains("strokes") &&
      c.object(s["strokes"], "strokes",
               {"weight", "color", "brightness", "alpha", "width", "count", "length_jitter", "tilt", "wobble",
                "depth_offset", "creases", "min_length", "cull_length", "fade_start", "fade_end", "class_texture",
                "class_width"})) {
    const json& k = s["strokes"];
    auto num = [&](const char* key, double lo, double hi, bool lo_open = false) {
      return k.contains(key) && c.number(k[key], std::string("strokes.") + key, lo, hi, lo_open);
    };
    num("weight", 0, 1);
    if (k.contains("color")) c.color(k["color"], "strokes.color");
    num("brightness", 0, 4);
    num("alpha", 0, 1);
    num("width", 0, 64, true);
    if (num("count", 1, 3) && k["count"].get<double>() != std::floor(k["count"].get<double>()))
      c.fail("strokes.count", "expected an integer");
    num("length_jitter", 0, 100);
    num("tilt", 0, 50);
    num("wobble", 0, 20);
    num("depth_offset", 0, 16);
    num("creases", 0, 1);
    num("min_length", 0, kInf);
    num("cull_length", 0, kInf);
    bool a = num("fade_start", 0, kInf), b = num("fade_end", 0, kInf);
    if (a && b && k["fade_end"].get<double>() <= k["fade_start"].get<double>())
      c.fail("strokes.fade_end", "must be greater than strokes.fade_start");
    for (const char* key : {"class_texture", "class_width"}) {
      if (!k.contains(key)) continue;
      const std::string path = std::string("strokes.") + key;
      const json& v = k[key];
      if (!v.is_array() || v.size() != 8) { c.fail(path, "expected 8 numbers, one per edge class"); continue; }
      const bool tex = key[6] == 't';
      for (size_t i = 0; i < 8; ++i) {
        const std::string pi = path + "[" + std::to_string(i) + "]";
        if (c.number(v[i], pi, 0, tex ? 3 : 4) && tex && v[i].get<double>() != std::floor(v[i].get<double>()))
          c.fail(pi, "expected an integer (atlas row)");
      }
    }
  }
  // shadows (optional): volumes 0|1, ground 0 none 1 hard 2 soft 3 hatched
  if (s.contains("shadows") &&
      c.object(s["shadows"], "shadows", {},
               {"volumes", "ground", "intensity", "color", "softness", "hatch_spacing", "hatch_angle"})) {
    const json& h = s["shadows"];
    auto integer = [&](const char* k, double hi) {
      const std::string p = std::string("shadows.") + k;
      if (h.contains(k) && c.number(h[k], p, 0, hi) && h[k].get<double>() != std::floor(h[k].get<double>()))
        c.fail(p, "expected an integer");
    };
    integer("volumes", 1);
    integer("ground", 3);
    if (h.contains("intensity")) c.number(h["intensity"], "shadows.intensity", 0, 1);
    if (h.contains("color")) c.color(h["color"], "shadows.color");
    if (h.contains("softness")) c.number(h["softness"], "shadows.softness", 0, 1);
    if (h.contains("hatch_spacing")) c.number(h["hatch_spacing"], "shadows.hatch_spacing", 0, kInf, true);
    if (h.contains("hatch_angle")) c.number(h["hatch_angle"], "shadows.hatch_angle", -360, 360);
  }
  // thematic (optional): weights of data-driven graphics parameters
  if (s.contains("thematic") && c.object(s["thematic"], "thematic", {}, {"roof_colour"})) {
    if (s["thematic"].contains("roof_colour")) c.number(s["thematic"]["roof_colour"], "thematic.roof_colour", 0, 1);
  }
  return c.errors;
}

}  // namespace merian::render
