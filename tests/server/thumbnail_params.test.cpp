// /thumbnail.png parameter validation.
#include <gtest/gtest.h>

#include "http/thumbnail_params.h"

using namespace merian::server;
using Params = std::multimap<std::string, std::string>;

namespace {

ThumbnailLimits limits() { return ThumbnailLimits{}; }

std::string error_of(const Params& p) {
  auto r = parse_thumbnail_params(p, limits());
  auto* e = std::get_if<ParamError>(&r);
  return e ? e->reason : "";
}

Params camera() { return {{"tileset", "h"}, {"lon", "24.94"}, {"lat", "60.17"}, {"height", "400"}}; }

TEST(ThumbnailParams, CameraWithDefaults) {
  auto r = parse_thumbnail_params(camera(), limits());
  auto* q = std::get_if<ThumbnailQuery>(&r);
  ASSERT_NE(q, nullptr) << std::get<ParamError>(r).reason;
  EXPECT_EQ(q->tileset, "h");
  EXPECT_FALSE(q->use_bbox);
  EXPECT_DOUBLE_EQ(q->camera.lon, 24.94);
  EXPECT_DOUBLE_EQ(q->camera.lat, 60.17);
  EXPECT_DOUBLE_EQ(q->camera.height, 400);
  EXPECT_DOUBLE_EQ(q->camera.heading, 0);
  EXPECT_DOUBLE_EQ(q->camera.pitch, -45);
  EXPECT_DOUBLE_EQ(q->camera.fov, 45);
  EXPECT_EQ(q->width, 512);
  EXPECT_EQ(q->height, 512);
  EXPECT_EQ(q->style, "");
}

TEST(ThumbnailParams, EverythingGiven) {
  Params p = camera();
  p.insert({{"heading", "30"}, {"pitch", "-60"}, {"fov", "60"}, {"w", "320"}, {"h", "200"}, {"style", "two-tone"}});
  auto q = std::get<ThumbnailQuery>(parse_thumbnail_params(p, limits()));
  EXPECT_DOUBLE_EQ(q.camera.heading, 30);
  EXPECT_DOUBLE_EQ(q.camera.pitch, -60);
  EXPECT_DOUBLE_EQ(q.camera.fov, 60);
  EXPECT_EQ(q.width, 320);
  EXPECT_EQ(q.height, 200);
  EXPECT_EQ(q.style, "two-tone");
}

TEST(ThumbnailParams, Bbox) {
  auto r = parse_thumbnail_params({{"tileset", "h"}, {"bbox", "24.9,60.1,25.0,60.2"}}, limits());
  auto q = std::get<ThumbnailQuery>(r);
  EXPECT_TRUE(q.use_bbox);
  EXPECT_DOUBLE_EQ(q.bbox[0], 24.9);
  EXPECT_DOUBLE_EQ(q.bbox[3], 60.2);
  for (const char* bad : {"1,2,3", "1,2,3,4,5", "a,b,c,d", "25,60,24,61", "24,61,25,60", "24,60,25,nan",
                          "24,60,25,inf", "-200,0,0,1", "0,-91,1,0", ",,,", "1,2,3,4,"})
    EXPECT_NE(error_of({{"tileset", "h"}, {"bbox", bad}}), "") << bad;
  Params both = camera();
  both.insert({"bbox", "24.9,60.1,25.0,60.2"});
  EXPECT_NE(error_of(both).find("not both"), std::string::npos);
}

TEST(ThumbnailParams, NumbersMustBeFiniteAndInRange) {
  struct Case {
    const char* name;
    const char* value;
  };
  for (auto c : {Case{"lat", "90.5"}, Case{"lat", "-91"}, Case{"lon", "181"}, Case{"lat", "nan"},
                 Case{"lon", "inf"}, Case{"lon", "-inf"}, Case{"height", "1e400"}, Case{"lat", "60x"},
                 Case{"lat", ""}, Case{"lat", " 60"}, Case{"lat", "0x10"}, Case{"pitch", "-91"},
                 Case{"heading", "1000"}, Case{"fov", "0"}, Case{"fov", "179"}, Case{"height", "1e8"}}) {
    Params p = camera();
    p.erase(c.name);
    p.insert({c.name, c.value});
    EXPECT_NE(error_of(p).find(c.name), std::string::npos) << c.name << "=" << c.value;
  }
}

TEST(ThumbnailParams, ImageSize) {
  for (const char* bad : {"15", "2049", "0", "-5", "512.5", "abc", "", "1e3"}) {
    Params p = camera();
    p.insert({"w", bad});
    EXPECT_NE(error_of(p).find("'w'"), std::string::npos) << bad;
  }
  Params edge = camera();
  edge.insert({{"w", "16"}, {"h", "2048"}});
  EXPECT_EQ(error_of(edge), "");
  Params big = camera();
  big.insert({{"w", "2048"}, {"h", "2048"}});  // each in range, together over the pixel limit
  EXPECT_NE(error_of(big).find("pixels"), std::string::npos);
}

TEST(ThumbnailParams, UnknownRepeatedAndMissing) {
  Params p = camera();
  p.insert({"zoom", "3"});
  EXPECT_NE(error_of(p).find("unknown parameter 'zoom'"), std::string::npos);
  Params w = camera();
  w.insert({"width", "256"});
  EXPECT_NE(error_of(w).find("w and h"), std::string::npos);
  Params twice = camera();
  twice.insert({"lat", "60.2"});
  EXPECT_NE(error_of(twice).find("more than once"), std::string::npos);
  EXPECT_NE(error_of({{"lon", "1"}, {"lat", "2"}, {"height", "3"}}).find("tileset"), std::string::npos);
  EXPECT_NE(error_of({{"tileset", "h"}, {"lon", "1"}, {"lat", "2"}}).find("height"), std::string::npos);
  EXPECT_NE(error_of({{"tileset", "h"}}).find("lon"), std::string::npos);
  Params empty_style = camera();
  empty_style.insert({"style", ""});
  EXPECT_NE(error_of(empty_style).find("style"), std::string::npos);
}

TEST(ThumbnailParams, TimeForTheSun) {
  Params p = camera();
  p.insert({"time", "2026-06-21T12:30+03:00"});
  auto r = parse_thumbnail_params(p, limits());
  auto* q = std::get_if<ThumbnailQuery>(&r);
  ASSERT_NE(q, nullptr);
  ASSERT_TRUE(q->sun_time.has_value());
  EXPECT_EQ(q->sun_time->hour, 12);
  EXPECT_EQ(q->sun_time->minute, 30);
  EXPECT_DOUBLE_EQ(q->sun_time->timezone, 3);
  EXPECT_FALSE(std::get<ThumbnailQuery>(parse_thumbnail_params(camera(), limits())).sun_time.has_value());
  for (const char* bad : {"", "noon", "2026-06-21", "2026-13-01T12:00Z", "2026-06-21T12:00+25:00"}) {
    Params b = camera();
    b.insert({"time", bad});
    EXPECT_NE(error_of(b).find("'time'"), std::string::npos) << bad;
  }
}

TEST(ThumbnailParams, LimitsComeFromTheConfig) {
  ThumbnailLimits l{256, 32, 1024, 300000};
  auto q = std::get<ThumbnailQuery>(parse_thumbnail_params(camera(), l));
  EXPECT_EQ(q.width, 256);
  Params p = camera();
  p.insert({{"w", "600"}, {"h", "600"}});
  EXPECT_TRUE(std::holds_alternative<ParamError>(parse_thumbnail_params(p, l)));
}

}  // namespace
