// The tiler against hostile inputs and runs (the broken inputs are fixtures
// in tests/data/tiler): each case asserts the exit code, the message, that a
// previous output survives a refused run, and that no staging dir is left.
// Inputs too large to keep as files (rings of 9,000 to 300,000 vertices) are written by
// the test from a formula.
#include <gtest/gtest.h>

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <thread>

#include <cstdio>
#include <filesystem>
#include <fstream>

#include "merian/exit_codes.h"
#include "../../tiler/src/model/footprint_cap.h"
#include "../../tiler/src/pipeline/output_dir.h"
#include "run_helpers.h"

namespace fs = std::filesystem;

namespace {

using merian::test::data;
using merian::test::leftovers;
using merian::test::Ran;
using merian::test::tiler;

// The reason report.json gives for `id` in `incomplete`, or "".
std::string incomplete_reason(const nlohmann::json& report, const std::string& id) {
  for (const auto& e : report["incomplete"])
    if (e["id"] == id) return e["reason"];
  return "";
}

}  // namespace

// Issue: one NaN or 1e308 coordinate crashed the run (SIGSEGV in leaf content
// after a non-finite centroid). Now the building is refused with the point
// and the reason; every other building tiles.
TEST(HostileInput, NonFiniteCoordinatesRefuseTheBuildingOnly) {
  struct Case {
    std::string input;
    std::vector<std::string> good;
    std::vector<std::pair<std::string, std::string>> refused;  // id, reason prefix
  };
  const std::vector<Case> cases = {
      {data("nonfinite_coordinates.geojson"),
       {"good_west", "good_east"},
       {{"huge_lon", "longitude outside ±180 (lon 1e+308"}, {"inf_lat", "non-finite coordinate (lon 24.9407, lat inf)"}}},
      {data("out_of_range_coordinates.geojson"),
       {"good"},
       {{"lon_512", "longitude outside ±180 (lon 512, lat 60.17009) at outer ring 0 point 2"},
        {"lat_95", "latitude outside ±90 (lon 24.9407, lat 95) at outer ring 0 point 3"}}},
  };
  for (const auto& c : cases) {
    SCOPED_TRACE(c.input);
    const std::string out = merian::test::fresh_dir("hostile-coords");
    const Ran r = tiler(c.input + " -q -o " + out);
    ASSERT_EQ(r.code, merian::kExitOk) << r.text;
    const auto back = merian::test::read_back(out);
    EXPECT_TRUE(back.errors.empty()) << back.errors.front();
    for (const auto& id : c.good) {
      ASSERT_TRUE(back.features.count(id)) << id;
      EXPECT_TRUE(back.features.at(id).geometry) << id;
    }
    for (const auto& [id, why] : c.refused) {
      EXPECT_FALSE(back.features.count(id)) << id;
      EXPECT_EQ(incomplete_reason(back.report, id).rfind(why, 0), 0u) << id << ": " << incomplete_reason(back.report, id);
    }
    EXPECT_EQ(back.report["counts"]["incomplete"], c.refused.size());
    EXPECT_EQ(back.report["counts"]["buildings_out"], c.good.size());
    // the frame comes from the good buildings only (the origin was at lon 512)
    EXPECT_NEAR(back.report["input"]["origin"]["lon"].get<double>(), 24.94, 0.01) << back.report["input"].dump();
    EXPECT_TRUE(leftovers(out).empty());
  }
}

