// The access log: one valid JSON line per request, whatever bytes the request had.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "http/access_log.h"

using namespace merian::server;

namespace {

TEST(AccessLog, ControlBytesAndInvalidUtf8StayOnOneValidLine) {
  Request req;
  req.method = "GET";
  req.target = "/a\r\nfake: line\x1b[31m\xff\xC3\xA9";
  req.remote_addr = "127.0.0.1";
  Exchange x{req, 400, Route::kOther, 57, 0.0012};
  std::string line = access_log_line(x);
  ASSERT_FALSE(line.empty());
  EXPECT_EQ(line.back(), '\n');
  EXPECT_EQ(line.find('\n'), line.size() - 1) << "exactly one line";
  EXPECT_EQ(line.find('\r'), std::string::npos);
  EXPECT_EQ(line.find('\x1b'), std::string::npos);
  auto j = nlohmann::json::parse(line);
  EXPECT_EQ(j["status"], 400);
  EXPECT_EQ(j["route"], "other");
  EXPECT_EQ(j["bytes"], 57);
  EXPECT_EQ(j["target"], "/a\r\nfake: line\x1b[31m\\xff\xC3\xA9");
}

TEST(EscapeInvalidUtf8, KeepsValidSequences) {
  EXPECT_EQ(escape_invalid_utf8("ok \xC3\xA9"), "ok \xC3\xA9");
  EXPECT_EQ(escape_invalid_utf8("\xC0\xAF"), "\\xc0\\xaf");
  EXPECT_EQ(escape_invalid_utf8("\xE2\x82"), "\\xe2\\x82");
}

}  // namespace
