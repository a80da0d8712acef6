// merian-sun: solar positions for a JSON array of cases on stdin
// ([{date: "2003-10-17T12:30:30-07:00", lat, lon, elevation?, pressure?,
// temperature?, delta_t?}]) → JSON array of {zenith, azimuth, elevation, ...}
// on stdout. Lets tests/client/sun.test.mjs hold the C++ and JS twins against
// each other, and scripts pick a sun for a date. The cases are its arguments:
// bad ones exit with kExitArgs.
#include <iostream>

#include <nlohmann/json.hpp>

#include "merian/exit_codes.h"
#include "merian/sun.h"

int main() {
  using nlohmann::json;
  json in;
  try {
    in = json::parse(std::cin);
  } catch (const std::exception& e) {
    std::cerr << "merian-sun: stdin is not JSON: " << e.what() << "\n";
    return merian::kExitArgs;
  }
  if (!in.is_array()) {
    std::cerr << "merian-sun: expected a JSON array of cases\n";
    return merian::kExitArgs;
  }
  json out = json::array();
  for (std::size_t i = 0; i < in.size(); ++i) {
    const json& c = in[i];
    const auto t = c.contains("date") && c["date"].is_string() ? merian::parse_date_time(c["date"]) : std::nullopt;
    if (!t || !c.contains("lat") || !c.contains("lon")) {
      std::cerr << "merian-sun: case " << i << ": needs date (ISO 8601), lat, lon\n";
      return merian::kExitArgs;
    }
    merian::SunPlace p;
    p.lat = c["lat"];
    p.lon = c["lon"];
    p.elevation = c.value("elevation", 0.0);
    p.pressure = c.value("pressure", 1013.25);
    p.temperature = c.value("temperature", 15.0);
    if (c.contains("delta_t")) p.delta_t = c["delta_t"].get<double>();
    const auto s = merian::sun_position(*t, p);
    out.push_back({{"jd", s.jd}, {"L", s.L}, {"B", s.B}, {"R", s.R}, {"dpsi", s.dpsi}, {"deps", s.deps},
                   {"epsilon", s.epsilon}, {"alpha", s.alpha}, {"delta", s.delta}, {"H", s.H},
                   {"zenith", s.zenith}, {"azimuth", s.azimuth}, {"elevation", s.elevation}});
  }
  std::cout.precision(17);
  std::cout << out.dump() << "\n";
  return 0;
}