namespace {

// A good previous output in a fresh dir: holes_touching_shell (its buildings).
std::string previous_output(const std::string& name) {
  const std::string out = merian::test::fresh_dir(name);
  const Ran r = tiler(data("holes_touching_shell.geojson") + " -q -o " + out);
  EXPECT_EQ(r.code, 0) << r.text;
  return out;
}

struct Signalled {
  pid_t pid = -1;
  bool exited = false;  // by exit(), not killed
  int code = -1;
  std::string err;
};

// A child process with the CLI's interrupt handler writes into a staging
// dir of `out` (a 1 MiB tile, or a file that it then commits, swapping the
// output in) and sends itself SIGTERM, so the signal lands inside the write
// stage or just after the swap. Returns how it ended and what it wrote to stderr.
Signalled sigterm_while_writing(const std::string& out, bool commit) {
  const std::string err = merian::test::fresh_dir(fs::path(out).filename().string() + ".err");
  Signalled s;
  s.pid = fork();
  if (s.pid == 0) {
    std::freopen(err.c_str(), "w", stderr);
    merian::install_interrupt_handler();
    auto dir = merian::OutputDir::begin(out);
    if (!dir.ok()) _exit(98);
    const bool ok = commit ? dir.value->write("new.txt", std::string("new")).ok() && dir.value->commit().ok()
                           : dir.value->write("tiles/0/0/0.glb", std::string(1 << 20, 'x')).ok();
    if (!ok) _exit(98);
    kill(getpid(), SIGTERM);
    for (int i = 0; i < 100; ++i) sleep(1);  // the handler ends the process
    _exit(99);
  }
  if (s.pid < 0) return s;
  int st = 0;
  waitpid(s.pid, &st, 0);
  s.exited = WIFEXITED(st);
  s.code = s.exited ? WEXITSTATUS(st) : -1;
  std::ifstream in(err);
  s.err.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  return s;
}

}  // namespace

// Issue: an empty or partial result (a PBF cut at a blob boundary, a GeoJSON
// whose every feature is invalid) replaced a good tileset with exit 0. The
// guard counts buildings with geometry, not rows: rows that parse but whose
// outlines all fail are as empty as no input, and the refusal names them.
TEST(HostileRun, EmptyResultDoesNotReplaceAPreviousOutput) {
  const std::string out = previous_output("guard-empty");
  const auto before = merian::test::files_of(out);
  const auto prev_report = merian::test::read_back(out).report;
  const long prev = prev_report["counts"]["buildings_with_geometry"];
  ASSERT_GT(prev, 0);
  ASSERT_EQ(prev_report["counts"]["buildings_out"], prev);
  const std::string has = ", the previous output has " + std::to_string(prev);
  struct Case {
    const char* input;
    std::string why;
  };
  // nothing to tile; one polygon where there were four; four rows, one with geometry
  // (the old guard counted rows and took it); rows whose outlines all fail
  for (const auto& [input, why] :
       {Case{"empty.geojson", "with an empty result (0 buildings with geometry" + has + ")"},
        Case{"not_polygons.geojson", "with a result below 90 % of it (1 buildings with geometry" + has +
                                         "; without geometry: a_line (geometry is not a polygon), a_point (geometry is "
                                         "not a polygon), no_geometry (no geometry))"},
        Case{"zero_area.geojson", "with a result below 90 % of it (1 buildings with geometry" + has +
                                      "; without geometry: flat_line (zero_area_ring,no_footprint), one_point "
                                      "(duplicate_vertices,zero_area_ring,no_footprint), sliver (duplicate_vertices,"
                                      "zero_area_ring,no_footprint))"},
        Case{"broken/geojson_degenerate_outlines.geojson",
             "with an empty result (0 buildings with geometry" + has +
                 "; without geometry: empty_ring (zero_area_ring,no_footprint), flat_line (zero_area_ring,no_footprint), "
                 "one_point (duplicate_vertices,zero_area_ring,no_footprint) and 3 more)"}}) {
    SCOPED_TRACE(input);
    const Ran r = tiler(data(input) + " -q -o " + out);
    EXPECT_EQ(r.code, merian::kExitShrink) << r.text;
    EXPECT_NE(r.text.find(out + ": refusing to replace it " + why + "; --allow-shrink replaces it anyway"),
              std::string::npos)
        << r.text;
    EXPECT_EQ(merian::test::files_of(out), before);  // byte for byte
    EXPECT_TRUE(leftovers(out).empty());
  }
  // into a fresh directory an empty result is still a valid (empty) tileset
  const std::string fresh = merian::test::fresh_dir("guard-empty-fresh");
  EXPECT_EQ(tiler(data("empty.geojson") + " -q -o " + fresh).code, 0);
  // and --allow-shrink replaces the previous output with it
  EXPECT_EQ(tiler(data("broken/geojson_degenerate_outlines.geojson") + " -q --allow-shrink -o " + out).code, 0);
  EXPECT_EQ(merian::test::read_back(out).report["counts"]["buildings_with_geometry"], 0);
}

