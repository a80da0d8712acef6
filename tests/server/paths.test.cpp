// resolve_under / check_raw_target: every way out of a served root is refused.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <random>

#include "http/paths.h"

namespace fs = std::filesystem;
using namespace merian::server;

namespace {

class PathsTest : public ::testing::Test {
 protected:
  void SetUp() override {
    base_ = fs::temp_directory_path() / ("merian-paths-" + std::to_string(std::random_device{}()));
    fs::create_directories(base_ / "root" / "sub");
    fs::create_directories(base_ / "rootish");
    write(base_ / "root" / "a.json");
    write(base_ / "root" / "sub" / "b.glb");
    write(base_ / "root" / "sub" / "index.html");
    write(base_ / "secret.txt");
    write(base_ / "rootish" / "x.txt");
    fs::create_symlink(base_ / "secret.txt", base_ / "root" / "out.txt");
    fs::create_symlink(base_, base_ / "root" / "updir");
    fs::create_symlink(base_ / "root" / "a.json", base_ / "root" / "in.json");
    root_ = fs::canonical(base_ / "root");
  }
  void TearDown() override { fs::remove_all(base_); }
  static void write(const fs::path& p) { std::ofstream(p) << "x"; }
  fs::path base_, root_;
};

TEST_F(PathsTest, ServesFilesBelowTheRoot) {
  auto r = resolve_under(root_, "a.json");
  ASSERT_TRUE(r.ok()) << r.reason;
  EXPECT_EQ(r.path, root_ / "a.json");
  EXPECT_TRUE(resolve_under(root_, "sub/b.glb").ok());
  EXPECT_TRUE(resolve_under(root_, "sub//b.glb").ok());  // empty segments are skipped
}

TEST_F(PathsTest, DotSegmentsAreRefused) {
  for (const char* p : {"..", "../secret.txt", "sub/../../secret.txt", "sub/../a.json", "./a.json", "sub/.",
                        "a/.."}) {
    auto r = resolve_under(root_, p);
    EXPECT_EQ(r.status, 400) << p;
  }
}

TEST_F(PathsTest, AbsoluteRemaindersStayInsideTheRoot) {
  // "/etc/passwd" below the prefix is root/etc/passwd, which does not exist.
  auto r = resolve_under(root_, "/etc/passwd");
  EXPECT_EQ(r.status, 404);
  auto s = resolve_under(root_, (base_ / "secret.txt").string());
  EXPECT_EQ(s.status, 404);
}

TEST_F(PathsTest, BackslashAndNulAreRefused) {
  EXPECT_EQ(resolve_under(root_, "sub\\b.glb").status, 400);
  EXPECT_EQ(resolve_under(root_, "..\\secret.txt").status, 400);
  EXPECT_EQ(resolve_under(root_, std::string("a.json\0.png", 11)).status, 400);
}

TEST_F(PathsTest, SymlinksOutOfTheRootAreRefused) {
  auto r = resolve_under(root_, "out.txt");
  EXPECT_EQ(r.status, 404);
  EXPECT_EQ(r.reason, "outside the served root");
  EXPECT_EQ(resolve_under(root_, "updir/secret.txt").status, 404);
  EXPECT_EQ(resolve_under(root_, "updir/rootish/x.txt").status, 404);
  // A symlink that stays inside is fine.
  EXPECT_TRUE(resolve_under(root_, "in.json").ok());
}

TEST_F(PathsTest, DirectoriesNeedAnIndex) {
  EXPECT_EQ(resolve_under(root_, "sub").status, 404);
  auto r = resolve_under(root_, "sub", /*index=*/true);
  ASSERT_TRUE(r.ok());
  EXPECT_EQ(r.path.filename(), "index.html");
  EXPECT_EQ(resolve_under(root_, "", true).status, 404);  // the root has no index.html
  EXPECT_EQ(resolve_under(root_, "missing.json").status, 404);
}

TEST(IsWithin, ComparesWholeComponents) {
  EXPECT_TRUE(is_within("/srv/a", "/srv/a"));
  EXPECT_TRUE(is_within("/srv/a", "/srv/a/b/c"));
  EXPECT_FALSE(is_within("/srv/a", "/srv/ab"));
  EXPECT_FALSE(is_within("/srv/a", "/srv"));
  EXPECT_FALSE(is_within("/srv/a", "/etc/passwd"));
}

TEST(CheckRawTarget, RefusesEncodedSeparatorsAndNul) {
  EXPECT_EQ(check_raw_target("/tilesets/h/tiles/0/0/0.glb"), "");
  EXPECT_EQ(check_raw_target("/a%20b.json"), "");
  EXPECT_EQ(check_raw_target("/%2e%2e/x"), "");  // decoded later, then refused as '..'
  EXPECT_NE(check_raw_target("/..%2f..%2fetc/passwd"), "");
  EXPECT_NE(check_raw_target("/..%2F..%2Fetc/passwd"), "");
  EXPECT_NE(check_raw_target("/..%5c..%5cetc"), "");
  EXPECT_NE(check_raw_target("/..%5C"), "");
  EXPECT_NE(check_raw_target("/a.json%00.png"), "");
  EXPECT_NE(check_raw_target("/..\\..\\etc"), "");
}

}  // namespace
