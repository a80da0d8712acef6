#include "test_dem.h"

#include <gdal_priv.h>
#include <gtest/gtest.h>
#include <ogr_spatialref.h>

#include <cmath>
#include <cstdlib>
#include <memory>
#include <vector>

namespace merian::test {

std::string write_test_dem(const std::string& path, int epsg, double x0, double y0, double px, int w, int h,
                           const std::function<double(double, double)>& value, float nodata) {
  GDALAllRegister();
  GDALDriver* drv = GetGDALDriverManager()->GetDriverByName("GTiff");
  std::unique_ptr<GDALDataset> ds(drv->Create(path.c_str(), w, h, 1, GDT_Float32, nullptr));
  double gt[6] = {x0, px, 0, y0, 0, -px};
  ds->SetGeoTransform(gt);
  OGRSpatialReference srs;
  srs.importFromEPSG(epsg);
  ds->SetSpatialRef(&srs);
  std::vector<float> v(std::size_t(w) * h);
  for (int j = 0; j < h; ++j)
    for (int i = 0; i < w; ++i) {
      const double z = value(x0 + (i + 0.5) * px, y0 - (j + 0.5) * px);
      v[std::size_t(j) * w + i] = std::isnan(z) ? nodata : float(z);
    }
  GDALRasterBand* band = ds->GetRasterBand(1);
  band->SetNoDataValue(nodata);
  EXPECT_EQ(band->RasterIO(GF_Write, 0, 0, w, h, v.data(), w, h, GDT_Float32, 0, 0), CE_None);
  return path;
}

Ground hilly_ground(int n, double spacing, double x0, double y0, double cliff, double noise) {
  Ground g;
  g.x0 = x0, g.y0 = y0, g.spacing = spacing, g.nx = n, g.ny = n;
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      const double x = i * spacing, y = j * spacing;
      double h = 40 * std::sin(x / 170) * std::cos(y / 230) + (x > cliff * n * spacing ? 30 : 0);
      h += double((i * 7919 + j * 104729) % 97) / 97.0 * noise;
      g.heights.push_back(float(h));
      g.measured.push_back(1);
    }
  return g;
}

std::string shared_data(const std::string& rel) {
  const char* env = std::getenv("MERIAN_SHARED_DATA");
  return std::string(env && *env ? env : MERIAN_TEST_DATA "/../../../shared/data") + "/" + rel;
}

}  // namespace merian::test