// The drop guard: fewer than 90 % of the previous buildings_out is refused,
// naming both counts; the same count replaces it.
TEST(HostileRun, LargeDropIsRefusedUnlessAllowed) {
  const std::string out = previous_output("guard-drop");
  // the same count replaces it (the guard reads report.json, not the tiles)
  EXPECT_EQ(tiler(data("holes_touching_shell.geojson") + " -q -o " + out).code, 0);
  // pretend the previous run had 10 times the buildings (a city cut short now)
  const std::string report = out + "/report.json";
  auto j = merian::test::read_back(out).report;
  const long real = j["counts"]["buildings_with_geometry"];
  j["counts"]["buildings_with_geometry"] = real * 10;
  std::ofstream(report) << j.dump();
  const auto before = merian::test::files_of(out);
  const Ran r = tiler(data("holes_touching_shell.geojson") + " -q -o " + out);
  EXPECT_EQ(r.code, merian::kExitShrink) << r.text;
  EXPECT_NE(r.text.find("below 90 % of it (" + std::to_string(real) + " buildings with geometry, the previous output has " +
                       std::to_string(real * 10) + ")"),
            std::string::npos)
      << r.text;
  EXPECT_NE(r.text.find("--allow-shrink"), std::string::npos);
  EXPECT_EQ(merian::test::files_of(out), before);
  EXPECT_TRUE(leftovers(out).empty());
  // with the option: replaced
  EXPECT_EQ(tiler(data("holes_touching_shell.geojson") + " -q --allow-shrink -o " + out).code, 0);
  EXPECT_EQ(merian::test::read_back(out).report["counts"]["buildings_with_geometry"], real);
  // a previous report without buildings_with_geometry (older runs) is compared by its rows
  j.erase("counts");
  j["counts"] = {{"buildings_out", real * 10}};
  std::ofstream(report) << j.dump();
  const Ran old = tiler(data("holes_touching_shell.geojson") + " -q -o " + out);
  EXPECT_EQ(old.code, merian::kExitShrink) << old.text;
  EXPECT_NE(old.text.find("below 90 % of it (" + std::to_string(real) + " buildings, the previous output has " +
                          std::to_string(real * 10) + ")"),
            std::string::npos)
      << old.text;
}

// Issue: kill -9 left a hidden .OUT.tmp-* dir that no later run removed.
// Staging dirs carry their run's pid; the next run removes those whose run
// is gone and leaves those of live runs alone.
TEST(HostileRun, StaleStagingDirsOfDeadRunsAreRemoved) {
  const std::string out = previous_output("stale");
  const pid_t dead = fork();
  if (dead == 0) _exit(0);
  ASSERT_GT(dead, 0);
  waitpid(dead, nullptr, 0);  // reaped: the pid is gone
  const fs::path parent = fs::path(out).parent_path();
  const fs::path stale = parent / (".stale.tmp-" + std::to_string(dead) + "-a1b2c3");
  const fs::path live = parent / (".stale.tmp-" + std::to_string(getpid()) + "-d4e5f6");
  for (const auto& d : {stale, live}) {
    fs::create_directories(d / "tiles");
    std::ofstream(d / "tiles" / "0.glb") << "partial";
  }
  const Ran r = tiler(data("holes_touching_shell.geojson") + " -o " + out);
  EXPECT_EQ(r.code, 0) << r.text;
  EXPECT_FALSE(fs::exists(stale));
  EXPECT_NE(r.text.find("removed the stale staging dir " + stale.string()), std::string::npos) << r.text;
  EXPECT_TRUE(fs::exists(live / "tiles" / "0.glb"));  // its run (this test) is alive
  fs::remove_all(live);
  EXPECT_TRUE(leftovers(out).empty());
}

