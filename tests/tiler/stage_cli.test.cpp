// The merian-tiler binary: exit codes, --help from the option table,
// inspect, atomic replacement of the output directory.
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "merian/exit_codes.h"
#include "run_helpers.h"

namespace fs = std::filesystem;

namespace {

struct Ran {
  int code;
  std::string out;
};

Ran sh(const std::string& args) {
  auto r = merian::test::tiler(args, merian::test::Capture::out);
  return {r.code, std::move(r.text)};
}

std::string fixture(const char* name) { return std::string(MERIAN_TEST_DATA) + "/tiler/" + name + ".geojson"; }

}  // namespace

TEST(Cli, HelpListsEveryOption) {
  const auto r = sh("--help");
  EXPECT_EQ(r.code, 0);
  for (const char* o : {"--output", "--max-features-per-tile", "--position-error", "--crease-angle", "--threads"})
    EXPECT_NE(r.out.find(o), std::string::npos) << o;
}

TEST(Cli, ExitCodesAreNamed) {
  using namespace merian;
  EXPECT_EQ(sh("").code, kExitArgs);
  EXPECT_EQ(sh("--no-such-option").code, kExitArgs);
  EXPECT_EQ(sh("--max-depth banana x -o y").code, kExitArgs);
  EXPECT_EQ(sh("--lod1 --lod1 x -o y").code, kExitArgs);  // not repeatable
  const std::string out = merian::test::fresh_dir("cli-missing");
  EXPECT_EQ(sh("/nonexistent/input.geojson -o " + out).code, kExitRead);
  EXPECT_FALSE(fs::exists(out));  // nothing written on failure
  EXPECT_EQ(sh("inspect /nonexistent.glb").code, kExitInspect);
  // --help lists every code this program uses
  const std::string help = sh("--help").out;
  for (int c : {kExitArgs, kExitRead, kExitEncode, kExitWrite, kExitInspect})
    EXPECT_NE(help.find(" " + std::to_string(c) + " "), std::string::npos) << c;
}

// Every numeric option goes through one parser (option_table.h number()): ranges, whole
// numbers for integral fields, no trailing garbage, --name=value.
TEST(Cli, NumericOptionsShareOneParser) {
  EXPECT_EQ(sh("--threads 2.5 x -o y").code, 101);         // int field: a whole number
  EXPECT_EQ(sh("--max-depth 31 x -o y").code, 101);        // above the range
  EXPECT_EQ(sh("--position-error 0 x -o y").code, 101);    // below the range
  EXPECT_EQ(sh("--crease-angle 30deg x -o y").code, 101);  // trailing garbage
  const std::string out = merian::test::fresh_dir("cli-numeric");
  EXPECT_EQ(sh(fixture("unclosed_rings") + " --max-depth=1e1 --threads 1 --position-error 0.01 --roof-angle 45.5 -q -o " + out).code, 0);
}

TEST(Cli, RefusesToReplaceAForeignDirectory) {
  const std::string out = merian::test::fresh_dir("cli-foreign");
  fs::create_directories(out);
  std::ofstream(out + "/precious.txt") << "keep me";
  EXPECT_EQ(sh(fixture("unclosed_rings") + " -o " + out).code, merian::kExitWrite);
  EXPECT_TRUE(fs::exists(out + "/precious.txt"));
}

