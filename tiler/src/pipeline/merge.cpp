// `merian-tiler merge OUT SHARD_DIR...` (docs/tile-format.md "Shards"): one
// tileset over the outputs of a complete set of --shard runs. The shards'
// tile URIs are global (tiles/<level>/<x>/<y>.glb of the shard grid's tree,
// ground squares of the whole input's grid, each in one share), so their files
// go side by side into OUT, hard-linked where the file system allows; the
// root of tileset.json holds the shards' roots as children. Checked first:
// every shard's output is whole (tileset.json and report.json parse, every
// content exists, every .glb is as long as its header says, and every file
// has the SHA-256 its manifest.json lists) and all were made by the same
// options from the same input.
#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>

#include "manifest.h"
#include "merian/tiler.h"
#include "output_dir.h"
#include "output_guard.h"

namespace merian {
namespace {

namespace fs = std::filesystem;
using json = nlohmann::json;
using R = Result<MergeOutcome>;

struct Shard {
  std::string dir;
  json report, tileset;
  Manifest manifest;
  std::vector<std::string> files;  // every content URI, in tree order
};

R refuse(MergeError e, std::string why) {
  R r = R::failure(std::move(why));
  r.value = MergeOutcome{e, {}};
  return r;
}

Result<json> read_json(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  if (!in) return Result<json>::failure(p.string() + ": missing");
  json j = json::parse(in, nullptr, /*allow_exceptions=*/false);
  if (j.is_discarded() || !j.is_object()) return Result<json>::failure(p.string() + ": not a JSON object");
  return Result<json>::success(std::move(j));
}

void content_uris(const json& tile, std::vector<std::string>& out) {
  if (auto c = tile.find("content"); c != tile.end() && c->is_object() && c->contains("uri") && (*c)["uri"].is_string())
    out.push_back((*c)["uri"].get<std::string>());
  if (auto k = tile.find("children"); k != tile.end() && k->is_array())
    for (const auto& t : *k) content_uris(t, out);
}

// "" when the file is a whole glTF binary (magic, version 2, the header's length = the file's).
std::string check_glb(const fs::path& p) {
  std::error_code ec;
  const auto size = fs::file_size(p, ec);
  if (ec || !fs::is_regular_file(p)) return "missing";
  std::ifstream in(p, std::ios::binary);
  uint32_t h[3] = {0, 0, 0};
  if (size < 12 || !in.read(reinterpret_cast<char*>(h), sizeof h)) return "shorter than a glTF header";
  if (h[0] != 0x46546C67u) return "not a glTF binary (bad magic)";
  if (h[1] != 2) return "glTF version " + std::to_string(h[1]) + ", not 2";
  if (h[2] != size) return "truncated or padded: the header says " + std::to_string(h[2]) + " bytes, the file has " + std::to_string(size);
  return "";
}

Result<Shard> read_shard(const std::string& dir) {
  using RS = Result<Shard>;
  Shard s;
  s.dir = dir;
  if (!fs::is_directory(dir)) return RS::failure(dir + ": not a directory");
  auto rep = read_json(fs::path(dir) / "report.json");
  if (!rep.ok()) return RS::failure(rep.errors.front());
  s.report = std::move(*rep.value);
  auto ts = read_json(fs::path(dir) / "tileset.json");
  if (!ts.ok()) return RS::failure(ts.errors.front());
  s.tileset = std::move(*ts.value);
  if (!s.tileset.contains("root") || !s.tileset["root"].is_object() || !s.tileset["root"].contains("transform"))
    return RS::failure(dir + "/tileset.json: no root tile with a transform");
  if (!s.report.contains("counts") || !s.report["counts"].is_object()) return RS::failure(dir + "/report.json: no counts");
  content_uris(s.tileset["root"], s.files);
  for (const auto& uri : s.files) {
    if (uri.empty() || uri.front() == '/' || uri.find("..") != std::string::npos)
      return RS::failure(dir + "/tileset.json: content URI '" + uri + "' leaves the shard's directory");
    const fs::path p = fs::path(dir) / uri;
    const std::string why = p.extension() == ".glb" ? check_glb(p) : (fs::is_regular_file(p) ? "" : "missing");
    if (!why.empty()) return RS::failure(p.string() + ": " + why);
  }
  // the bytes as the run wrote them: every file its manifest lists, and every content listed
  auto m = read_manifest(dir);
  if (!m.ok()) return RS::failure(m.errors.front() + " (not the output of a finished run)");
  s.manifest = std::move(*m.value);
  for (const char* f : {"tileset.json", "report.json"})
    if (!s.manifest.files.count(f)) return RS::failure(dir + "/manifest.json: does not list " + f);
  for (const auto& uri : s.files)
    if (!s.manifest.files.count(uri)) return RS::failure(dir + "/manifest.json: does not list " + uri);
  if (const std::string bad = verify_files(dir, s.manifest); !bad.empty()) return RS::failure(bad);
  return RS::success(std::move(s));
}

// The first key path where two JSON values differ ("" when equal).
std::string first_difference(const json& a, const json& b, const std::string& at = "") {
  if (a.is_object() && b.is_object()) {
    std::set<std::string> keys;
    for (auto it = a.begin(); it != a.end(); ++it) keys.insert(it.key());
    for (auto it = b.begin(); it != b.end(); ++it) keys.insert(it.key());
    for (const auto& k : keys) {
      const std::string path = at.empty() ? k : at + "." + k;
      if (!a.contains(k) || !b.contains(k)) return path;
      if (auto d = first_difference(a[k], b[k], path); !d.empty()) return d;
    }
    return "";
  }
  return a == b ? "" : (at.empty() ? "(value)" : at);
}

// Numbers of `from` added into `into`, key by key (objects recursively); other values kept from `into`.
void add_numbers(json& into, const json& from) {
  for (auto it = from.begin(); it != from.end(); ++it) {
    if (!into.contains(it.key())) { into[it.key()] = it.value(); continue; }
    json& v = into[it.key()];
    if (v.is_number_unsigned() && it->is_number_unsigned()) v = v.get<uint64_t>() + it->get<uint64_t>();
    else if (v.is_number_integer() && it->is_number_integer()) v = v.get<int64_t>() + it->get<int64_t>();
    else if (v.is_number() && it->is_number()) v = v.get<double>() + it->get<double>();
    else if (v.is_object() && it->is_object()) add_numbers(v, *it);
  }
}

using Mat = std::array<double, 16>;  // column-major 4x4
Mat matrix(const json& m) {
  Mat out{};
  for (int i = 0; i < 16; ++i) out[i] = m[i].get<double>();
  return out;
}

// The shards' roots (each in its own frame when it has content, docs/tile-format.md
// "Frames"); their boxes, taken to ECEF by their transforms, are enclosed in a box
// along the first root's axes. The input's frame itself is compared by report.json
// input.origin.
json enclosing_box(const std::vector<const json*>& roots) {
  const Mat r0 = matrix((*roots[0])["transform"]);
  double lo[3] = {1e300, 1e300, 1e300}, hi[3] = {-1e300, -1e300, -1e300};
  for (const json* root : roots) {
    const Mat m = matrix((*root)["transform"]);
    const json& b = (*root)["boundingVolume"]["box"];
    for (int corner = 0; corner < 8; ++corner) {
      double p[3];  // the corner in the root tile's frame
      for (int k = 0; k < 3; ++k) {
        p[k] = b[k].get<double>();
        for (int axis = 0; axis < 3; ++axis) p[k] += ((corner >> axis) & 1 ? 1 : -1) * b[3 + 3 * axis + k].get<double>();
      }
      double e[3];  // ECEF
      for (int row = 0; row < 3; ++row) e[row] = m[row] * p[0] + m[4 + row] * p[1] + m[8 + row] * p[2] + m[12 + row];
      for (int axis = 0; axis < 3; ++axis) {  // along the frame's axes (R orthonormal: Rᵀ e)
        const double t = r0[4 * axis] * e[0] + r0[4 * axis + 1] * e[1] + r0[4 * axis + 2] * e[2];
        lo[axis] = std::min(lo[axis], t), hi[axis] = std::max(hi[axis], t);
      }
    }
  }
  json box = json::array({0.0, 0.0, 0.0});
  for (int row = 0; row < 3; ++row) {
    double c = 0;
    for (int axis = 0; axis < 3; ++axis) c += r0[4 * axis + row] * (lo[axis] + hi[axis]) / 2;
    box[row] = c;
  }
  for (int axis = 0; axis < 3; ++axis)
    for (int row = 0; row < 3; ++row) box.push_back(r0[4 * axis + row] * std::max((hi[axis] - lo[axis]) / 2, 0.01));
  return box;
}

json merged_tileset(const std::vector<Shard>& shards) {
  std::vector<const json*> roots;
  double error = 0;
  for (const auto& s : shards) {
    error = std::max(error, s.tileset.value("geometricError", 0.0));
    // a share without buildings may still hold ground squares; one with neither is left out
    const json& r = s.tileset["root"];
    if (r.contains("content") || (r.contains("children") && !r["children"].empty())) roots.push_back(&r);
  }
  if (roots.empty()) return shards.front().tileset;  // every share empty: the shards' own empty tileset
  json kids = json::array();
  double root_error = 0;
  for (const json* r : roots) kids.push_back(*r), root_error = std::max(root_error, (*r)["geometricError"].get<double>());
  json out = shards.front().tileset;
  out["geometricError"] = error;
  out["root"] = {{"boundingVolume", {{"box", enclosing_box(roots)}}},
                 {"geometricError", root_error},
                 {"refine", "ADD"},
                 {"children", std::move(kids)}};
  return out;
}

json merged_report(const std::vector<Shard>& shards, double merge_ms) {
  json out = shards.front().report;
  out.erase("shard");
  json incomplete = json::array(), listed = json::array();
  double total_ms = 0, max_ms = 0;
  for (std::size_t i = 0; i < shards.size(); ++i) {
    const json& r = shards[i].report;
    if (i > 0) {
      for (const char* key : {"counts", "fallbacks", "invalid_tags", "generalization", "load_dependent"})
        if (r.contains(key)) {
          if (!out.contains(key)) out[key] = json::object();
          add_numbers(out[key], r[key]);
        }
      // share 0 reports the ground's features (the whole input's); its squares are split among the shares
      if (r.contains("ground"))
        for (const char* key : {"tiles", "glb_bytes", "triangles"}) out["ground"][key] = out["ground"][key].get<uint64_t>() + r["ground"][key].get<uint64_t>();
      // the trees are planted from the whole input in every share; its squares are split among them
      if (r.contains("trees"))
        for (const char* key : {"drawn", "tiles", "glb_bytes"}) out["trees"][key] = out["trees"][key].get<uint64_t>() + r["trees"][key].get<uint64_t>();
    }
    for (const auto& inc : r.value("incomplete", json::array())) incomplete.push_back(inc);
    const double ms = r.value("timings_ms", json::object()).value("total", 0.0);
    total_ms += ms, max_ms = std::max(max_ms, ms);
    const json& sh = r["shard"];
    listed.push_back({{"dir", shards[i].dir}, {"index", sh["index"]}, {"cells", sh["cells"]}, {"empty", sh["empty"]},
                      {"buildings_out", r["counts"]["buildings_out"]}, {"tiles", r["counts"]["tiles"]}, {"total_ms", ms}});
  }
  if (out.contains("trees")) {
    const auto drawn = out["trees"]["drawn"].get<uint64_t>();
    out["trees"]["bytes_per_tree"] = drawn ? static_cast<double>(out["trees"]["glb_bytes"].get<uint64_t>()) / static_cast<double>(drawn) : 0.0;
  }
  if (out.contains("generalization")) out["generalization"]["pixels_per_tile"] = shards.front().report["generalization"]["pixels_per_tile"];
  std::sort(incomplete.begin(), incomplete.end(), [](const json& a, const json& b) {
    return std::make_pair(a.value("id", ""), a.value("reason", "")) < std::make_pair(b.value("id", ""), b.value("reason", ""));
  });
  out["incomplete"] = incomplete;
  out["counts"]["incomplete"] = incomplete.size();
  out["timings_ms"] = {{"merge", merge_ms}, {"shards_total", total_ms}, {"shards_max", max_ms}};
  const json& first = shards.front().report["shard"];
  out["merge"] = {{"count", shards.size()}, {"grid", first["grid"]}, {"level", first["level"]}, {"options", first["options"]}, {"shards", listed}};
  return out;
}

// `rel` of the shard into the staging directory: a hard link, else a copy.
Result<bool> place_file(const fs::path& from, const fs::path& to) {
  std::error_code ec;
  fs::create_directories(to.parent_path(), ec);
  if (ec) return Result<bool>::failure(to.parent_path().string() + ": " + ec.message());
  fs::create_hard_link(from, to, ec);
  if (!ec) return Result<bool>::success(true);
  ec.clear();
  fs::copy_file(from, to, ec);
  if (ec) return Result<bool>::failure(to.string() + ": " + ec.message());
  return Result<bool>::success(true);
}

}  // namespace

Result<MergeOutcome> merge_shards(const std::string& out_dir, const std::vector<std::string>& dirs, bool allow_shrink) {
  const auto t0 = std::chrono::steady_clock::now();
  if (dirs.empty()) return refuse(MergeError::mismatch, "no shard directories given");
  std::vector<Shard> shards;
  for (const auto& d : dirs) {
    auto s = read_shard(d);
    if (!s.ok()) return refuse(MergeError::corrupt, "corrupt shard output: " + s.errors.front());
    if (!s.value->report.contains("shard") || !s.value->report["shard"].is_object())
      return refuse(MergeError::mismatch, d + ": not made with --shard (report.json has no shard)");
    shards.push_back(std::move(*s.value));
  }
  // one complete set: the same count everywhere, every index once
  const json& first = shards.front().report["shard"];
  const int count = first.value("count", 0);
  std::map<int, std::string> by_index;
  for (const auto& s : shards) {
    const json& sh = s.report["shard"];
    if (sh.value("count", 0) != count)
      return refuse(MergeError::mismatch, s.dir + " is a share of " + std::to_string(sh.value("count", 0)) + ", " + shards.front().dir +
                                              " of " + std::to_string(count));
    const int index = sh.value("index", -1);
    if (auto [it, fresh] = by_index.emplace(index, s.dir); !fresh)
      return refuse(MergeError::mismatch, "shard " + std::to_string(index) + " given twice: " + it->second + " and " + s.dir);
    if (const std::string d = first_difference(first["options"], sh["options"]); !d.empty()) {
      std::string ptr = "/" + d;
      std::replace(ptr.begin(), ptr.end(), '.', '/');
      const json::json_pointer at(ptr);
      auto shown = [&](const json& o) { return o.contains(at) ? o[at].dump() : std::string("absent"); };
      return refuse(MergeError::mismatch, s.dir + " was made with other options than " + shards.front().dir + ": " + d + " is " +
                                              shown(sh["options"]) + " there, " + shown(first["options"]) + " in " + shards.front().dir);
    }
    if (s.report["input"] != shards.front().report["input"])
      return refuse(MergeError::mismatch, s.dir + " was made from another input than " + shards.front().dir + " (input files or origin differ)");
    if (s.manifest.inputs != shards.front().manifest.inputs)
      return refuse(MergeError::mismatch, s.dir + " was made from other input bytes than " + shards.front().dir +
                                              " (manifest.json: the inputs' SHA-256 differ)");
  }
  if (static_cast<int>(shards.size()) != count) {
    std::string missing;
    for (int i = 0; i < count && missing.size() < 200; ++i)
      if (!by_index.count(i)) missing += (missing.empty() ? "" : ", ") + std::to_string(i);
    return refuse(MergeError::mismatch, "shards of " + std::to_string(count) + " expected, " + std::to_string(shards.size()) +
                                            " given; missing: " + missing);
  }
  std::sort(shards.begin(), shards.end(), [](const Shard& a, const Shard& b) {
    return a.report["shard"]["index"].get<int>() < b.report["shard"]["index"].get<int>();
  });

  auto dir = OutputDir::begin(out_dir);
  if (!dir.ok()) return refuse(MergeError::write, dir.errors.front());
  R res = R::success(MergeOutcome{});
  res.warnings = dir.warnings;
  std::map<std::string, std::string> owner;  // URI → the shard that wrote it
  for (const auto& s : shards)
    for (const auto& uri : s.files) {
      if (auto [it, fresh] = owner.emplace(uri, s.dir); !fresh)
        return refuse(MergeError::corrupt, uri + " is in two shards: " + it->second + " and " + s.dir);
      if (auto p = place_file(fs::path(s.dir) / uri, fs::path(dir.value->staging()) / uri); !p.ok())
        return refuse(MergeError::write, p.errors.front());
      dir.value->note(uri, s.manifest.files.at(uri));
    }
  if (auto w = dir.value->write("tileset.json", canonical_json(merged_tileset(shards))); !w.ok())
    return refuse(MergeError::write, w.errors.front());
  const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  json report = merged_report(shards, ms);
  const std::string report_text = canonical_json(report);
  if (auto w = dir.value->write("report.json", report_text); !w.ok()) return refuse(MergeError::write, w.errors.front());
  dir.value->note("report.json", report_sha256(report_text));
  // the merge's own manifest: the shards' inputs (one input for all), their
  // options without the share, and every file here
  Manifest merged{shards.front().manifest.tiler, shards.front().manifest.inputs, shards.front().manifest.options, "",
                  dir.value->hashes()};
  merged.options.erase("share");
  if (auto w = dir.value->write("manifest.json", canonical_json(manifest_json(merged))); !w.ok())
    return refuse(MergeError::write, w.errors.front());
  ReplacementCounts n;  // the shares' counts summed (merged_report)
  n.buildings_out = report["counts"]["buildings_out"].get<std::size_t>();
  n.with_geometry = report["counts"].value("buildings_with_geometry", n.buildings_out);
  if (auto g = check_replacement(out_dir, n, allow_shrink); !g.ok())
    return refuse(MergeError::shrink, g.errors.front());
  if (auto c = dir.value->commit(); !c.ok()) return refuse(MergeError::write, c.errors.front());
  res.value->report = std::move(report);
  return res;
}

}  // namespace merian