// Issue: no SIGTERM handler. A SIGTERM while the output is being written
// removes the staging dir and exits with kExitInterrupted; the previous
// output is untouched. The run is a child process with the CLI's handler
// and an output half written, so the signal lands inside the write stage.
TEST(HostileRun, SigtermRemovesTheStagingDir) {
  const std::string out = previous_output("sigterm");
  const auto before = merian::test::files_of(out);
  const Signalled s = sigterm_while_writing(out, /*commit=*/false);
  ASSERT_TRUE(s.exited);
  EXPECT_EQ(s.code, merian::kExitInterrupted);
  EXPECT_NE(s.err.find("merian-tiler: SIGTERM: stopped, removed " + fs::path(out).parent_path().string() + "/.sigterm.tmp-" +
                       std::to_string(s.pid) + "-"),
            std::string::npos)
      << s.err;
  EXPECT_TRUE(leftovers(out).empty());
  EXPECT_EQ(merian::test::files_of(out), before);
}

// Issue: a -o that is a symlink (release switching) was replaced by a real
// directory. The link stays; the directory it points to is replaced.
TEST(HostileRun, SymlinkedOutputStaysASymlink) {
  const std::string target = previous_output("release-a");
  const std::string link = merian::test::fresh_dir("current");
  fs::create_symlink(target, link);
  const Ran r = tiler(data("unclosed_rings.geojson") + " -q --allow-shrink -o " + link);
  ASSERT_EQ(r.code, 0) << r.text;
  EXPECT_TRUE(fs::is_symlink(link));
  EXPECT_EQ(fs::read_symlink(link), fs::path(target));
  EXPECT_TRUE(merian::test::read_back(link).features.count("closed"));
  EXPECT_TRUE(leftovers(target).empty());
  EXPECT_TRUE(leftovers(link).empty());
}

// Output errors name the path and the errno.
TEST(HostileRun, OutputErrorsNameTheErrno) {
  const std::string dir = merian::test::fresh_dir("errno");
  fs::create_directories(dir);
  std::ofstream(dir + "/file") << "a file, not a directory";
  const Ran r = tiler(data("unclosed_rings.geojson") + " -q -o " + dir + "/file/out");
  EXPECT_EQ(r.code, merian::kExitWrite);
  EXPECT_NE(r.text.find(dir + "/file: cannot create it: Not a directory"), std::string::npos) << r.text;
}

// Issue: a 5-vertex 10° × 10° outline took 16 s and 5.7 GB in
// apply_building_parts (a 100 m grid over its box, with no parts at all).
// The parts stage's work is now bounded by the part count; the ctest
// timeout is the bound this test checks.
TEST(HostileInput, HugeOutlineWithoutPartsIsCheap) {
  const std::string out = merian::test::fresh_dir("huge-outline");
  const Ran r = tiler(data("huge_outline.geojson") + " -q --lod1 -o " + out);
  ASSERT_EQ(r.code, merian::kExitOk) << r.text;
  const auto back = merian::test::read_back(out);
  EXPECT_TRUE(back.features.count("small") && back.features.at("small").geometry);
  EXPECT_EQ(back.report["counts"]["buildings_out"], 2);
}

namespace {

// A GeoJSON FeatureCollection of `features` (already JSON) into dir/name.
std::string write_geojson(const std::string& dir, const std::string& name, const std::vector<nlohmann::json>& features) {
  fs::create_directories(dir);
  const std::string path = dir + "/" + name;
  std::ofstream(path) << nlohmann::json{{"type", "FeatureCollection"}, {"features", features}}.dump();
  return path;
}

// A building with one ring (lon/lat) and properties.
nlohmann::json building(const std::string& id, const std::vector<std::pair<double, double>>& ring, nlohmann::json props) {
  nlohmann::json coords = nlohmann::json::array();
  for (const auto& [x, y] : ring) coords.push_back({x, y});
  coords.push_back(coords.front());
  props["id"] = id;
  return {{"type", "Feature"}, {"properties", props}, {"geometry", {{"type", "Polygon"}, {"coordinates", {coords}}}}};
}

// n vertices around (lon, lat), radii alternating 50 m and 35 m (n/2 reflex).
std::vector<std::pair<double, double>> star(std::size_t n, double lon, double lat) {
  std::vector<std::pair<double, double>> r;
  for (std::size_t i = 0; i < n; ++i) {
    const double a = 2 * M_PI * static_cast<double>(i) / static_cast<double>(n), m = i % 2 ? 35 : 50;
    r.push_back({lon + m * std::cos(a) / (111320 * std::cos(lat * M_PI / 180)), lat + m * std::sin(a) / 111320});
  }
  return r;
}

// n vertices around (lon, lat), radii alternating `radius` and half a metre more.
std::vector<std::pair<double, double>> fringed_circle(std::size_t n, double lon, double lat, double radius) {
  std::vector<std::pair<double, double>> r;
  for (std::size_t i = 0; i < n; ++i) {
    const double a = 2 * M_PI * static_cast<double>(i) / static_cast<double>(n), m = radius + (i % 2) * 0.5;
    r.push_back({lon + m * std::cos(a) / (111320 * std::cos(lat * M_PI / 180)), lat + m * std::sin(a) / 111320});
  }
  return r;
}

// Tiles `input` twice into dir/out0 and dir/out1: each must exit 0 and pass
// `check`, and the two outputs must be the same bytes (report.json aside: its timings).
template <class Check>
void tile_twice(const std::string& dir, const std::string& input, Check check) {
  std::map<std::string, std::string> first;
  for (int run = 0; run < 2; ++run) {
    const std::string out = dir + "/out" + std::to_string(run);
    const Ran r = tiler(input + " -q -o " + out);
    ASSERT_EQ(r.code, merian::kExitOk) << r.text;
    check(merian::test::read_back(out));
    auto files = merian::test::files_of(out);
    files.erase("report.json");
    if (run == 0) first = files;
    else EXPECT_EQ(files, first);
  }
}

}  // namespace

