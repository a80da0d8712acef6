// resolve_heights: tag parsing, defaults, clamping, invalid-tag counts.
#include <gtest/gtest.h>

#include <algorithm>

#include "merian/pipeline.h"

using namespace merian;

namespace {

struct Out {
  Building b;
  Counters invalid;
};

Out heights(std::vector<std::pair<std::string, std::string>> tags, HeightOptions opt = {}) {
  Out o;
  resolve_heights(Tags{std::move(tags)}, opt, o.b, o.invalid);
  return o;
}

bool has(const Building& b, const char* s) {
  return std::find(b.fallbacks.begin(), b.fallbacks.end(), s) != b.fallbacks.end();
}

}  // namespace

TEST(Heights, PlainHeight) {
  auto o = heights({{"height", "12.5"}});
  EXPECT_DOUBLE_EQ(o.b.height, 12.5);
  EXPECT_DOUBLE_EQ(o.b.min_height, 0);
  EXPECT_TRUE(o.b.fallbacks.empty());
  EXPECT_TRUE(o.invalid.items.empty());
}

TEST(Heights, UnitsAreParsed) {
  EXPECT_DOUBLE_EQ(heights({{"height", "12 m"}}).b.height, 12);
  EXPECT_DOUBLE_EQ(heights({{"height", "12m"}}).b.height, 12);
  EXPECT_NEAR(heights({{"height", "100 ft"}}).b.height, 30.48, 1e-9);
  EXPECT_NEAR(heights({{"height", "10'6\""}}).b.height, 3.2004, 1e-9);
  EXPECT_TRUE(heights({{"height", "12 m"}}).invalid.items.empty());
}

TEST(Heights, ListsTakeTheFirstAndAreCounted) {
  auto o = heights({{"building:levels", "3;4"}});
  EXPECT_EQ(o.b.levels, 3);
  EXPECT_DOUBLE_EQ(o.b.height, 9);
  EXPECT_EQ(o.invalid.get("building:levels"), 1);
  EXPECT_TRUE(has(o.b, "height_from_levels"));
}

TEST(Heights, DecimalCommaIsReadButCounted) {
  auto o = heights({{"height", "12,5"}});
  EXPECT_DOUBLE_EQ(o.b.height, 12.5);
  EXPECT_EQ(o.invalid.get("height"), 1);
}

TEST(Heights, GarbageFallsBackAndIsCounted) {
  auto o = heights({{"height", "tall"}, {"building:levels", "many"}});
  EXPECT_DOUBLE_EQ(o.b.height, HeightOptions{}.default_height);
  EXPECT_EQ(o.invalid.get("height"), 1);
  EXPECT_EQ(o.invalid.get("building:levels"), 1);
  EXPECT_TRUE(has(o.b, "default_height"));
  EXPECT_EQ(o.b.levels, -1);
}

TEST(Heights, LevelsAndRoofAndMinLevel) {
  auto o = heights({{"building:levels", "4"}, {"roof:levels", "1"}, {"building:min_level", "2"}});
  EXPECT_DOUBLE_EQ(o.b.height, 15);
  EXPECT_DOUBLE_EQ(o.b.min_height, 6);
  EXPECT_DOUBLE_EQ(o.b.roof.height, 3);
  auto r = heights({{"building:levels", "2"}, {"roof:height", "2.5 m"}});
  EXPECT_DOUBLE_EQ(r.b.height, 8.5);
}

TEST(Heights, AbsurdHeightsAreClamped) {
  auto o = heights({{"height", "12000"}});
  EXPECT_DOUBLE_EQ(o.b.height, HeightOptions{}.max_height);
  EXPECT_TRUE(has(o.b, "height_clamped"));
  auto neg = heights({{"height", "-5"}});
  EXPECT_GT(neg.b.height, 0);
  EXPECT_EQ(neg.invalid.get("height"), 1);
}

TEST(Heights, MinHeightAboveHeightIsDropped) {
  auto o = heights({{"height", "10"}, {"min_height", "12"}});
  EXPECT_DOUBLE_EQ(o.b.min_height, 0);
  EXPECT_TRUE(has(o.b, "min_height_dropped"));
}

TEST(Heights, RoofShapeKeptAsGivenInvalidCounted) {
  auto o = heights({{"roof:shape", "9.0"}});
  EXPECT_EQ(o.b.roof.shape, "9.0");
  EXPECT_EQ(o.invalid.get("roof:shape"), 1);
  EXPECT_EQ(heights({{"roof:shape", "gabled"}}).invalid.get("roof:shape"), 0);
}

TEST(Heights, RoofColourNormalisedUnreadableCounted) {
  EXPECT_EQ(heights({{"roof:colour", "#A0522D"}}).b.roof.colour, "#a0522d");
  EXPECT_EQ(heights({{"roof:colour", "#f80"}}).b.roof.colour, "#ff8800");
  EXPECT_EQ(heights({{"roof:colour", " Grey "}}).b.roof.colour, "#808080");
  EXPECT_TRUE(heights({{"roof:colour", "#80808"}}).b.roof.colour.empty());
  const auto o = heights({{"roof:colour", "tiles"}});
  EXPECT_TRUE(o.b.roof.colour.empty());
  EXPECT_EQ(o.invalid.get("roof:colour"), 1);
  EXPECT_TRUE(heights({}).b.roof.colour.empty());
}
