// Solar position (NREL SPA: Reda & Andreas, NREL/TP-560-34302, 2003/2008),
// stated uncertainty ±0.0003° for years -2000..6000. One implementation for
// the tiler and the server's thumbnail endpoint; client/src/core/sun.js is its
// JS twin (the two are tested against each other).
#pragma once
#include <array>
#include <optional>
#include <string>
#include <variant>

namespace merian {

// Local clock time; `timezone` is the offset from UT in hours (-7 for UT-7).
struct SunTime {
  int year = 2000, month = 1, day = 1, hour = 12, minute = 0;
  double second = 0, timezone = 0;
};

struct SunPlace {
  double lat = 0, lon = 0;       // degrees, east positive
  double elevation = 0;          // metres
  double pressure = 1013.25;     // mbar, for refraction
  double temperature = 15;       // °C, for refraction
  std::optional<double> delta_t; // TT - UT seconds; estimated from the year if absent
};

// Degrees (azimuth clockwise from north), plus the report's intermediates so
// that tests can check each step against its worked example.
struct SunPosition {
  double jd = 0, jde = 0, L = 0, B = 0, R = 0, theta = 0, beta = 0, dpsi = 0, deps = 0,
         epsilon = 0, lambda = 0, nu = 0, alpha = 0, delta = 0, H = 0, alpha_prime = 0,
         delta_prime = 0, H_prime = 0, e0 = 0, de = 0;
  double elevation = 0, zenith = 0, azimuth = 0;
};

// Julian day of a UT instant; `day` may carry the day's fraction (SPA 3.1.1).
double julian_day(int year, int month, double day);
// ΔT estimate (Espenak & Meeus polynomials), seconds.
double estimate_delta_t(double year);
SunPosition sun_position(const SunTime& t, const SunPlace& p);
// Unit vector towards the sun in local east-north-up.
std::array<double, 3> sun_direction_enu(double azimuth_deg, double elevation_deg);
// "YYYY-MM-DDTHH:MM[:SS[.s]][Z|±HH[:]MM]" (ISO 8601, no offset: UTC) → SunTime, or
// why not, phrased to follow a parameter name ("must be …" or "is not a real date
// and time: day 31 does not exist in 2026-02"). Calendar dates are checked (Gregorian
// leap years); 24:00:00 is the end of a day; offsets lie within ±14:00. The rule of
// docs/server.md "Parameters", shared with client/src/core/sun.js readDateTime.
std::variant<SunTime, std::string> read_date_time(const std::string& s);
// read_date_time's value, or nullopt.
std::optional<SunTime> parse_date_time(const std::string& s);

}  // namespace merian