// Issue: a 10^6-vertex ring took minutes. Over kMaxFootprintVertices
// (src/model/footprint_cap.h) the footprint is simplified to the cap: the
// building tiles, names footprint_vertex_cap in its row and report.json,
// and two runs give the same bytes.
TEST(HostileInput, VertexCapBoundsAHugeRing) {
  const std::string dir = merian::test::fresh_dir("vertex-cap");
  const std::string input = write_geojson(dir, "in.geojson",
                                          {building("ring", fringed_circle(300000, 24.94, 60.17, 200), {{"height", 10}}),
                                           building("house", fringed_circle(40, 24.95, 60.17, 10), {{"height", 8}})});
  tile_twice(dir, input, [&](const merian::test::ReadBack& back) {
    ASSERT_TRUE(back.features.count("ring"));
    EXPECT_TRUE(back.features.at("ring").geometry);
    const std::string fb = back.features.at("ring").row["fallbacks"];
    EXPECT_NE(fb.find("footprint_vertex_cap"), std::string::npos) << fb;
    EXPECT_EQ(back.features.at("house").row["fallbacks"], "");
    EXPECT_EQ(back.report["fallbacks"]["footprint_vertex_cap"], 1);
    EXPECT_LT(back.report["counts"]["vertices"].get<long>(), 40 * static_cast<long>(merian::kMaxFootprintVertices));
  });
}

// Issue: the wall-clock skeleton timeout turned a hipped roof flat on a busy
// machine. A roof over the count bounds (skeleton.h) takes the flat roof,
// named in its row and counted in report.json, in every run alike; nothing
// in the report says the output depends on the load.
TEST(HostileInput, RoofOverTheWorkBoundFallsBackTheSameWayEveryRun) {
  const std::string dir = merian::test::fresh_dir("bounded-roof");
  const std::string input = write_geojson(
      dir, "in.geojson",
      {building("star", star(1200, 24.94, 60.17), {{"height", 12}, {"roof:shape", "hipped"}}),
       building("house", {{24.95, 60.17}, {24.9502, 60.17}, {24.9502, 60.1701}, {24.95, 60.1701}},
                {{"height", 8}, {"roof:shape", "hipped"}})});
  tile_twice(dir, input, [&](const merian::test::ReadBack& back) {
    ASSERT_TRUE(back.features.count("star"));
    EXPECT_TRUE(back.features.at("star").geometry);
    const std::string fb = back.features.at("star").row["fallbacks"];
    EXPECT_NE(fb.find("roof_skeleton_bounded"), std::string::npos) << fb;
    EXPECT_NE(fb.find("roof_flat"), std::string::npos) << fb;
    EXPECT_EQ(back.features.at("house").row["fallbacks"], "");
    EXPECT_EQ(back.report["fallbacks"]["roof_skeleton_bounded"], 1);
    EXPECT_FALSE(back.report.contains("load_dependent"));
  });
}

