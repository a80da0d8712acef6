#include "http/thumbnail_params.h"

#include <charconv>
#include <cmath>
#include <set>
#include <sstream>

namespace merian::server {
namespace {

struct Range {
  double lo, hi;
};

// Image size is w/h (as in the viewer URL): `height` is the camera's height.
const std::map<std::string, Range>& numeric_params() {
  static const std::map<std::string, Range> r = {
      {"lon", {-180, 180}},      {"lat", {-90, 90}},     {"height", {-1000, 1e7}},
      {"heading", {-360, 360}},  {"pitch", {-90, 90}},   {"fov", {1, 150}},
  };
  return r;
}

bool parse_number(const std::string& v, double& out) {
  if (v.empty()) return false;
  auto [p, ec] = std::from_chars(v.data(), v.data() + v.size(), out);
  return ec == std::errc() && p == v.data() + v.size() && std::isfinite(out);
}

std::string fmt(double x) {
  std::ostringstream s;
  s << x;
  return s.str();
}

}  // namespace

std::variant<ThumbnailQuery, ParamError> parse_thumbnail_params(
    const std::multimap<std::string, std::string>& params, const ThumbnailLimits& limits) {
  static const std::set<std::string> known = {"tileset", "lon", "lat", "height", "heading", "pitch",
                                              "fov",     "bbox", "w",  "h",      "style", "time"};
  auto err = [](std::string why) { return ParamError{std::move(why)}; };

  for (auto& [k, v] : params) {
    if (!known.count(k)) {
      std::string hint = (k == "width") ? " (the image size is w and h; height is the camera's)" : "";
      return err("unknown parameter '" + k + "'" + hint);
    }
    if (params.count(k) > 1) return err("parameter '" + k + "' given more than once");
  }
  auto get = [&](const std::string& k) -> const std::string* {
    auto it = params.find(k);
    return it == params.end() ? nullptr : &it->second;
  };

  ThumbnailQuery q;
  q.width = q.height = limits.default_size;
  const std::string* tileset = get("tileset");
  if (!tileset || tileset->empty()) return err("parameter 'tileset' is required");
  q.tileset = *tileset;
  if (auto s = get("style")) {
    if (s->empty()) return err("parameter 'style' is empty");
    q.style = *s;
  }

  // Numbers: finite and in range.
  std::map<std::string, double> num;
  for (auto& [name, range] : numeric_params()) {
    const std::string* v = get(name);
    if (!v) continue;
    double x = 0;
    if (!parse_number(*v, x)) return err("parameter '" + name + "' must be a finite number, got '" + *v + "'");
    if (x < range.lo || x > range.hi)
      return err("parameter '" + name + "' must be in [" + fmt(range.lo) + ", " + fmt(range.hi) + "], got " + *v);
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
  } else {
    for (const char* need : {"lon", "lat", "height"})
      if (!num.count(need)) return err("parameter '" + std::string(need) + "' is required (or give bbox)");
    q.camera.lon = num["lon"];
    q.camera.lat = num["lat"];
    q.camera.height = num["height"];
    if (num.count("heading")) q.camera.heading = num["heading"];
    if (num.count("pitch")) q.camera.pitch = num["pitch"];
  }
  if (num.count("fov")) q.camera.fov = num["fov"];
  if (auto t = get("time")) {
    q.sun_time = parse_date_time(*t);
    if (!q.sun_time)
      return err("parameter 'time' must be YYYY-MM-DDTHH:MM[:SS][Z|+HH:MM], got '" + *t + "'");
  }

  for (auto [name, field] : {std::pair{"w", &q.width}, std::pair{"h", &q.height}}) {
    const std::string* v = get(name);
    if (!v) continue;
    int x = 0;
    auto [p, ec] = std::from_chars(v->data(), v->data() + v->size(), x);
    if (v->empty() || ec != std::errc() || p != v->data() + v->size())
      return err("parameter '" + std::string(name) + "' must be an integer, got '" + *v + "'");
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
