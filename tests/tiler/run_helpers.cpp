#include "run_helpers.h"

#include <sys/wait.h>

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <unistd.h>

#include "metadata_conformance.h"
#include "test_meshes.h"

namespace fs = std::filesystem;

namespace merian::test {

namespace {
fs::path test_base() {
  static const fs::path base = [] {
    fs::path b = fs::temp_directory_path() / ("merian-tiler-test-" + std::to_string(::getpid()));
    fs::create_directories(b);
    std::atexit([] {
      std::error_code ec;
      fs::remove_all(fs::temp_directory_path() / ("merian-tiler-test-" + std::to_string(::getpid())), ec);
    });
    return b;
  }();
  return base;
}
}  // namespace

std::string fresh_dir(const std::string& name) {
  const fs::path base = test_base();
  const fs::path p = base / name;
  fs::remove_all(p);
  return p.string();
}

std::map<std::string, std::string> files_of(const std::string& dir) {
  std::map<std::string, std::string> out;
  for (const auto& e : fs::recursive_directory_iterator(dir)) {
    if (!e.is_regular_file()) continue;
    std::ifstream in(e.path(), std::ios::binary);
    std::stringstream ss;
    ss << in.rdbuf();
    out[fs::relative(e.path(), dir).string()] = ss.str();
  }
  return out;
}

Ran tiler(const std::string& args, Capture capture) {
  const std::string redirect = capture == Capture::err ? " 2>&1 >/dev/null" : " 2>/dev/null";
  const std::string cmd = std::string(MERIAN_TILER_BIN) + " " + args + redirect;
  Ran r;
  FILE* p = popen(cmd.c_str(), "r");
  if (!p) return r;
  char buf[4096];
  for (std::size_t n; (n = fread(buf, 1, sizeof buf, p)) > 0;) r.text.append(buf, n);
  const int st = pclose(p);
  r.code = WIFEXITED(st) ? WEXITSTATUS(st) : WIFSIGNALED(st) ? 128 + WTERMSIG(st) : -1;
  // (a shell that did not exec the tiler exits 128 + signal itself: the same code)
  return r;
}

std::string data(const std::string& name) { return std::string(MERIAN_TEST_DATA) + "/tiler/" + name; }

std::vector<std::string> leftovers(const std::string& out) {
  std::vector<std::string> v;
  const std::string prefix = "." + fs::path(out).filename().string() + ".tmp";
  for (const auto& e : fs::directory_iterator(fs::path(out).parent_path()))
    if (e.path().filename().string().rfind(prefix, 0) == 0) v.push_back(e.path().string());
  std::sort(v.begin(), v.end());
  return v;
}

ReadBack read_back(const std::string& dir) {
  ReadBack r;
  std::ifstream ts(dir + "/tileset.json"), rep(dir + "/report.json");
  if (ts) r.tileset = nlohmann::json::parse(ts);
  if (rep) r.report = nlohmann::json::parse(rep);
  if (!fs::exists(dir + "/tiles")) return r;
  for (const auto& e : fs::recursive_directory_iterator(dir + "/tiles"))
    if (e.path().extension() == ".glb") r.tiles.push_back(fs::relative(e.path(), dir).string());
  std::sort(r.tiles.begin(), r.tiles.end());
  for (const auto& rel : r.tiles) {
    {
      // The EXT_structural_metadata layout, byte by byte (what the official validator checks).
      std::ifstream in(dir + "/" + rel, std::ios::binary);
      const std::vector<uint8_t> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
      for (const auto& e : check_structural_metadata(bytes)) r.errors.push_back(rel + ": " + e);
    }
    // ground tiles (docs/tile-format.md "Ground features") hold flat areas clipped per square, not building solids
    if (rel.rfind("tiles/ground/", 0) == 0) {
      ++r.ground_tiles;
      continue;
    }
    // tree tiles (docs/tile-format.md "Trees") hold instanced prototypes, not buildings
    if (rel.rfind("tiles/trees/", 0) == 0) {
      ++r.tree_tiles;
      continue;
    }
    auto t = read_glb_file(dir + "/" + rel);
    if (!t.ok()) {
      r.errors.push_back(t.errors.front());
      continue;
    }
    const auto& props = t.value->properties;
    const std::size_t n = props["count"];
    std::vector<std::string> ids(n);
    for (std::size_t i = 0; i < n; ++i) {
      Feature f{rel, static_cast<uint32_t>(i), nlohmann::json::object()};
      for (const auto& [k, v] : props["properties"].items()) f.row[k] = v[i];
      const std::string id = f.row["source_id"];
      ids[i] = id;
      if (!r.features.emplace(id, f).second) ++r.duplicate_ids;
    }
    for (const auto& p : t.value->primitives) {
      r.triangles += p.indices.size() / 3;
      r.outline_pairs += p.outline.size() / 2;
      r.outline_not_triangle_edges += outline_pairs_not_triangle_edges(p.indices, p.outline);
      std::vector<bool> has(n, false);
      for (uint32_t v : p.feature_ids)
        if (v < n) has[v] = true;
      for (uint32_t f = 0; f < n; ++f) {
        if (!has[f]) continue;
        r.features[ids[f]].geometry = true;
        const auto c = check_closed(p.positions, p.feature_ids, p.indices, f);
        if (c.edges_not_twice || c.edges_same_direction) ++r.features_not_closed;
        if (c.volume <= 0) ++r.features_negative_volume;
        r.features[ids[f]].volume = c.volume;
      }
    }
  }
  return r;
}

}  // namespace merian::test
