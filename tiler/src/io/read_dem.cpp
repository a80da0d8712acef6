// Stage 4b of pipeline.h: the ground from DEMs (docs/tile-format.md "Ground").
// Any GDAL raster (GeoTIFF, SRTM .hgt, /vsizip/...) in any CRS: each node of a
// regular grid of the root frame is taken back to WGS84 (GeographicLib
// LocalCartesian), into the DEM's CRS (OGR coordinate transformation, PROJ)
// and sampled bilinearly between the DEM's pixel centres. The first DEM given
// that has data at a node gives its height; nodes without any are filled
// from their measured neighbours, so the surface is continuous everywhere.
#include <GeographicLib/LocalCartesian.hpp>
#include <gdal_priv.h>
#include <ogr_spatialref.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <mutex>

#include "merian/pipeline.h"

namespace merian {
namespace {

constexpr long kMaxNodes = 16L * 1024 * 1024;  // a 4096 × 4096 grid; a finer spacing is coarsened

struct Raster {
  std::string path;
  double gt[6] = {0}, inv[6] = {0};
  int width = 0, height = 0;
  int wx = 0, wy = 0, ww = 0, wh = 0;  // the window read (pixels)
  std::vector<float> values;           // ww × wh, NaN = nodata
  std::unique_ptr<OGRCoordinateTransformation> to_dem;
  double pixel_m = 0;                  // ground size of a pixel (smaller side), metres
};

std::string gdal_error() {
  const char* m = CPLGetLastErrorMsg();
  return m && *m ? std::string(" (GDAL: ") + m + ")" : std::string();
}

// Bilinear between the four pixel centres around DEM coordinates (X, Y);
// nodata corners are left out and the others' weights renormalised; NaN if
// none has data or the point is outside the window.
double sample(const Raster& r, double X, double Y) {
  const double px = r.inv[0] + r.inv[1] * X + r.inv[2] * Y - 0.5 - r.wx;
  const double py = r.inv[3] + r.inv[4] * X + r.inv[5] * Y - 0.5 - r.wy;
  if (!(px >= -0.5 && py >= -0.5 && px <= r.ww - 0.5 && py <= r.wh - 0.5)) return NAN;
  const int i = std::clamp(int(std::floor(px)), 0, std::max(0, r.ww - 2));
  const int j = std::clamp(int(std::floor(py)), 0, std::max(0, r.wh - 2));
  const double fu = std::clamp(px - i, 0.0, 1.0), fv = std::clamp(py - j, 0.0, 1.0);
  double sum = 0, wsum = 0;
  for (int dj = 0; dj < 2; ++dj)
    for (int di = 0; di < 2; ++di) {
      const int ii = std::min(i + di, r.ww - 1), jj = std::min(j + dj, r.wh - 1);
      const float v = r.values[std::size_t(jj) * r.ww + ii];
      const double w = (di ? fu : 1 - fu) * (dj ? fv : 1 - fv);
      if (std::isnan(v) || w <= 0) continue;
      sum += w * v, wsum += w;
    }
  return wsum > 0 ? sum / wsum : NAN;
}

Result<Raster> open_raster(const std::string& path, const Frame& frame, const Box& extent) {
  using R = Result<Raster>;
  Raster r;
  r.path = path;
  std::unique_ptr<GDALDataset> ds(GDALDataset::Open(path.c_str(), GDAL_OF_RASTER | GDAL_OF_READONLY));
  if (!ds) return R::failure(path + ": cannot open as a raster" + gdal_error());
  if (ds->GetRasterCount() < 1) return R::failure(path + ": the raster has no band");
  if (ds->GetGeoTransform(r.gt) != CE_None) return R::failure(path + ": the raster has no georeferencing");
  if (!GDALInvGeoTransform(r.gt, r.inv)) return R::failure(path + ": the raster's geotransform cannot be inverted");
  r.width = ds->GetRasterXSize(), r.height = ds->GetRasterYSize();
  OGRSpatialReference wgs84, dem;
  wgs84.SetWellKnownGeogCS("WGS84");
  wgs84.SetAxisMappingStrategy(OAMS_TRADITIONAL_GIS_ORDER);
  const OGRSpatialReference* srs = ds->GetSpatialRef();
  if (!srs) return R::failure(path + ": the raster has no CRS");
  dem = *srs;
  dem.SetAxisMappingStrategy(OAMS_TRADITIONAL_GIS_ORDER);
  r.to_dem.reset(OGRCreateCoordinateTransformation(&wgs84, &dem));
  if (!r.to_dem) return R::failure(path + ": no transformation from WGS84 to the raster's CRS" + gdal_error());

  // the extent's outline (root frame) in the DEM's pixels: the window to read
  const GeographicLib::LocalCartesian lc(frame.lat0, frame.lon0, frame.h0, GeographicLib::Geocentric::WGS84());
  double plo = 1e300, phi = -1e300, llo = 1e300, lhi = -1e300;
  constexpr int kSteps = 16;
  for (int k = 0; k <= 4 * kSteps; ++k) {
    const int side = std::min(k / kSteps, 3);
    const double t = double(k - side * kSteps) / kSteps;
    const double x = side == 0 ? extent.lo.x + t * (extent.hi.x - extent.lo.x) : side == 1 ? extent.hi.x
                   : side == 2 ? extent.hi.x - t * (extent.hi.x - extent.lo.x) : extent.lo.x;
    const double y = side == 0 ? extent.lo.y : side == 1 ? extent.lo.y + t * (extent.hi.y - extent.lo.y)
                   : side == 2 ? extent.hi.y : extent.hi.y - t * (extent.hi.y - extent.lo.y);
    double lat, lon, h;
    lc.Reverse(x, y, 0, lat, lon, h);
    double X = lon, Y = lat;
    if (!r.to_dem->Transform(1, &X, &Y)) continue;
    const double px = r.inv[0] + r.inv[1] * X + r.inv[2] * Y, py = r.inv[3] + r.inv[4] * X + r.inv[5] * Y;
    plo = std::min(plo, px), phi = std::max(phi, px), llo = std::min(llo, py), lhi = std::max(lhi, py);
  }
  if (plo > phi) return R::failure(path + ": the input's extent cannot be transformed into the raster's CRS" + gdal_error());
  r.wx = std::clamp(int(std::floor(plo)) - 2, 0, r.width);
  r.wy = std::clamp(int(std::floor(llo)) - 2, 0, r.height);
  r.ww = std::clamp(int(std::ceil(phi)) + 2, 0, r.width) - r.wx;
  r.wh = std::clamp(int(std::ceil(lhi)) + 2, 0, r.height) - r.wy;

  // a pixel's size on the ground, from the transformed neighbours of the extent's centre
  {
    double lat, lon, h;
    lc.Reverse((extent.lo.x + extent.hi.x) / 2, (extent.lo.y + extent.hi.y) / 2, 0, lat, lon, h);
    double X = lon, Y = lat;
    r.to_dem->Transform(1, &X, &Y);
    std::unique_ptr<OGRCoordinateTransformation> back(OGRCreateCoordinateTransformation(&dem, &wgs84));
    double xs[3] = {X, X + r.gt[1], X + r.gt[2]}, ys[3] = {Y, Y + r.gt[4], Y + r.gt[5]};
    if (back && back->Transform(3, xs, ys)) {
      double e[3], n[3], u;
      for (int k = 0; k < 3; ++k) lc.Forward(ys[k], xs[k], 0, e[k], n[k], u);
      r.pixel_m = std::min(std::hypot(e[1] - e[0], n[1] - n[0]), std::hypot(e[2] - e[0], n[2] - n[0]));
    }
  }
  if (r.ww <= 0 || r.wh <= 0) return R::success(std::move(r));  // covers none of the extent

  GDALRasterBand* band = ds->GetRasterBand(1);
  r.values.resize(std::size_t(r.ww) * r.wh);
  if (band->RasterIO(GF_Read, r.wx, r.wy, r.ww, r.wh, r.values.data(), r.ww, r.wh, GDT_Float32, 0, 0) != CE_None)
    return R::failure(path + ": cannot read the raster" + gdal_error());
  int has_nodata = 0;
  const double nodata = band->GetNoDataValue(&has_nodata);
  int has_scale = 0, has_offset = 0;
  const double scale = band->GetScale(&has_scale), offset = band->GetOffset(&has_offset);
  const std::string unit = band->GetUnitType() ? band->GetUnitType() : "";
  const double to_m = (unit == "ft" || unit == "foot" || unit == "feet") ? 0.3048 : unit == "US survey foot" ? 1200.0 / 3937 : 1.0;
  for (float& v : r.values) {
    if ((has_nodata && v == float(nodata)) || !std::isfinite(v)) { v = NAN; continue; }
    v = float(((has_scale ? scale : 1.0) * v + (has_offset ? offset : 0.0)) * to_m);
  }
  return R::success(std::move(r));
}

// Fills the nodes no DEM measured: ring by ring outwards from the measured
// ones, each the mean of its already known 4-neighbours (a deterministic
// nearest-data extension: voids take the heights around them, the ground
// beyond a DEM's edge continues at the edge's height).
void fill(Ground& g) {
  std::vector<uint8_t> known = g.measured;
  std::vector<std::size_t> front, next;
  for (std::size_t k = 0; k < known.size(); ++k)
    if (!known[k]) front.push_back(k);
  while (!front.empty()) {
    next.clear();
    std::vector<std::pair<std::size_t, float>> set;
    for (std::size_t k : front) {
      const int i = int(k % g.nx), j = int(k / g.nx);
      double sum = 0;
      int n = 0;
      auto add = [&](int a, int b) {
        if (a < 0 || b < 0 || a >= g.nx || b >= g.ny) return;
        const std::size_t q = std::size_t(b) * g.nx + a;
        if (known[q]) sum += g.heights[q], ++n;
      };
      add(i - 1, j), add(i + 1, j), add(i, j - 1), add(i, j + 1);
      if (n) set.emplace_back(k, float(sum / n));
      else next.push_back(k);
    }
    if (set.empty()) return;  // nothing measured at all (the caller checks)
    for (auto& [k, h] : set) g.heights[k] = h, known[k] = 1;
    front.swap(next);
  }
}

std::once_flag gdal_registered;

}  // namespace

Result<Ground> read_dem(const DemOptions& opt, const Frame& frame, const Box& extent) {
  using R = Result<Ground>;
  R res;
  std::call_once(gdal_registered, [] { GDALAllRegister(); });
  if (extent.empty()) return R::failure("--dem: the input has no extent to take the ground for");
  std::vector<Raster> rasters;
  double pixel_m = 1e300;
  Box grown = extent;  // the grid's own extent: the margin is read too
  grown.add(Vec3{extent.lo.x - opt.margin, extent.lo.y - opt.margin, 0});
  grown.add(Vec3{extent.hi.x + opt.margin, extent.hi.y + opt.margin, 0});
  for (const auto& path : opt.files) {
    auto r = open_raster(path, frame, grown);
    if (!r.ok()) return R::failure(r.errors.front());
    if (r.value->values.empty()) res.warnings.push_back(path + ": covers none of the input's extent");
    if (r.value->pixel_m > 0) pixel_m = std::min(pixel_m, r.value->pixel_m);
    rasters.push_back(std::move(*r.value));
  }
  Ground g;
  g.spacing = opt.spacing > 0 ? opt.spacing : pixel_m < 1e300 ? std::max(1.0, pixel_m) : 30.0;
  const double w = extent.hi.x - extent.lo.x, h = extent.hi.y - extent.lo.y;
  auto nodes = [&](double len) { return long(std::ceil((len + 2 * opt.margin) / g.spacing)) + 1; };
  const double wanted = g.spacing;
  while (nodes(w) * nodes(h) > kMaxNodes) g.spacing *= 1.25;
  if (g.spacing != wanted)
    res.warnings.push_back("--dem: ground spacing coarsened to " + std::to_string(g.spacing) + " m (at most 4096 x 4096 nodes)");
  g.nx = int(nodes(w)), g.ny = int(nodes(h));
  g.x0 = extent.lo.x - opt.margin, g.y0 = extent.lo.y - opt.margin;
  g.heights.assign(std::size_t(g.nx) * g.ny, 0.0f);
  g.measured.assign(g.heights.size(), 0);

  const GeographicLib::LocalCartesian lc(frame.lat0, frame.lon0, frame.h0, GeographicLib::Geocentric::WGS84());
  std::vector<double> lon(g.nx), lat(g.nx), X(g.nx), Y(g.nx);
  std::vector<int> ok(g.nx);
  for (int j = 0; j < g.ny; ++j) {
    for (int i = 0; i < g.nx; ++i) {
      double hh;
      lc.Reverse(g.x0 + i * g.spacing, g.y0 + j * g.spacing, 0, lat[i], lon[i], hh);
    }
    for (const Raster& r : rasters) {
      if (r.values.empty()) continue;
      X = lon, Y = lat;
      r.to_dem->Transform(g.nx, X.data(), Y.data(), nullptr, ok.data());
      for (int i = 0; i < g.nx; ++i) {
        const std::size_t k = std::size_t(j) * g.nx + i;
        if (g.measured[k] || !ok[i]) continue;
        const double v = sample(r, X[i], Y[i]);
        if (std::isnan(v)) continue;
        g.heights[k] = float(v), g.measured[k] = 1;
      }
    }
  }
  const auto measured = std::count(g.measured.begin(), g.measured.end(), 1);
  if (measured == 0) {
    res.warnings.push_back("--dem: no DEM has data under the input: the ground is the plane z = 0");
    res.value = Ground{};
    return res;
  }
  if (measured < long(g.measured.size()))
    res.warnings.push_back("--dem: " + std::to_string(g.measured.size() - measured) + " of " +
                           std::to_string(g.measured.size()) + " ground nodes without DEM data, filled from their neighbours");
  fill(g);
  res.value = std::move(g);
  return res;
}

}  // namespace merian
