// Validation of /thumbnail.png query parameters: the rules of docs/server.md
// "Parameters", which the viewer URL follows too (client/src/core/params.js); both
// run tests/data/params/cases.json. Everything is checked before the renderer sees
// it: unknown, repeated or empty names, numbers that are not finite, ranges, calendar
// dates, image size and pixel count. Existence of the tileset and the style is the
// route's business (404 / 400).
#pragma once
#include <map>
#include <optional>
#include <string>
#include <variant>

#include "merian/sun.h"
#include "render/thumbnail.h"

namespace merian::server {

struct ThumbnailLimits {
  int default_size = 512;
  int min_size = 16;
  int max_size = 2048;
  long long max_pixels = 2048LL * 1024;
};

struct ThumbnailQuery {
  std::string tileset;
  std::string style;  // empty: the server's default style
  bool use_bbox = false;
  double bbox[4] = {0, 0, 0, 0};  // west, south, east, north
  render::Camera camera;
  int width = 512, height = 512;
  // `time`: light from the sun at this date/time over the view (NREL SPA),
  // instead of the style's fixed light.direction.
  std::optional<SunTime> sun_time;
};

struct ParamError {
  std::string reason;
};

std::variant<ThumbnailQuery, ParamError> parse_thumbnail_params(
    const std::multimap<std::string, std::string>& params, const ThumbnailLimits& limits);

}  // namespace merian::server
