// NREL Solar Position Algorithm, written from Reda & Andreas, "Solar Position
// Algorithm for Solar Radiation Applications", NREL/TP-560-34302 (rev. 2008),
// sections 3.1-3.15 and tables A4.2 (Earth periodic terms, truncated VSOP87)
// and A4.3 (nutation). JS twin: client/src/core/sun.js.
#include "merian/sun.h"

#include <cmath>
#include <numbers>
#include <regex>

namespace merian {
namespace {

struct Term {
  double a, b, c;  // a cos(b + c·JME)
};
struct Nutation {
  int y[5];
  double a, b, c, d;  // 0.0001″: Δψ (a + b·JCE) sin, Δε (c + d·JCE) cos
};

constexpr Term kL0[] = {
    {175347046, 0, 0}, {3341656, 4.6692568, 6283.07585}, {34894, 4.6261, 12566.1517},
    {3497, 2.7441, 5753.3849}, {3418, 2.8289, 3.5231}, {3136, 3.6277, 77713.7715},
    {2676, 4.4181, 7860.4194}, {2343, 6.1352, 3930.2097}, {1324, 0.7425, 11506.7698},
    {1273, 2.0371, 529.691}, {1199, 1.1096, 1577.3435}, {990, 5.233, 5884.927},
    {902, 2.045, 26.298}, {857, 3.508, 398.149}, {780, 1.179, 5223.694},
    {753, 2.533, 5507.553}, {505, 4.583, 18849.228}, {492, 4.205, 775.523},
    {357, 2.92, 0.067}, {317, 5.849, 11790.629}, {284, 1.899, 796.298},
    {271, 0.315, 10977.079}, {243, 0.345, 5486.778}, {206, 4.806, 2544.314},
    {205, 1.869, 5573.143}, {202, 2.458, 6069.777}, {156, 0.833, 213.299},
    {132, 3.411, 2942.463}, {126, 1.083, 20.775}, {115, 0.645, 0.98},
    {103, 0.636, 4694.003}, {102, 0.976, 15720.839}, {102, 4.267, 7.114},
    {99, 6.21, 2146.17}, {98, 0.68, 155.42}, {86, 5.98, 161000.69}, {85, 1.3, 6275.96},
    {85, 3.67, 71430.7}, {80, 1.81, 17260.15}, {79, 3.04, 12036.46}, {75, 1.76, 5088.63},
    {74, 3.5, 3154.69}, {74, 4.68, 801.82}, {70, 0.83, 9437.76}, {62, 3.98, 8827.39},
    {61, 1.82, 7084.9}, {57, 2.78, 6286.6}, {56, 4.39, 14143.5}, {56, 3.47, 6279.55},
    {52, 0.19, 12139.55}, {52, 1.33, 1748.02}, {51, 0.28, 5856.48}, {49, 0.49, 1194.45},
    {41, 5.37, 8429.24}, {41, 2.4, 19651.05}, {39, 6.17, 10447.39}, {37, 6.04, 10213.29},
    {37, 2.57, 1059.38}, {36, 1.71, 2352.87}, {36, 1.78, 6812.77}, {33, 0.59, 17789.85},
    {30, 0.44, 83996.85}, {30, 2.74, 1349.87}, {25, 3.16, 4690.48},
};
constexpr Term kL1[] = {
    {628331966747, 0, 0}, {206059, 2.678235, 6283.07585}, {4303, 2.6351, 12566.1517},
    {425, 1.59, 3.523}, {119, 5.796, 26.298}, {109, 2.966, 1577.344}, {93, 2.59, 18849.23},
    {72, 1.14, 529.69}, {68, 1.87, 398.15}, {67, 4.41, 5507.55}, {59, 2.89, 5223.69},
    {56, 2.17, 155.42}, {45, 0.4, 796.3}, {36, 0.47, 775.52}, {29, 2.65, 7.11},
    {21, 5.34, 0.98}, {19, 1.85, 5486.78}, {19, 4.97, 213.3}, {17, 2.99, 6275.96},
    {16, 0.03, 2544.31}, {16, 1.43, 2146.17}, {15, 1.21, 10977.08}, {12, 2.83, 1748.02},
    {12, 3.26, 5088.63}, {12, 5.27, 1194.45}, {12, 2.08, 4694}, {11, 0.77, 553.57},
    {10, 1.3, 6286.6}, {10, 4.24, 1349.87}, {9, 2.7, 242.73}, {9, 5.64, 951.72},
    {8, 5.3, 2352.87}, {6, 2.65, 9437.76}, {6, 4.67, 4690.48},
};
constexpr Term kL2[] = {
    {52919, 0, 0}, {8720, 1.0721, 6283.0758}, {309, 0.867, 12566.152}, {27, 0.05, 3.52},
    {16, 5.19, 26.3}, {16, 3.68, 155.42}, {10, 0.76, 18849.23}, {9, 2.06, 77713.77},
    {7, 0.83, 775.52}, {5, 4.66, 1577.34}, {4, 1.03, 7.11}, {4, 3.44, 5573.14},
    {3, 5.14, 796.3}, {3, 6.05, 5507.55}, {3, 1.19, 242.73}, {3, 6.12, 529.69},
    {3, 0.31, 398.15}, {3, 2.28, 553.57}, {2, 4.38, 5223.69}, {2, 3.75, 0.98},
};
constexpr Term kL3[] = {
    {289, 5.844, 6283.076}, {35, 0, 0}, {17, 5.49, 12566.15}, {3, 5.2, 155.42},
    {1, 4.72, 3.52}, {1, 5.3, 18849.23}, {1, 5.97, 242.73},
};
constexpr Term kL4[] = {
    {114, 3.142, 0}, {8, 4.13, 6283.08}, {1, 3.84, 12566.15},
};
constexpr Term kL5[] = {
    {1, 3.14, 0},
};
constexpr Term kB0[] = {
    {280, 3.199, 84334.662}, {102, 5.422, 5507.553}, {80, 3.88, 5223.69},
    {44, 3.7, 2352.87}, {32, 4, 1577.34},
};
constexpr Term kB1[] = {
    {9, 3.9, 5507.55}, {6, 1.73, 5223.69},
};
constexpr Term kR0[] = {
    {100013989, 0, 0}, {1670700, 3.0984635, 6283.07585}, {13956, 3.05525, 12566.1517},
    {3084, 5.1985, 77713.7715}, {1628, 1.1739, 5753.3849}, {1576, 2.8469, 7860.4194},
    {925, 5.453, 11506.77}, {542, 4.564, 3930.21}, {472, 3.661, 5884.927},
    {346, 0.964, 5507.553}, {329, 5.9, 5223.694}, {307, 0.299, 5573.143},
    {243, 4.273, 11790.629}, {212, 5.847, 1577.344}, {186, 5.022, 10977.079},
    {175, 3.012, 18849.228}, {110, 5.055, 5486.778}, {98, 0.89, 6069.78},
    {86, 5.69, 15720.84}, {86, 1.27, 161000.69}, {65, 0.27, 17260.15}, {63, 0.92, 529.69},
    {57, 2.01, 83996.85}, {56, 5.24, 71430.7}, {49, 3.25, 2544.31}, {47, 2.58, 775.52},
    {45, 5.54, 9437.76}, {43, 6.01, 6275.96}, {39, 5.36, 4694}, {38, 2.39, 8827.39},
    {37, 0.83, 19651.05}, {37, 4.9, 12139.55}, {36, 1.67, 12036.46}, {35, 1.84, 2942.46},
    {33, 0.24, 7084.9}, {32, 0.18, 5088.63}, {32, 1.78, 398.15}, {28, 1.21, 6286.6},
    {28, 1.9, 6279.55}, {26, 4.59, 10447.39},
};
constexpr Term kR1[] = {
    {103019, 1.10749, 6283.07585}, {1721, 1.0644, 12566.1517}, {702, 3.142, 0},
    {32, 1.02, 18849.23}, {31, 2.84, 5507.55}, {25, 1.32, 5223.69}, {18, 1.42, 1577.34},
    {10, 5.91, 10977.08}, {9, 1.42, 6275.96}, {9, 0.27, 5486.78},
};
constexpr Term kR2[] = {
    {4359, 5.7846, 6283.0758}, {124, 5.579, 12566.152}, {12, 3.14, 0}, {9, 3.63, 77713.77},
    {6, 1.87, 5573.14}, {3, 5.47, 18849.23},
};
constexpr Term kR3[] = {
    {145, 4.273, 6283.076}, {7, 3.92, 12566.15},
};
constexpr Term kR4[] = {
    {4, 2.56, 6283.08},
};
constexpr Nutation kNutation[] = {
    {{0, 0, 0, 0, 1}, -171996, -174.2, 92025, 8.9},
    {{-2, 0, 0, 2, 2}, -13187, -1.6, 5736, -3.1}, {{0, 0, 0, 2, 2}, -2274, -0.2, 977, -0.5},
    {{0, 0, 0, 0, 2}, 2062, 0.2, -895, 0.5}, {{0, 1, 0, 0, 0}, 1426, -3.4, 54, -0.1},
    {{0, 0, 1, 0, 0}, 712, 0.1, -7, 0}, {{-2, 1, 0, 2, 2}, -517, 1.2, 224, -0.6},
    {{0, 0, 0, 2, 1}, -386, -0.4, 200, 0}, {{0, 0, 1, 2, 2}, -301, 0, 129, -0.1},
    {{-2, -1, 0, 2, 2}, 217, -0.5, -95, 0.3}, {{-2, 0, 1, 0, 0}, -158, 0, 0, 0},
    {{-2, 0, 0, 2, 1}, 129, 0.1, -70, 0}, {{0, 0, -1, 2, 2}, 123, 0, -53, 0},
    {{2, 0, 0, 0, 0}, 63, 0, 0, 0}, {{0, 0, 1, 0, 1}, 63, 0.1, -33, 0},
    {{2, 0, -1, 2, 2}, -59, 0, 26, 0}, {{0, 0, -1, 0, 1}, -58, -0.1, 32, 0},
    {{0, 0, 1, 2, 1}, -51, 0, 27, 0}, {{-2, 0, 2, 0, 0}, 48, 0, 0, 0},
    {{0, 0, -2, 2, 1}, 46, 0, -24, 0}, {{2, 0, 0, 2, 2}, -38, 0, 16, 0},
    {{0, 0, 2, 2, 2}, -31, 0, 13, 0}, {{0, 0, 2, 0, 0}, 29, 0, 0, 0},
    {{-2, 0, 1, 2, 2}, 29, 0, -12, 0}, {{0, 0, 0, 2, 0}, 26, 0, 0, 0},
    {{-2, 0, 0, 2, 0}, -22, 0, 0, 0}, {{0, 0, -1, 2, 1}, 21, 0, -10, 0},
    {{0, 2, 0, 0, 0}, 17, -0.1, 0, 0}, {{2, 0, -1, 0, 1}, 16, 0, -8, 0},
    {{-2, 2, 0, 2, 2}, -16, 0.1, 7, 0}, {{0, 1, 0, 0, 1}, -15, 0, 9, 0},
    {{-2, 0, 1, 0, 1}, -13, 0, 7, 0}, {{0, -1, 0, 0, 1}, -12, 0, 6, 0},
    {{0, 0, 2, -2, 0}, 11, 0, 0, 0}, {{2, 0, -1, 2, 1}, -10, 0, 5, 0},
    {{2, 0, 1, 2, 2}, -8, 0, 3, 0}, {{0, 1, 0, 2, 2}, 7, 0, -3, 0},
    {{-2, 1, 1, 0, 0}, -7, 0, 0, 0}, {{0, -1, 0, 2, 2}, -7, 0, 3, 0},
    {{2, 0, 0, 2, 1}, -7, 0, 3, 0}, {{2, 0, 1, 0, 0}, 6, 0, 0, 0},
    {{-2, 0, 2, 2, 2}, 6, 0, -3, 0}, {{-2, 0, 1, 2, 1}, 6, 0, -3, 0},
    {{2, 0, -2, 0, 1}, -6, 0, 3, 0}, {{2, 0, 0, 0, 1}, -6, 0, 3, 0},
    {{0, -1, 1, 0, 0}, 5, 0, 0, 0}, {{-2, -1, 0, 2, 1}, -5, 0, 3, 0},
    {{-2, 0, 0, 0, 1}, -5, 0, 3, 0}, {{0, 0, 2, 2, 1}, -5, 0, 3, 0},
    {{-2, 0, 2, 0, 1}, 4, 0, 0, 0}, {{-2, 1, 0, 2, 1}, 4, 0, 0, 0},
    {{0, 0, 1, -2, 0}, 4, 0, 0, 0}, {{-1, 0, 1, 0, 0}, -4, 0, 0, 0},
    {{-2, 1, 0, 0, 0}, -4, 0, 0, 0}, {{1, 0, 0, 0, 0}, -4, 0, 0, 0},
    {{0, 0, 1, 2, 0}, 3, 0, 0, 0}, {{0, 0, -2, 2, 2}, -3, 0, 0, 0},
    {{-1, -1, 1, 0, 0}, -3, 0, 0, 0}, {{0, 1, 1, 0, 0}, -3, 0, 0, 0},
    {{0, -1, 1, 2, 2}, -3, 0, 0, 0}, {{2, -1, -1, 2, 2}, -3, 0, 0, 0},
    {{0, 0, 3, 2, 2}, -3, 0, 0, 0}, {{2, -1, 0, 2, 2}, -3, 0, 0, 0},
};

constexpr double kRad = std::numbers::pi / 180, kDeg = 180 / std::numbers::pi;

template <std::size_t N>
double sum_terms(const Term (&t)[N], double jme) {
  double s = 0;
  for (const auto& r : t) s += r.a * std::cos(r.b + r.c * jme);
  return s;
}

double limit360(double d) {
  const double r = std::fmod(d, 360.0);
  return r < 0 ? r + 360 : r;
}

double poly_jme(std::initializer_list<double> sums, double jme) {
  double total = 0, p = 1;
  for (double s : sums) {
    total += s * p;
    p *= jme;
  }
  return total / 1e8;
}

}  // namespace

double julian_day(int year, int month, double day) {
  int y = year, m = month;
  if (m <= 2) {
    y -= 1;
    m += 12;
  }
  double jd = std::trunc(365.25 * (y + 4716)) + std::trunc(30.6001 * (m + 1)) + day - 1524.5;
  if (jd > 2299160) {  // Gregorian calendar
    const double a = std::trunc(y / 100.0);
    jd += 2 - a + std::trunc(a / 4);
  }
  return jd;
}

double estimate_delta_t(double year) {
  if (year < 1986) return 57;
  const double t = year - 2000;
  if (year < 2005)
    return 63.86 + 0.3345 * t - 0.060374 * t * t + 0.0017275 * t * t * t + 0.000651814 * std::pow(t, 4) +
           0.00002373599 * std::pow(t, 5);
  if (year < 2050) return 62.92 + 0.32217 * t + 0.005589 * t * t;
  const double u = (year - 1820) / 100;
  return -20 + 32 * u * u - 0.5628 * (2150 - year);
}

SunPosition sun_position(const SunTime& t, const SunPlace& p) {
  SunPosition s;
  s.jd = julian_day(t.year, t.month, t.day + (t.hour - t.timezone + t.minute / 60.0 + t.second / 3600.0) / 24.0);
  const double delta_t = p.delta_t ? *p.delta_t : estimate_delta_t(t.year + (t.month - 0.5) / 12);
  s.jde = s.jd + delta_t / 86400;
  const double jc = (s.jd - 2451545) / 36525, jce = (s.jde - 2451545) / 36525, jme = jce / 10;

  // 3.2-3.3 heliocentric → geocentric
  s.L = limit360(poly_jme({sum_terms(kL0, jme), sum_terms(kL1, jme), sum_terms(kL2, jme), sum_terms(kL3, jme),
                           sum_terms(kL4, jme), sum_terms(kL5, jme)}, jme) * kDeg);
  s.B = poly_jme({sum_terms(kB0, jme), sum_terms(kB1, jme)}, jme) * kDeg;
  s.R = poly_jme({sum_terms(kR0, jme), sum_terms(kR1, jme), sum_terms(kR2, jme), sum_terms(kR3, jme),
                  sum_terms(kR4, jme)}, jme);
  s.theta = limit360(s.L + 180);
  s.beta = -s.B;

  // 3.4 nutation in longitude and obliquity
  const double j2 = jce * jce, j3 = j2 * jce;
  const double x[5] = {297.85036 + 445267.11148 * jce - 0.0019142 * j2 + j3 / 189474,
                       357.52772 + 35999.05034 * jce - 0.0001603 * j2 - j3 / 300000,
                       134.96298 + 477198.867398 * jce + 0.0086972 * j2 + j3 / 56250,
                       93.27191 + 483202.017538 * jce - 0.0036825 * j2 + j3 / 327270,
                       125.04452 - 1934.136261 * jce + 0.0020708 * j2 + j3 / 450000};
  for (const auto& r : kNutation) {
    double arg = 0;
    for (int i = 0; i < 5; ++i) arg += x[i] * r.y[i];
    arg *= kRad;
    s.dpsi += (r.a + r.b * jce) * std::sin(arg);
    s.deps += (r.c + r.d * jce) * std::cos(arg);
  }
  s.dpsi /= 36000000;
  s.deps /= 36000000;

  // 3.5 true obliquity of the ecliptic (Horner in U = JME/10)
  const double u = jme / 10;
  const double c[] = {84381.448, -4680.93, -1.55, 1999.25, -51.38, -249.67, -39.05, 7.12, 27.87, 5.79, 2.45};
  double eps0 = 0;
  for (int i = 10; i >= 0; --i) eps0 = eps0 * u + c[i];
  s.epsilon = eps0 / 3600 + s.deps;

  // 3.6-3.8 aberration, apparent longitude, apparent sidereal time
  s.lambda = s.theta + s.dpsi - 20.4898 / (3600 * s.R);
  const double nu0 = limit360(280.46061837 + 360.98564736629 * (s.jd - 2451545) + 0.000387933 * jc * jc -
                              jc * jc * jc / 38710000);
  s.nu = nu0 + s.dpsi * std::cos(s.epsilon * kRad);

  // 3.9-3.11 right ascension, declination, hour angle
  const double lr = s.lambda * kRad, er = s.epsilon * kRad, br = s.beta * kRad;
  s.alpha = limit360(std::atan2(std::sin(lr) * std::cos(er) - std::tan(br) * std::sin(er), std::cos(lr)) * kDeg);
  s.delta = std::asin(std::sin(br) * std::cos(er) + std::cos(br) * std::sin(er) * std::sin(lr)) * kDeg;
  s.H = limit360(s.nu + p.lon - s.alpha);

  // 3.12 topocentric parallax
  const double xi = 8.794 / (3600 * s.R) * kRad, phi = p.lat * kRad;
  const double uu = std::atan(0.99664719 * std::tan(phi));
  const double xx = std::cos(uu) + p.elevation / 6378140 * std::cos(phi);
  const double yy = 0.99664719 * std::sin(uu) + p.elevation / 6378140 * std::sin(phi);
  const double hr = s.H * kRad, dr = s.delta * kRad;
  const double dalpha = std::atan2(-xx * std::sin(xi) * std::sin(hr), std::cos(dr) - xx * std::sin(xi) * std::cos(hr));
  const double dp = std::atan2((std::sin(dr) - yy * std::sin(xi)) * std::cos(dalpha),
                               std::cos(dr) - xx * std::sin(xi) * std::cos(hr));
  const double hp = hr - dalpha;
  s.alpha_prime = s.alpha + dalpha * kDeg;
  s.delta_prime = dp * kDeg;
  s.H_prime = hp * kDeg;

  // 3.13-3.14 elevation with refraction above the refraction horizon (0.8333°:
  // the sun's radius plus the refraction at the horizon)
  s.e0 = std::asin(std::sin(phi) * std::sin(dp) + std::cos(phi) * std::cos(dp) * std::cos(hp)) * kDeg;
  if (s.e0 >= -0.8333)
    s.de = (p.pressure / 1010) * (283 / (273 + p.temperature)) * 1.02 /
           (60 * std::tan((s.e0 + 10.3 / (s.e0 + 5.11)) * kRad));
  s.elevation = s.e0 + s.de;
  s.zenith = 90 - s.elevation;

  // 3.15 azimuth: Γ from south, +180 → from north, clockwise
  const double gamma = std::atan2(std::sin(hp), std::cos(hp) * std::sin(phi) - std::tan(dp) * std::cos(phi)) * kDeg;
  s.azimuth = limit360(gamma + 180);
  return s;
}

std::array<double, 3> sun_direction_enu(double azimuth_deg, double elevation_deg) {
  const double a = azimuth_deg * kRad, e = elevation_deg * kRad;
  return {std::sin(a) * std::cos(e), std::cos(a) * std::cos(e), std::sin(e)};
}

std::variant<SunTime, std::string> read_date_time(const std::string& text) {
  static const std::regex re(R"(^\s*(\d{4})-(\d\d)-(\d\d)[T ](\d\d):(\d\d)(?::(\d\d(?:\.\d+)?))?(Z|[+-]\d\d:?\d\d)?\s*$)");
  std::smatch m;
  if (!std::regex_match(text, m, re)) return std::string("must be YYYY-MM-DDTHH:MM[:SS][Z|±HH:MM]");
  const std::string bad = "is not a real date and time: ";
  SunTime t;
  t.year = std::stoi(m[1]);
  t.month = std::stoi(m[2]);
  t.day = std::stoi(m[3]);
  t.hour = std::stoi(m[4]);
  t.minute = std::stoi(m[5]);
  t.second = m[6].matched ? std::stod(m[6]) : 0;
  int offset_minutes = 0;
  if (m[7].matched && m[7] != "Z") {
    std::string tz = m[7];
    const double sign = tz[0] == '-' ? -1 : 1;
    tz.erase(0, 1);
    if (auto colon = tz.find(':'); colon != std::string::npos) tz.erase(colon, 1);
    offset_minutes = std::stoi(tz.substr(2));
    t.timezone = sign * (std::stoi(tz.substr(0, 2)) + offset_minutes / 60.0);
  }
  if (t.month < 1 || t.month > 12) return bad + "month " + m[2].str() + " does not exist";
  const bool leap = t.year % 4 == 0 && (t.year % 100 != 0 || t.year % 400 == 0);
  static const int days[12] = {31, 28, 31, 30, 31, 30, 31, 31, 30, 31, 30, 31};
  const int month_days = days[t.month - 1] + (t.month == 2 && leap ? 1 : 0);
  if (t.day < 1 || t.day > month_days)
    return bad + "day " + m[3].str() + " does not exist in " + m[1].str() + "-" + m[2].str();
  if (t.hour > 24 || (t.hour == 24 && (t.minute > 0 || t.second > 0)))
    return bad + "hour " + m[4].str() + " does not exist (24 only as 24:00:00)";
  if (t.minute > 59) return bad + "minute " + m[5].str() + " does not exist";
  if (t.second >= 61) return bad + "second " + m[6].str() + " does not exist";  // 60: a leap second
  if (offset_minutes > 59 || std::abs(t.timezone) > 14)  // no zone is further than UTC±14
    return bad + "UTC offset " + m[7].str() + " does not exist (±14:00 at most)";
  return t;
}

std::optional<SunTime> parse_date_time(const std::string& text) {
  auto r = read_date_time(text);
  if (auto* t = std::get_if<SunTime>(&r)) return *t;
  return std::nullopt;
}

}  // namespace merian
