// Option parsing: the table, the config file and the command line's precedence.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <random>

#include "http/options.h"

namespace fs = std::filesystem;
using namespace merian;
using namespace merian::server;
using merian::Result;

namespace {

class OptionsTest : public ::testing::Test {
 protected:
  void SetUp() override {
    root_ = fs::temp_directory_path() / ("merian-opts-" + std::to_string(std::random_device{}()));
    for (const char* d : {"client", "shaders", "config", "bin", "work"}) fs::create_directories(root_ / d);
    exe_ = root_ / "bin" / "merian-server";
  }
  void TearDown() override { fs::remove_all(root_); }
  void write_config(const std::string& text) { std::ofstream(root_ / "config" / "server.json") << text; }
  Result<ServerOptions> parse(std::vector<std::string> args, ExitCode* code = nullptr) {
    return parse_options(args, exe_, root_ / "work", code);
  }
  fs::path root_, exe_;
};

TEST_F(OptionsTest, DefaultsResolveAgainstTheRootFoundFromTheExecutable) {
  auto r = parse({});
  ASSERT_TRUE(r.ok()) << r.errors.front();
  const auto& o = *r.value;
  EXPECT_EQ(o.root, fs::weakly_canonical(root_));
  EXPECT_EQ(o.host, "127.0.0.1");
  EXPECT_EQ(o.port, 8080);
  EXPECT_EQ(o.client_dir, o.root / "client");
  EXPECT_EQ(o.styles_dir, o.root / "config/styles");
  EXPECT_EQ(o.draco_dir, o.root / "node_modules/draco3d");
  EXPECT_TRUE(o.tilesets.empty());
}

TEST_F(OptionsTest, CommandLineValuesBothForms) {
  auto r = parse({"--port", "0", "--host=0.0.0.0", "--tileset", "helsinki=data/h", "--tileset=b=/abs/b",
                  "--mount", "/cesium=/opt/cesium", "--threads", "4", "--access-log"});
  ASSERT_TRUE(r.ok()) << r.errors.front();
  const auto& o = *r.value;
  EXPECT_EQ(o.port, 0);
  EXPECT_EQ(o.host, "0.0.0.0");
  ASSERT_EQ(o.tilesets.size(), 2u);
  EXPECT_EQ(o.tilesets[0].first, "helsinki");
  EXPECT_EQ(o.tilesets[0].second, root_ / "work" / "data/h");  // CLI paths: relative to the cwd
  EXPECT_EQ(o.tilesets[1].second, "/abs/b");
  ASSERT_EQ(o.mounts.size(), 1u);
  EXPECT_EQ(o.mounts[0].first, "/cesium");
  EXPECT_EQ(o.threads, 4);
  EXPECT_TRUE(o.access_log);
}

TEST_F(OptionsTest, BadArgumentsAreNamed) {
  struct Case {
    std::vector<std::string> args;
    const char* needle;
  };
  for (auto& c : std::vector<Case>{{{"--bogus"}, "--bogus"},
                                   {{"--port"}, "needs a value"},
                                   {{"--port", "x"}, "integer"},
                                   {{"--port", "70000"}, "65535"},
                                   {{"--port", "1", "--port", "2"}, "twice"},
                                   {{"--tileset", "noequals"}, "NAME=DIR"},
                                   {{"--tileset", "../x=/d"}, "tileset name"},
                                   {{"--tileset", "a=/d", "--tileset", "a=/e"}, "twice"},
                                   {{"--mount", "cesium=/d"}, "mount prefix"},
                                   {{"--mount", "/tilesets=/d"}, "mount prefix"},
                                   {{"--mount", "/a/../b=/d"}, "mount prefix"},
                                   {{"--access-log=yes"}, "takes no value"},
                                   {{"positional"}, "unexpected argument"},
                                   {{"--thumbnail-min-size", "100", "--thumbnail-max-size", "50"}, "exceeds"}}) {
    ExitCode code = kExitOk;
    auto r = parse(c.args, &code);
    ASSERT_FALSE(r.ok()) << c.args.front();
    EXPECT_NE(r.errors.front().find(c.needle), std::string::npos) << r.errors.front();
    EXPECT_EQ(code, kExitArgs);
  }
}

TEST_F(OptionsTest, ConfigFileIsReadAndTheCommandLineWins) {
  write_config(R"({"$comment": "x", "port": 9000, "threads": 3, "tileset": ["a=tiles/a"],
                   "client_dir": "web", "thumbnail_max_sse": 8.5, "access_log": true})");
  auto r = parse({"--port", "9001"});
  ASSERT_TRUE(r.ok()) << r.errors.front();
  EXPECT_EQ(r.value->port, 9001);
  EXPECT_EQ(r.value->threads, 3);
  EXPECT_DOUBLE_EQ(r.value->thumbnail_max_sse, 8.5);
  EXPECT_TRUE(r.value->access_log);
  ASSERT_EQ(r.value->tilesets.size(), 1u);
  EXPECT_EQ(r.value->tilesets[0].second, r.value->root / "tiles/a");  // config paths: relative to the root
  EXPECT_EQ(r.value->client_dir, r.value->root / "web");
  // A repeatable option on the command line replaces the config's list.
  auto s = parse({"--tileset", "b=/b"});
  ASSERT_TRUE(s.ok());
  ASSERT_EQ(s.value->tilesets.size(), 1u);
  EXPECT_EQ(s.value->tilesets[0].first, "b");
}

TEST_F(OptionsTest, BadConfigFilesGiveTheConfigExitCode) {
  for (const char* text : {"not json", "[1]", R"({"prot": 1})", R"({"port": "x"})", R"({"root": "/"})",
                           R"({"port": [1]})"}) {
    write_config(text);
    ExitCode code = kExitOk;
    auto r = parse({}, &code);
    EXPECT_FALSE(r.ok()) << text;
    EXPECT_EQ(code, kExitConfig) << text;
  }
  ExitCode code = kExitOk;
  EXPECT_FALSE(parse({"--config", "/nonexistent/server.json"}, &code).ok());
  EXPECT_EQ(code, kExitConfig);
}

TEST_F(OptionsTest, TheRepositoryConfigParses) {
  // The committed config/server.json must hold only known keys.
  fs::path repo = fs::path(MERIAN_SOURCE_DIR);
  auto r = parse_options({"--root", repo.string()}, exe_, repo);
  ASSERT_TRUE(r.ok()) << r.errors.front();
  EXPECT_EQ(r.value->port, 8080);
}

TEST_F(OptionsTest, HelpComesFromTheTable) {
  auto r = parse({"--help"});
  ASSERT_TRUE(r.ok());
  EXPECT_TRUE(r.value->help);
  std::string help = usage_text();
  for (const char* name : {"--host", "--port", "--tileset", "--mount", "--client-dir", "--shaders-dir",
                           "--styles-dir", "--draco-dir", "--threads", "--root", "--config"})
    EXPECT_NE(help.find(name), std::string::npos) << name;
}

TEST(FindRepoRoot, WalksUp) {
  EXPECT_EQ(find_repo_root("/"), fs::path());
  fs::path repo = fs::path(MERIAN_SOURCE_DIR);
  EXPECT_EQ(find_repo_root(repo / "server" / "src"), repo);
}

}  // namespace
