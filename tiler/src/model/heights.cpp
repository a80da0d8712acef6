// Heights from tags (OSM Simple 3D Buildings conventions):
//   top    = `height`, else `building:levels` × level_height + roof height,
//            else default_height (fallback "default_height");
//   bottom = `min_height`, else `building:min_level` × level_height, else 0;
//   roof height = `roof:height`, else `roof:levels` × level_height, else 0
//            (LoD1 keeps the roof inside the prism; LoD2 cuts it out);
//   roof:angle (degrees), roof:direction (degrees or N/NNE/...), roof:orientation
//            (along/across), roof:colour are kept for the roof builder.
// Lengths may carry a unit ("12 m", "12m", "40 ft", "10'6\""); a list
// "3;4" takes the first value; a decimal comma "12,5" is read as 12.5 — the
// last two are counted as invalid tags, as is anything else unparseable
// (which then counts as missing). Heights above max_height are clamped
// (fallback "height_clamped"); a bottom at or above the top is dropped.
#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <string_view>

#include "merian/pipeline.h"

namespace merian {
namespace {

// roof:colour as "#rrggbb" (lower case): "#rgb", "#rrggbb" or a colour name of
// the OSM wiki's Key:colour list (the common CSS names). Empty when unreadable.
std::string normalise_colour(std::string_view raw);

std::string_view trim(std::string_view s) {
  while (!s.empty() && std::isspace(static_cast<unsigned char>(s.front()))) s.remove_prefix(1);
  while (!s.empty() && std::isspace(static_cast<unsigned char>(s.back()))) s.remove_suffix(1);
  return s;
}

// Parses a length in metres; `suspicious` is set for lists and decimal commas.
bool parse_length(std::string_view s, double& out, bool& suspicious) {
  suspicious = false;
  if (auto semi = s.find(';'); semi != std::string_view::npos) s = s.substr(0, semi), suspicious = true;
  std::string t(trim(s));
  if (auto comma = t.find(','); comma != std::string::npos) t[comma] = '.', suspicious = true;
  if (t.empty()) return false;
  const char* begin = t.c_str();
  char* end = nullptr;
  const double v = std::strtod(begin, &end);
  if (end == begin || !std::isfinite(v)) return false;
  std::string_view unit = trim(std::string_view(end));
  if (unit.empty() || unit == "m" || unit == "meter" || unit == "meters" || unit == "metre" || unit == "metres") {
    out = v;
  } else if (unit == "ft" || unit == "feet" || unit == "'") {
    out = v * 0.3048;
  } else if (unit.front() == '\'') {  // feet and inches: 10'6"
    std::string rest(trim(unit.substr(1)));
    char* e2 = nullptr;
    const double inches = std::strtod(rest.c_str(), &e2);
    if (e2 == rest.c_str() || trim(std::string_view(e2)) != "\"") return false;
    out = v * 0.3048 + inches * 0.0254;
  } else {
    return false;
  }
  return out >= 0;
}

bool parse_count(std::string_view s, double& out, bool& suspicious) {
  double v;
  if (!parse_length(s, v, suspicious)) return false;
  // a count has no unit; parse_length accepted "3 m" → reject by re-checking
  std::string t(trim(s.substr(0, s.find(';'))));
  for (char c : t)
    if (std::isalpha(static_cast<unsigned char>(c))) return false;
  out = v;
  return true;
}

// roof:shape values of Simple 3D Buildings and common OSM practice.
constexpr std::array<std::string_view, 22> kRoofShapes = {
    "flat", "skillion", "gabled", "half-hipped", "hipped", "pyramidal", "gambrel", "mansard",
    "dome", "onion", "round", "saltbox", "side_hipped", "side_half-hipped", "crosspitched",
    "sawtooth", "butterfly", "cone", "quadruple_saltbox", "double_saltbox", "many", "tented"};

void note(Building& b, const char* reason) {
  if (std::find(b.fallbacks.begin(), b.fallbacks.end(), reason) == b.fallbacks.end()) b.fallbacks.emplace_back(reason);
}

}  // namespace

void resolve_heights(const Tags& tags, const HeightOptions& opt, Building& b, Counters& invalid) {
  auto length = [&](const char* key, double& v) {
    const std::string* s = tags.find(key);
    if (!s) return false;
    bool sus;
    const bool ok = parse_length(*s, v, sus);
    if (!ok || sus) invalid.add(key);
    return ok;
  };
  auto count = [&](const char* key, double& v) {
    const std::string* s = tags.find(key);
    if (!s) return false;
    bool sus;
    const bool ok = parse_count(*s, v, sus);
    if (!ok || sus) invalid.add(key);
    return ok;
  };

  double roof_h = 0, roof_levels = 0, levels = 0, min_level = 0, h = 0, min_h = 0;
  if (length("roof:height", roof_h)) {
  } else if (count("roof:levels", roof_levels)) {
    roof_h = roof_levels * opt.level_height;
  }
  const bool has_levels = count("building:levels", levels);
  if (has_levels) b.levels = static_cast<int>(std::min(levels, 32767.0));
  if (length("height", h) && h > 0) {
  } else if (has_levels && levels > 0) {
    h = levels * opt.level_height + roof_h;
    note(b, "height_from_levels");
  } else {
    h = opt.default_height + roof_h;
    note(b, "default_height");
  }
  if (!length("min_height", min_h)) {
    min_h = count("building:min_level", min_level) ? min_level * opt.level_height : 0;
  }
  if (h > opt.max_height) {
    h = opt.max_height;
    note(b, "height_clamped");
  }
  if (min_h >= h) {
    min_h = 0;
    note(b, "min_height_dropped");
  }
  b.height = h;
  b.min_height = min_h;
  b.roof.height = std::min(roof_h, h - min_h);
  double angle = 0;
  if (length("roof:angle", angle) && angle > 0 && angle < 90) b.roof.angle = angle;
  if (const std::string* d = tags.find("roof:direction")) {
    // degrees clockwise from north, or a compass point (N, NNE, ..., NW)
    static constexpr std::array<std::string_view, 16> points = {"N", "NNE", "NE", "ENE", "E", "ESE", "SE", "SSE",
                                                                "S", "SSW", "SW", "WSW", "W", "WNW", "NW", "NNW"};
    double v = 0;
    bool sus = false;
    if (auto it = std::find(points.begin(), points.end(), trim(*d)); it != points.end()) b.roof.direction = 22.5 * (it - points.begin());
    else if (parse_length(*d, v, sus) && !sus) b.roof.direction = std::fmod(v, 360.0);
    else invalid.add("roof:direction");
  }
  if (const std::string* o = tags.find("roof:orientation")) {
    if (*o == "along" || *o == "across") b.roof.orientation = *o;
    else invalid.add("roof:orientation");
  }
  if (const std::string* c = tags.find("roof:colour")) {
    b.roof.colour = normalise_colour(*c);
    if (b.roof.colour.empty()) invalid.add("roof:colour");
  }
  if (const std::string* shape = tags.find("roof:shape")) {
    b.roof.shape = *shape;
    if (std::find(kRoofShapes.begin(), kRoofShapes.end(), *shape) == kRoofShapes.end()) invalid.add("roof:shape");
  }
}

namespace {

std::string normalise_colour(std::string_view raw) {
  std::string v(trim(raw));
  for (char& ch : v) ch = static_cast<char>(std::tolower(static_cast<unsigned char>(ch)));
  static constexpr std::array<std::pair<std::string_view, std::string_view>, 24> names = {{
      {"black", "#000000"},  {"white", "#ffffff"},  {"grey", "#808080"},   {"gray", "#808080"},
      {"silver", "#c0c0c0"}, {"maroon", "#800000"}, {"red", "#ff0000"},    {"olive", "#808000"},
      {"yellow", "#ffff00"}, {"green", "#008000"},  {"lime", "#00ff00"},   {"teal", "#008080"},
      {"aqua", "#00ffff"},   {"navy", "#000080"},   {"blue", "#0000ff"},   {"purple", "#800080"},
      {"fuchsia", "#ff00ff"}, {"brown", "#a52a2a"}, {"orange", "#ffa500"}, {"beige", "#f5f5dc"},
      {"darkgray", "#a9a9a9"}, {"darkgrey", "#a9a9a9"}, {"lightgrey", "#d3d3d3"}, {"lightgray", "#d3d3d3"}}};
  for (const auto& [name, hex] : names)
    if (v == name) return std::string(hex);
  const auto hex_digits = [&](size_t from) {
    return std::all_of(v.begin() + long(from), v.end(), [](char ch) { return std::isxdigit(static_cast<unsigned char>(ch)); });
  };
  if (v.size() == 7 && v[0] == '#' && hex_digits(1)) return v;
  if (v.size() == 4 && v[0] == '#' && hex_digits(1)) return std::string{'#', v[1], v[1], v[2], v[2], v[3], v[3]};
  return {};
}

}  // namespace
}  // namespace merian
