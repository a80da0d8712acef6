// HTTP/1.1 request heads: framing, strictness (RFC 9112), target decoding.
#include <gtest/gtest.h>

#include "http/request_parser.h"

using namespace merian::server;

namespace {

ParseResult parse(std::string_view text, Request& req) { return parse_request(text, req); }

TEST(ParseRequest, SimpleGetWithQuery) {
  Request r;
  auto p = parse("GET /a%20b/c.json?x=1&y=h%C3%A9+llo&flag HTTP/1.1\r\nHost: h\r\nAccept-Encoding: gzip\r\n\r\n", r);
  ASSERT_EQ(p.kind, ParseResult::kComplete);
  EXPECT_EQ(p.status, 0);
  EXPECT_EQ(r.method, "GET");
  EXPECT_EQ(r.raw_path, "/a%20b/c.json");
  EXPECT_EQ(r.path, "/a b/c.json");
  EXPECT_EQ(r.params.find("y")->second, "h\xC3\xA9 llo");
  EXPECT_EQ(r.params.count("flag"), 1u);
  ASSERT_NE(r.header("accept-encoding"), nullptr);
  EXPECT_EQ(*r.header("accept-encoding"), "gzip");
  EXPECT_TRUE(r.keep_alive);
  EXPECT_FALSE(r.has_body);
}

TEST(ParseRequest, IncompleteUntilTheEmptyLine) {
  Request r;
  EXPECT_EQ(parse("GET / HTTP/1.1\r\nHost: h\r\n", r).kind, ParseResult::kIncomplete);
  EXPECT_EQ(parse("", r).kind, ParseResult::kIncomplete);
}

TEST(ParseRequest, PipelinedRequestsConsumeExactlyTheirHead) {
  std::string two = "GET /1 HTTP/1.1\r\nHost: h\r\n\r\nGET /2 HTTP/1.1\r\nHost: h\r\n\r\n";
  Request a, b;
  auto p = parse(two, a);
  ASSERT_EQ(p.kind, ParseResult::kComplete);
  EXPECT_EQ(a.path, "/1");
  auto q = parse(std::string_view(two).substr(p.consumed), b);
  ASSERT_EQ(q.kind, ParseResult::kComplete);
  EXPECT_EQ(b.path, "/2");
  EXPECT_EQ(p.consumed + q.consumed, two.size());
}

TEST(ParseRequest, FramingErrorsCloseTheConnection) {
  struct Case {
    const char* text;
    int status;
  } cases[] = {
      {"GARBAGE\r\n\r\n", 400},
      {"GET  / HTTP/1.1\r\nHost: h\r\n\r\n", 400},
      {"GET / HTTP/9.0\r\nHost: h\r\n\r\n", 400},
      {"GET / HTTX/1.1\r\nHost: h\r\n\r\n", 400},
      {"GET / HTTP/1.1\r\n\r\n", 400},                                   // no Host
      {"GET / HTTP/1.1\r\nHost: a\r\nHost: b\r\n\r\n", 400},
      {"GET / HTTP/1.1\r\nHost: h\r\n folded\r\n\r\n", 400},             // obs-fold
      {"GET / HTTP/1.1\r\nHost : h\r\n\r\n", 400},                       // space before ':'
      {"GET / HTTP/1.1\r\nHost: h\rX: y\r\n\r\n", 400},                  // bare CR
      {"GET / HTTP/1.1\r\nHost: h\r\nX: a\x01z\r\n\r\n", 400},           // control in a value
      {"GET / HTTP/1.1\r\nHost: h\r\nContent-Length: 1\r\nContent-Length: 2\r\n\r\n", 400},
      {"GET / HTTP/1.1\r\nHost: h\r\nContent-Length: -1\r\n\r\n", 400},
      {"GET /\x7f HTTP/1.1\r\nHost: h\r\n\r\n", 400},
  };
  for (auto& c : cases) {
    Request r;
    auto p = parse(c.text, r);
    EXPECT_EQ(p.kind, ParseResult::kError) << c.text;
    EXPECT_EQ(p.status, c.status) << c.text;
    EXPECT_FALSE(p.reason.empty());
  }
}

TEST(ParseRequest, LimitsGive414And431) {
  Request r;
  std::string longline = "GET /" + std::string(9000, 'a') + " HTTP/1.1\r\nHost: h\r\n\r\n";
  EXPECT_EQ(parse(longline, r).status, 414);
  std::string many = "GET / HTTP/1.1\r\nHost: h\r\n";
  for (int i = 0; i < 200; ++i) many += "X-" + std::to_string(i) + ": v\r\n";
  Request r2;
  EXPECT_EQ(parse(many + "\r\n", r2).status, 431);
  Request r3;
  EXPECT_EQ(parse("GET / HTTP/1.1\r\nX: " + std::string(20000, 'v'), r3).status, 431) << "no end in sight";
}

TEST(ParseRequest, BadTargetsAreAnsweredWithoutLosingTheConnection) {
  for (const char* target : {"/%0a%ff", "/%ff", "/a%", "/a%zz", "/%c0%af", "/%ed%a0%80", "/x?k=%ff", "/x?k=%0d%0a"}) {
    Request r;
    auto p = parse(std::string("GET ") + target + " HTTP/1.1\r\nHost: h\r\n\r\n", r);
    EXPECT_EQ(p.kind, ParseResult::kComplete) << target;
    EXPECT_EQ(p.status, 400) << target;
    EXPECT_FALSE(p.reason.empty()) << target;
  }
}

TEST(ParseRequest, ConnectionAndBodies) {
  Request a;
  parse("GET / HTTP/1.0\r\n\r\n", a);
  EXPECT_FALSE(a.keep_alive);
  Request b;
  parse("GET / HTTP/1.0\r\nConnection: Keep-Alive\r\n\r\n", b);
  EXPECT_TRUE(b.keep_alive);
  Request c;
  parse("GET / HTTP/1.1\r\nHost: h\r\nConnection: close\r\n\r\n", c);
  EXPECT_FALSE(c.keep_alive);
  Request d;
  parse("POST / HTTP/1.1\r\nHost: h\r\nContent-Length: 5\r\n\r\nhello", d);
  EXPECT_TRUE(d.has_body);
  EXPECT_FALSE(d.keep_alive) << "a body we do not read ends the connection";
  Request e;
  parse("POST / HTTP/1.1\r\nHost: h\r\nTransfer-Encoding: chunked\r\n\r\n", e);
  EXPECT_TRUE(e.has_body);
  Request f;
  auto p = parse("GET http://example.test/a/b?q=1 HTTP/1.1\r\nHost: h\r\n\r\n", f);
  EXPECT_EQ(p.status, 0);
  EXPECT_EQ(f.path, "/a/b");
}

TEST(Utf8, Rfc3629) {
  EXPECT_TRUE(valid_utf8("plain"));
  EXPECT_TRUE(valid_utf8("h\xC3\xA9"));
  EXPECT_TRUE(valid_utf8("\xF0\x9F\x8F\xB0"));
  EXPECT_FALSE(valid_utf8("\xff"));
  EXPECT_FALSE(valid_utf8("\xC0\xAF"));          // overlong '/'
  EXPECT_FALSE(valid_utf8("\xE0\x80\xAF"));      // overlong
  EXPECT_FALSE(valid_utf8("\xED\xA0\x80"));      // surrogate
  EXPECT_FALSE(valid_utf8("\xF4\x90\x80\x80"));  // > U+10FFFF
  EXPECT_FALSE(valid_utf8("\xC3"));              // truncated
}

TEST(PercentDecode, PlusOnlyInQueries) {
  std::string out;
  ASSERT_TRUE(percent_decode("a+b%2B", false, out));
  EXPECT_EQ(out, "a+b+");
  ASSERT_TRUE(percent_decode("a+b%2B", true, out));
  EXPECT_EQ(out, "a b+");
  EXPECT_FALSE(percent_decode("%", false, out));
  EXPECT_FALSE(percent_decode("%4", false, out));
  EXPECT_FALSE(percent_decode("%g0", false, out));
}

}  // namespace
