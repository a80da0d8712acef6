#include "http/thumbnail_params.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <regex>
#include <sstream>
#include <vector>

namespace merian::server {
namespace {

struct Number {
  const char* name;
  double lo, hi;
};

// In the order the rules check them (the first failing one is reported); the same
// table as client/src/core/params.js less the viewer's maxSse.
constexpr Number kNumbers[] = {{"lon", -180, 180}, {"lat", -90, 90},   {"height", -1000, 1e7},
                               {"heading", -360, 360}, {"pitch", -90, 90}, {"fov", 1, 150}};
constexpr const char* kKnown[] = {"tileset", "style", "lon", "lat", "height", "heading", "pitch",
                                  "fov",     "bbox",  "w",   "h",   "time"};

// A decimal number as the spec writes it (no sign '+', no hex, no spaces).
bool parse_number(const std::string& v, double& out) {
  static const std::regex re(R"(^-?(\d+\.?\d*|\.\d+)([eE][+-]?\d+)?$)");
  if (!std::regex_match(v, re)) return false;
  auto [p, ec] = std::from_chars(v.data(), v.data() + v.size(), out);
  return ec == std::errc() && p == v.data() + v.size() && std::isfinite(out);
}

// Bounds print as the JS side prints them: integers without a fraction or exponent.
std::string fmt(double x) {
  if (x == std::floor(x) && std::abs(x) < 1e15) return std::to_string(static_cast<long long>(x));
  std::ostringstream s;
  s << x;
  return s.str();
}

}  // namespace

std::variant<ThumbnailQuery, ParamError> parse_thumbnail_params(
    const std::multimap<std::string, std::string>& params, const ThumbnailLimits& limits) {
  auto err = [](std::string why) { return ParamError{std::move(why)}; };
  auto known = [](const std::string& k) { return std::find(std::begin(kKnown), std::end(kKnown), k) != std::end(kKnown); };

  // The multimap is sorted by name: its first unknown name is the smallest one.
  for (auto& [k, v] : params) {
    if (!known(k)) {
      std::string hint = (k == "width") ? " (the image size is w and h; height is the camera's)" : "";
      return err("unknown parameter '" + k + "'" + hint);
    }
  }
  for (const char* k : kKnown)
    if (params.count(k) > 1) return err("parameter '" + std::string(k) + "' given more than once");
  auto get = [&](const std::string& k) -> const std::string* {
    auto it = params.find(k);
    return it == params.end() ? nullptr : &it->second;
  };
  for (const char* k : kKnown)
    if (auto v = get(k); v && v->empty()) return err("parameter '" + std::string(k) + "' is empty");

  ThumbnailQuery q;
  q.width = q.height = limits.default_size;
  const std::string* tileset = get("tileset");
  if (!tileset) return err("parameter 'tileset' is required");
  static const std::regex name_re(R"(^[A-Za-z0-9_-][A-Za-z0-9_.-]*$)");
  for (const char* k : {"tileset", "style"})
    if (auto v = get(k); v && !std::regex_match(*v, name_re))
      return err("parameter '" + std::string(k) + "' must be a plain name (letters, digits, _ . -), got '" + *v + "'");
  q.tileset = *tileset;
  if (auto s = get("style")) q.style = *s;

  // Numbers: finite and in range.
  std::map<std::string, double> num;
  for (const Number& n : kNumbers) {
    const std::string* v = get(n.name);
    if (!v) continue;
    const std::string name = n.name;
    double x = 0;
    if (!parse_number(*v, x)) return err("parameter '" + name + "' must be a finite number, got '" + *v + "'");
    if (x < n.lo || x > n.hi)
      return err("parameter '" + name + "' must be in [" + fmt(n.lo) + ", " + fmt(n.hi) + "], got " + *v);
    num[name] = x;
  }

  const std::string* bbox = get("bbox");
  bool any_camera = num.count("lon") || num.count("lat") || num.count("height") || num.count("heading") ||
                    num.count("pitch");
  if (bbox) {
    if (any_camera) return err("give either bbox or lon/lat/height/heading/pitch, not both");
    double b[4];
    size_t start = 0;
    for (int i = 0; i < 4; ++i) {
      size_t end = bbox->find(',', start);
      if ((i < 3) == (end == std::string::npos))
        return err("parameter 'bbox' must be west,south,east,north, got '" + *bbox + "'");
      std::string part = bbox->substr(start, end == std::string::npos ? std::string::npos : end - start);
      if (!parse_number(part, b[i]))
        return err("parameter 'bbox' must hold four finite numbers, got '" + *bbox + "'");
      start = end + 1;
    }
    if (b[0] < -180 || b[2] > 180 || b[1] < -90 || b[3] > 90)
      return err("parameter 'bbox' lies outside lon [-180, 180] / lat [-90, 90]");
    if (!(b[0] < b[2]) || !(b[1] < b[3])) return err("parameter 'bbox' needs west < east and south < north");
    q.use_bbox = true;
    for (int i = 0; i < 4; ++i) q.bbox[i] = b[i];
  } else if (!any_camera) {
    return err("give a camera (lon, lat and height) or bbox");
  } else {
    for (const char* need : {"lon", "lat", "height"})
      if (!num.count(need))
        return err("parameter '" + std::string(need) + "' is required for a camera (lon, lat and height)");
    q.camera.lon = num["lon"];
    q.camera.lat = num["lat"];
    q.camera.height = num["height"];
    if (num.count("heading")) q.camera.heading = num["heading"];
    if (num.count("pitch")) q.camera.pitch = num["pitch"];
  }
  if (num.count("fov")) q.camera.fov = num["fov"];
  if (auto t = get("time")) {
    auto read = read_date_time(*t);
    if (auto* why = std::get_if<std::string>(&read)) return err("parameter 'time' " + *why + ", got '" + *t + "'");
    q.sun_time = std::get<SunTime>(read);
  }

  static const std::regex integer_re(R"(^-?\d{1,9}$)");
  for (auto [name, field] : {std::pair{"w", &q.width}, std::pair{"h", &q.height}}) {
    const std::string* v = get(name);
    if (!v) continue;
    if (!std::regex_match(*v, integer_re))
      return err("parameter '" + std::string(name) + "' must be an integer, got '" + *v + "'");
    const int x = std::stoi(*v);
    if (x < limits.min_size || x > limits.max_size)
      return err("parameter '" + std::string(name) + "' must be in [" + std::to_string(limits.min_size) + ", " +
                 std::to_string(limits.max_size) + "], got " + *v);
    *field = x;
  }
  if (static_cast<long long>(q.width) * q.height > limits.max_pixels)
    return err("image of " + std::to_string(q.width) + "x" + std::to_string(q.height) + " exceeds " +
               std::to_string(limits.max_pixels) + " pixels");
  return q;
}

}  // namespace merian::server
