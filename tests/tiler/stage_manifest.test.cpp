// manifest.json (src/pipeline/manifest.h): SHA-256 against the FIPS 180-4
// examples, and the share digest's rule: an object within the share margin of
// one of the share's cells moves the digest, one far from all of them does not.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include "../../tiler/src/pipeline/manifest.h"
#include "merian/tiler.h"

using namespace merian;

namespace {

TEST(Manifest, Sha256MatchesTheFipsExamples) {
  // FIPS 180-4 / NIST's SHA-256 examples: one block, two blocks, the empty message
  EXPECT_EQ(sha256_hex("abc", 3), "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
  const std::string two = "abcdbcdecdefdefgefghfghighijhijkijkljklmklmnlmnomnopnopq";
  EXPECT_EQ(sha256_hex(two.data(), two.size()), "248d6a61d20638b8e5c026930c3e6039a33ce45964ff2167f6ecedd419db06c1");
  EXPECT_EQ(sha256_hex("", 0), "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
}

TEST(Manifest, FileHashIsTheHashOfItsBytesAndAMissingFileIsNamed) {
  const std::string path = (std::filesystem::temp_directory_path() / "merian-manifest-file.bin").string();
  std::string bytes(3 << 20, '\0');  // longer than one read block
  for (std::size_t i = 0; i < bytes.size(); ++i) bytes[i] = static_cast<char>(i * 7 + (i >> 11));
  std::ofstream(path, std::ios::binary) << bytes;
  auto h = sha256_file(path);
  ASSERT_TRUE(h.ok());
  EXPECT_EQ(*h.value, sha256_hex(bytes.data(), bytes.size()));
  std::remove(path.c_str());
  auto missing = sha256_file(path);
  ASSERT_FALSE(missing.ok());
  EXPECT_NE(missing.errors.front().find(path), std::string::npos);
}

// A square building of ~10 m at (lon, lat).
SourceBuilding house(const std::string& id, double lon, double lat) {
  SourceBuilding b;
  b.source_id = id;
  const double d = 0.0001;
  b.outers.push_back({{lon, lat}, {lon + d, lat}, {lon + d, lat + d}, {lon, lat + d}, {lon, lat}});
  b.tags.items.push_back({"building", "yes"});
  return b;
}

TEST(Manifest, ShareDigestMovesWithObjectsNearTheShareOnly) {
  TilerOptions opt;
  opt.shard.count = 64;
  // a share, a building in one of its cells, and a place whose cells within the
  // margin all belong to other shares
  const double lat = 60.17, lon = 24.94;
  opt.shard.index = shard_of(shard_cell(lon, lat), opt.shard.count);
  const double margin = share_margin(opt);
  const double dlat = margin / 111320.0, dlon = margin / (111320.0 * std::cos(lat * M_PI / 180));
  double far_lon = 0;
  for (int k = 1; k < 2000 && far_lon == 0; ++k) {
    const double x = lon + k * 0.01;
    bool near = false;
    const ShardCell sw = shard_cell(x - dlon, lat - dlat), ne = shard_cell(x + 0.0001 + dlon, lat + 0.0001 + dlat);
    for (int cx = sw.x; cx <= ne.x && !near; ++cx)
      for (int cy = ne.y; cy <= sw.y && !near; ++cy) near = shard_of({cx, cy}, opt.shard.count) == opt.shard.index;
    if (!near) far_lon = x;
  }
  ASSERT_NE(far_lon, 0) << "no place far from share " << opt.shard.index;

  SourceData src;
  src.buildings = {house("way/1", lon, lat), house("way/2", far_lon, lat)};
  const std::string d0 = share_objects_digest(src, opt);
  EXPECT_EQ(d0, share_objects_digest(src, opt)) << "deterministic";
  SourceData far = src;
  far.buildings[1].tags.items.push_back({"building:levels", "9"});
  EXPECT_EQ(share_objects_digest(far, opt), d0) << "a change far from the share is not its input";
  SourceData near = src;
  near.buildings[0].tags.items.push_back({"building:levels", "9"});
  EXPECT_NE(share_objects_digest(near, opt), d0) << "a change in the share's cell is";
  SourceData moved = src;
  moved.buildings[0].outers[0][2].lon += 1e-7;
  EXPECT_NE(share_objects_digest(moved, opt), d0) << "so is a moved vertex";
  // a coastline anywhere closes the sea of every share
  SourceData coast = src;
  coast.lines.push_back({"natural=coastline", {{far_lon, lat}, {far_lon + 0.001, lat}}, "way/9", "", true});
  SourceData coast2 = coast;
  coast2.lines[0].points[1].lat += 0.001;
  EXPECT_NE(share_objects_digest(coast2, opt), share_objects_digest(coast, opt));
  // the same objects seen by the share on the other side see only their own change
  TilerOptions other = opt;
  other.shard.index = shard_of(shard_cell(far_lon, lat), opt.shard.count);
  ASSERT_NE(other.shard.index, opt.shard.index);
  EXPECT_NE(share_objects_digest(far, other), share_objects_digest(src, other));
}

}  // namespace
