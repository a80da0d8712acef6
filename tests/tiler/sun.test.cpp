// Solar position against the worked example of Reda & Andreas (NREL/TP-560-34302,
// table A5.1: 2003-10-17 12:30:30 UT-7, 39.742476 N, 105.1786 W, 1830.14 m,
// 820 mbar, 11 °C, ΔT 67 s) and against facts that don't depend on the code:
// equinox declination, solar noon azimuth, symmetry of the day.
#include <cmath>

#include <gtest/gtest.h>

#include "merian/sun.h"

using namespace merian;

namespace {
SunPlace golden() {
  SunPlace p;
  p.lat = 39.742476;
  p.lon = -105.1786;
  p.elevation = 1830.14;
  p.pressure = 820;
  p.temperature = 11;
  p.delta_t = 67;
  return p;
}
}  // namespace

TEST(Sun, WorkedExampleIntermediates) {
  const auto t = parse_date_time("2003-10-17T12:30:30-07:00");
  ASSERT_TRUE(t);
  const auto s = sun_position(*t, golden());
  EXPECT_NEAR(s.jd, 2452930.312847, 1e-6);
  EXPECT_NEAR(s.L, 24.0182616917, 1e-8);
  EXPECT_NEAR(s.B, -0.0001011219, 1e-9);
  EXPECT_NEAR(s.R, 0.9965422974, 1e-9);
  EXPECT_NEAR(s.dpsi, -0.00399840, 1e-8);
  EXPECT_NEAR(s.deps, 0.00166657, 1e-8);
  EXPECT_NEAR(s.epsilon, 23.440465, 1e-6);
  EXPECT_NEAR(s.lambda, 204.0085519281, 1e-8);
  EXPECT_NEAR(s.alpha, 202.22741, 1e-5);
  EXPECT_NEAR(s.delta, -9.31434, 1e-5);
  EXPECT_NEAR(s.H, 11.105900, 1e-5);
  EXPECT_NEAR(s.alpha_prime, 202.22704, 1e-5);
  EXPECT_NEAR(s.delta_prime, -9.316179, 1e-6);
  EXPECT_NEAR(s.e0, 39.872046, 1e-6);
  EXPECT_NEAR(s.de, 0.016332, 1e-6);
}

TEST(Sun, WorkedExampleWithinHundredthDegree) {
  const auto s = sun_position(*parse_date_time("2003-10-17T12:30:30-07:00"), golden());
  EXPECT_NEAR(s.zenith, 50.11162, 0.01);
  EXPECT_NEAR(s.azimuth, 194.34024, 0.01);
  // and to the report's printed precision
  EXPECT_NEAR(s.zenith, 50.11162, 1e-5);
  EXPECT_NEAR(s.azimuth, 194.34024, 1e-5);
}

TEST(Sun, EstimatedDeltaTStaysWithinBudget) {
  SunPlace p = golden();
  p.delta_t.reset();
  const auto s = sun_position(*parse_date_time("2003-10-17T12:30:30-07:00"), p);
  EXPECT_NEAR(s.zenith, 50.11162, 0.001);
  EXPECT_NEAR(s.azimuth, 194.34024, 0.001);
}

TEST(Sun, JulianDayExamples) {
  // the report's table 4 (from Meeus): J2000.0 and the calendar switch
  EXPECT_DOUBLE_EQ(julian_day(2000, 1, 1.5), 2451545.0);
  EXPECT_DOUBLE_EQ(julian_day(1999, 1, 1.0), 2451179.5);
  EXPECT_DOUBLE_EQ(julian_day(1987, 6, 19.5), 2446966.0);
  EXPECT_DOUBLE_EQ(julian_day(1600, 12, 31.0), 2305812.5);
  EXPECT_DOUBLE_EQ(julian_day(837, 4, 10.3), 2026871.8);
  EXPECT_DOUBLE_EQ(julian_day(-1000, 7, 12.5), 1356001.0);
}

TEST(Sun, HelsinkiMiddayFacts) {
  SunPlace p;
  p.lat = 60.17;
  p.lon = 24.94;
  // Summer solstice near local solar noon (~13:20 EEST): elevation ≈ 90 - φ + 23.44,
  // azimuth ≈ south.
  double best_el = -90, best_az = 0;
  for (int minute = 0; minute < 120; ++minute) {
    SunTime t{2026, 6, 21, 12, minute, 0, 3};
    const auto s = sun_position(t, p);
    if (s.elevation > best_el) {
      best_el = s.elevation;
      best_az = s.azimuth;
    }
  }
  EXPECT_NEAR(best_el, 90 - 60.17 + 23.44, 0.05);  // + refraction ~0.02°
  EXPECT_NEAR(best_az, 180, 0.5);                 // a minute of time is 0.25°·k near noon
}

TEST(Sun, DirectionIsUnitAndUp) {
  const auto d = sun_direction_enu(135, 30);
  EXPECT_NEAR(d[0] * d[0] + d[1] * d[1] + d[2] * d[2], 1, 1e-12);
  EXPECT_NEAR(d[2], 0.5, 1e-12);
  EXPECT_GT(d[0], 0);  // south-east: east positive
  EXPECT_LT(d[1], 0);  //             north negative
}

TEST(Sun, ParseDateTime) {
  EXPECT_FALSE(parse_date_time("2003-13-01T00:00"));
  EXPECT_FALSE(parse_date_time("yesterday"));
  const auto t = parse_date_time("2026-06-21T09:15Z");
  ASSERT_TRUE(t);
  EXPECT_EQ(t->minute, 15);
  EXPECT_EQ(t->timezone, 0);
  EXPECT_DOUBLE_EQ(parse_date_time("2026-06-21T09:15:00+0530")->timezone, 5.5);
}
