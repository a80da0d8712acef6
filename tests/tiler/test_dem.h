// Synthetic DEMs for the terrain tests: a float32 GeoTIFF written through
// GDAL, the format read_dem reads in production.
#pragma once
#include <functional>
#include <string>

#include "merian/ground.h"

namespace merian::test {

// Writes `path`: w × h square pixels of size `px` in EPSG `epsg`, the top-left
// corner at (x0, y0); each pixel holds value(X, Y) at its centre, NaN as the
// band's nodata value `nodata`. Returns `path`.
std::string write_test_dem(const std::string& path, int epsg, double x0, double y0, double px, int w, int h,
                           const std::function<double(double, double)>& value, float nodata = -9999.0f);

// An n × n ground of `spacing` from (x0, y0): hills, a 30 m cliff where x passes
// `cliff` of the extent, and a fixed-hash noise of up to `noise` metres, every
// node measured (many RTIN triangles, steep ones).
Ground hilly_ground(int n, double spacing, double x0, double y0, double cliff, double noise);

// A file of the shared test data (../shared/data beside the repository, or
// $MERIAN_SHARED_DATA), read in place: DEMs never enter the repository.
std::string shared_data(const std::string& rel);

}  // namespace merian::test
