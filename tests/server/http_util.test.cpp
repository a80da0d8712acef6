// ETag matching, Accept-Encoding negotiation, gzip, MIME types.
#include <gtest/gtest.h>

#include <zlib.h>

#include "http/http_util.h"
#include "http/mime.h"

using namespace merian::server;

namespace {

TEST(EtagMatches, ListsWeakAndStar) {
  EXPECT_TRUE(etag_matches("\"abc\"", "\"abc\""));
  EXPECT_TRUE(etag_matches("\"x\", \"abc\"", "\"abc\""));
  EXPECT_TRUE(etag_matches("W/\"abc\"", "\"abc\""));
  EXPECT_TRUE(etag_matches("*", "\"abc\""));
  EXPECT_FALSE(etag_matches("\"abc-gz\"", "\"abc\""));
  EXPECT_FALSE(etag_matches("\"ab\"", "\"abc\""));
  EXPECT_FALSE(etag_matches("", "\"abc\""));
}

TEST(AcceptsGzip, QValues) {
  EXPECT_TRUE(accepts_gzip("gzip"));
  EXPECT_TRUE(accepts_gzip("gzip, deflate, br"));
  EXPECT_TRUE(accepts_gzip("br;q=1.0, gzip;q=0.8"));
  EXPECT_TRUE(accepts_gzip("*"));
  EXPECT_TRUE(accepts_gzip("GZIP"));
  EXPECT_FALSE(accepts_gzip(""));
  EXPECT_FALSE(accepts_gzip("br"));
  EXPECT_FALSE(accepts_gzip("identity"));
  EXPECT_FALSE(accepts_gzip("gzip;q=0"));
  EXPECT_FALSE(accepts_gzip("*, gzip;q=0"));
  EXPECT_FALSE(accepts_gzip("*;q=0"));
}

TEST(Gzip, RoundTripsThroughZlib) {
  std::string text;
  for (int i = 0; i < 1000; ++i) text += "{\"building\": " + std::to_string(i) + "},";
  auto packed = gzip(text);
  ASSERT_TRUE(packed);
  EXPECT_LT(packed->size(), text.size() / 4);
  ASSERT_GE(packed->size(), 2u);
  EXPECT_EQ(static_cast<unsigned char>((*packed)[0]), 0x1f);  // RFC 1952 magic
  EXPECT_EQ(static_cast<unsigned char>((*packed)[1]), 0x8b);
  z_stream zs{};
  ASSERT_EQ(inflateInit2(&zs, 15 + 16), Z_OK);
  std::string out(text.size() + 16, '\0');
  zs.next_in = reinterpret_cast<Bytef*>(packed->data());
  zs.avail_in = static_cast<uInt>(packed->size());
  zs.next_out = reinterpret_cast<Bytef*>(out.data());
  zs.avail_out = static_cast<uInt>(out.size());
  EXPECT_EQ(inflate(&zs, Z_FINISH), Z_STREAM_END);
  out.resize(zs.total_out);
  inflateEnd(&zs);
  EXPECT_EQ(out, text);
}

TEST(Mime, Types) {
  EXPECT_EQ(mime_for("a/b.glb").type, "model/gltf-binary");
  EXPECT_FALSE(mime_for("a/b.glb").compressible);
  EXPECT_EQ(mime_for("tileset.json").type, "application/json");
  EXPECT_EQ(mime_for("main.js").type, "text/javascript");
  EXPECT_EQ(mime_for("x.mjs").type, "text/javascript");
  EXPECT_EQ(mime_for("draco_decoder.wasm").type, "application/wasm");
  EXPECT_EQ(mime_for("h.png").type, "image/png");
  EXPECT_EQ(mime_for("index.html").type.rfind("text/html", 0), 0u);
  EXPECT_EQ(mime_for("s.css").type.rfind("text/css", 0), 0u);
  EXPECT_EQ(mime_for("i.svg").type, "image/svg+xml");
  EXPECT_EQ(mime_for("UPPER.JSON").type, "application/json");
  EXPECT_EQ(mime_for("noext").type, "application/octet-stream");
}

TEST(Hex64, FixedWidth) {
  EXPECT_EQ(hex64(0), "0000000000000000");
  EXPECT_EQ(hex64(0xdeadbeefULL), "00000000deadbeef");
  EXPECT_NE(fnv1a64("a"), fnv1a64("b"));
}

}  // namespace

namespace {

TEST(ParseRange, SingleRangesOnly) {
  auto r = parse_range("bytes=10-19", 100);
  EXPECT_EQ(r.kind, ByteRange::kSatisfiable);
  EXPECT_EQ(r.first, 10u);
  EXPECT_EQ(r.last, 19u);
  r = parse_range("bytes=90-", 100);
  EXPECT_EQ(r.last, 99u);
  r = parse_range("bytes=50-1000", 100);
  EXPECT_EQ(r.last, 99u) << "clipped to the representation";
  r = parse_range("bytes=-10", 100);
  EXPECT_EQ(r.first, 90u);
  EXPECT_EQ(r.last, 99u);
  r = parse_range("bytes=-1000", 100);
  EXPECT_EQ(r.first, 0u);
  EXPECT_EQ(parse_range("bytes=100-", 100).kind, ByteRange::kUnsatisfiable);
  EXPECT_EQ(parse_range("bytes=-0", 100).kind, ByteRange::kUnsatisfiable);
  EXPECT_EQ(parse_range("bytes=0-0", 0).kind, ByteRange::kUnsatisfiable);
  // Ignored (the whole representation is sent): malformed, reversed, several, other units.
  for (const char* h : {"bytes=5-2", "bytes=a-b", "bytes=0-1,5-6", "items=0-1", "bytes=", "bytes=-", ""})
    EXPECT_EQ(parse_range(h, 100).kind, ByteRange::kNone) << h;
}

TEST(DumpJson, InvalidUtf8NeverThrows) {
  nlohmann::json j = {{"reason", std::string("bad \xff\x0a path")}};
  std::string text;
  ASSERT_NO_THROW(text = dump_json(j));
  EXPECT_EQ(text.find('\n'), std::string::npos);
  EXPECT_NE(text.find("\\n"), std::string::npos);
  EXPECT_NE(text.find("\xEF\xBF\xBD"), std::string::npos) << "U+FFFD replaces the invalid byte";
}

}  // namespace
