// Style validation: the shipped styles pass, every case of render_style_cases.json fails
// with an error naming the broken field.
#include <gtest/gtest.h>

#include <filesystem>

#include "render_test_util.h"
#include "style.h"

namespace merian::render {
namespace {

TEST(RenderStyle, ShippedStylesAreValid) {
  size_t n = 0;
  for (const auto& f : std::filesystem::directory_iterator(test::source_dir() + "/config/styles")) {
    if (f.path().extension() != ".json") continue;
    auto errors = validate_style(test::style(f.path().stem().string()));
    EXPECT_TRUE(errors.empty()) << f.path() << ": " << (errors.empty() ? "" : errors[0]);
    ++n;
  }
  EXPECT_GE(n, 8u);
}

TEST(RenderStyle, BadStylesAreRejectedNamingTheField) {
  const auto doc = test::read_json(test::source_dir() + "/tests/server/render_style_cases.json");
  ASSERT_GT(doc["cases"].size(), 10u);
  for (const auto& c : doc["cases"]) {
    auto style = test::style();
    style.merge_patch(c["patch"]);
    auto errors = validate_style(style);
    ASSERT_FALSE(errors.empty()) << "accepted: " << c["patch"].dump();
    const std::string want = c["error"].get<std::string>() + ":";
    EXPECT_EQ(errors[0].rfind(want, 0), 0u) << c["patch"].dump() << " gave " << errors[0];
  }
}

TEST(RenderStyle, NotAnObject) {
  EXPECT_FALSE(validate_style(nlohmann::json::array()).empty());
  EXPECT_FALSE(validate_style(nlohmann::json()).empty());
}

}  // namespace
}  // namespace merian::render