TEST(Cli, ReplacesAPreviousOutputAndInspects) {
  const std::string out = merian::test::fresh_dir("cli-replace");
  ASSERT_EQ(sh(fixture("holes_touching_shell") + " -o " + out).code, 0);
  std::ofstream(out + "/tiles/stale.glb") << "old";
  // fewer buildings than before: replacing on purpose (the shrink guard is tests/tiler/hostile_runs.test.cpp)
  ASSERT_EQ(sh(fixture("unclosed_rings") + " -q --allow-shrink -o " + out).code, 0);
  EXPECT_FALSE(fs::exists(out + "/tiles/stale.glb"));  // a swap, not a merge
  for (const auto& e : fs::directory_iterator(fs::path(out).parent_path()))
    EXPECT_EQ(e.path().filename().string().find(".cli-replace.tmp"), std::string::npos) << "staging dir left behind";
  std::string glb;
  for (const auto& e : fs::recursive_directory_iterator(out + "/tiles"))
    if (e.path().extension() == ".glb") glb = e.path().string();
  const auto r = sh("inspect " + glb);
  ASSERT_EQ(r.code, 0);
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["properties"]["count"], 2);
  EXPECT_EQ(j["properties"]["properties"]["source_id"][0], "closed");
  EXPECT_FALSE(j["primitives"][0]["outline"].empty());
  EXPECT_EQ(r.out, merian::canonical_json(j));  // canonical: sorted keys, fixed layout
}

// --progress json: one JSON object a line on stderr, for batch logs; each stage
// starts and ends with a line, `done` and `buildings_done` never go back, and the
// leaves end with every building done.
TEST(Cli, ProgressJsonLines) {
  const std::string out = merian::test::fresh_dir("cli-progress");
  const auto r = merian::test::tiler(fixture("building_parts") + " --max-features-per-tile 1 -o " + out + " --progress json");
  const std::string& err = r.text;
  ASSERT_EQ(r.code, 0) << err;
  std::vector<nlohmann::json> lines;
  std::istringstream in(err);
  for (std::string line; std::getline(in, line);) {
    if (line.rfind("merian-tiler: ", 0) == 0) continue;  // the summary
    auto j = nlohmann::json::parse(line, nullptr, false);
    ASSERT_FALSE(j.is_discarded()) << "not JSON: " << line;
    lines.push_back(j);
  }
  std::vector<std::string> stages;
  for (const auto& j : lines)
    if (stages.empty() || stages.back() != j["stage"]) stages.push_back(j["stage"]);
  // levels are the command line's default: the inner tiles are their own stage
  EXPECT_EQ(stages, (std::vector<std::string>{"read", "tiles", "levels", "write"}));
  std::size_t tiles = 0;
  for (std::size_t i = 0; i < lines.size(); ++i) {
    const auto& j = lines[i];
    for (const char* k : {"done", "total", "buildings_done", "buildings_total", "elapsed_s", "eta_s"})
      EXPECT_TRUE(j.contains(k)) << k << " in " << j.dump();
    EXPECT_LE(j["done"], j["total"]);
    EXPECT_LE(j["buildings_done"], j["buildings_total"]);
    if (i > 0 && lines[i - 1]["stage"] == j["stage"]) {
      EXPECT_GE(j["done"], lines[i - 1]["done"]);
      EXPECT_GE(j["buildings_done"], lines[i - 1]["buildings_done"]);
    }
    if (j["stage"] == "tiles") tiles = j["total"];
  }
  EXPECT_GT(tiles, 1u);  // one building a tile: more than one leaf
  const auto last_tiles = *std::find_if(lines.rbegin(), lines.rend(), [](const auto& j) { return j["stage"] == "tiles"; });
  EXPECT_EQ(last_tiles["done"], last_tiles["total"]);
  EXPECT_EQ(last_tiles["buildings_done"], last_tiles["buildings_total"]);
  EXPECT_EQ(last_tiles["eta_s"], 0);
  std::ifstream report(out + "/report.json");
  const auto counts = nlohmann::json::parse(report)["counts"];
  EXPECT_EQ(last_tiles["total"], counts["tiles"]);
  EXPECT_EQ(lines.back()["stage"], "write");
}

TEST(Cli, ProgressModeIsChecked) {
  EXPECT_EQ(sh(fixture("building_parts") + " -o " + merian::test::fresh_dir("cli-progress-bad") + " --progress loud").code,
            merian::kExitArgs);
}
