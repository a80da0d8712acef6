// Synthetic DEMs for the terrain tests: a float32 GeoTIFF written through
// GDAL, the format read_dem reads in production.
#pragma once
#include <functional>
#include <string>

namespace merian::test {

// Writes `path`: w × h square pixels of size `px` in EPSG `epsg`, the top-left
// corner at (x0, y0); each pixel holds value(X, Y) at its centre, NaN as the
// band's nodata value `nodata`. Returns `path`.
std::string write_test_dem(const std::string& path, int epsg, double x0, double y0, double px, int w, int h,
                           const std::function<double(double, double)>& value, float nodata = -9999.0f);

}  // namespace merian::test