// Issue: a signal after the swap exited 123 ("stopped") though the new
// output was complete. After the swap it exits 0 and says the output is in place.
TEST(HostileRun, SignalAfterTheSwapSaysTheOutputIsComplete) {
  const std::string out = previous_output("late-signal");
  const Signalled s = sigterm_while_writing(out, /*commit=*/true);
  ASSERT_TRUE(s.exited);
  EXPECT_EQ(s.code, merian::kExitOk);
  EXPECT_NE(s.err.find("merian-tiler: SIGTERM after the new output was in place: " + out + " is complete"), std::string::npos)
      << s.err;
  EXPECT_TRUE(fs::exists(out + "/new.txt"));
  EXPECT_TRUE(leftovers(out).empty());
}

// A real kill -9 of merian-tiler while it works on a large input (twelve
// 9,000-vertex rings, each under the vertex cap): the previous output is
// untouched byte for byte, and the next run removes the staging dir the
// killed one left.
TEST(HostileRun, KillNineMidRunLeavesThePreviousOutput) {
  std::vector<nlohmann::json> rings;
  for (int k = 0; k < 12; ++k)
    rings.push_back(building("ring" + std::to_string(k), fringed_circle(9000, 24.94 + 0.01 * (k % 4), 60.17 + 0.005 * (k / 4), 200),
                             {{"height", 10}}));
  const std::string input = write_geojson(merian::test::fresh_dir("kill9-in"), "rings.geojson", rings);
  // what the run writes when nothing stops it
  const std::string whole = merian::test::fresh_dir("kill9-whole") + "/out";
  ASSERT_EQ(tiler(input + " -q --lod1 -o " + whole).code, 0);
  const auto complete = merian::test::files_of(whole);
  // The staging dir lives only while the tiles are written, a short window on a busy
  // machine: a run that ends before the kill lands in it, or whose kill lands after the
  // swap (the staging path then holds the previous output until it is removed), is tried
  // again (up to 5 times), each against a fresh previous output.
  for (int attempt = 0; attempt < 5; ++attempt) {
    const std::string out = previous_output("kill9");
    const auto before = merian::test::files_of(out);
    const pid_t pid = fork();
    if (pid == 0) {
      std::freopen("/dev/null", "w", stderr);
      // LoD1: the prisms' walls make the large output; roofs would only lengthen the stages before it
      execl(MERIAN_TILER_BIN, MERIAN_TILER_BIN, input.c_str(), "-q", "--lod1", "--allow-shrink", "-o", out.c_str(), nullptr);
      _exit(97);
    }
    ASSERT_GT(pid, 0);
    // kill it once its staging dir exists (the run is past reading and repair)
    bool staged = false, exited = false;
    int st = 0;
    for (int i = 0; i < 90000 && !staged && !exited; ++i) {  // 90 s: the suite runs it beside other tests
      staged = !leftovers(out).empty();
      if (!staged) {
        exited = waitpid(pid, &st, WNOHANG) == pid;
        std::this_thread::sleep_for(std::chrono::milliseconds(1));
      }
    }
    if (!exited) {
      kill(pid, SIGKILL);
      waitpid(pid, &st, 0);
    }
    if (exited || !(WIFSIGNALED(st) && WTERMSIG(st) == SIGKILL)) continue;  // ended before the kill: again
    ASSERT_TRUE(staged) << "the run never began its output";
    const auto after = merian::test::files_of(out);
    if (after != before) {
      // never a partial output: the kill came after the swap, and the output is whole
      ASSERT_EQ(after, complete) << "the output is neither the previous one nor the whole new one";
      continue;
    }
    const auto left = leftovers(out);
    ASSERT_EQ(left.size(), 1u);  // what kill -9 leaves
    const Ran next = tiler(data("holes_touching_shell.geojson") + " -o " + out);
    EXPECT_EQ(next.code, 0) << next.text;
    EXPECT_NE(next.text.find("removed the stale staging dir " + left.front()), std::string::npos) << next.text;
    EXPECT_TRUE(leftovers(out).empty());
    return;
  }
  FAIL() << "in 5 runs the kill never landed while the staging dir existed";
}
