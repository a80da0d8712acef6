// merian-tiler: OSM / GeoJSON buildings → Draco 3D Tiles 1.1 (see --help).
#include <cstdio>
#include <iostream>

#include "merian/tile_reader.h"
#include "options.h"

using namespace merian;

namespace {

// `inspect`: the decoded tile as canonical JSON (sorted keys), so tiles can be
// compared as text in golden tests.
int inspect(const std::string& path) {
  auto tile = read_glb_file(path);
  if (!tile.ok()) {
    std::cerr << "merian-tiler: " << tile.errors.front() << "\n";
    return kExitInspect;
  }
  nlohmann::json prims = nlohmann::json::array();
  for (const auto& p : tile.value->primitives)
    prims.push_back({{"positions", p.positions},
                     {"normals", p.normals},
                     {"feature_ids", p.feature_ids},
                     {"surfaces", p.surfaces},
                     {"indices", p.indices},
                     {"outline", p.outline},
                     // MERIAN_npr_edges as the reader derives them
                     {"edge_lines", p.edge_lines},
                     {"edge_normals", p.edge_normals},
                     {"edge_info", p.edge_info}});
  nlohmann::json out = {{"gltf", tile.value->gltf}, {"properties", tile.value->properties}, {"primitives", prims}};
  // the shadow volume the reader derives (docs/tile-format.md "Shadow volumes")
  if (const auto& sv = tile.value->shadow_volume; !sv.indices.empty())
    out["shadow_volume"] = {{"positions", sv.positions}, {"normals", sv.normals},
                            {"feature_ids", sv.feature_ids}, {"indices", sv.indices}};
  std::cout << canonical_json(out);
  return kExitOk;
}

// The exit code of each failure class (exit_codes.h); `none` never reaches these.
int exit_code(RunError e) {
  switch (e) {
    case RunError::read: return kExitRead;
    case RunError::encode: return kExitEncode;
    case RunError::shrink: return kExitShrink;
    case RunError::none:
    case RunError::write: break;
  }
  return kExitWrite;
}

int exit_code(MergeError e) {
  switch (e) {
    case MergeError::mismatch: return kExitShardMismatch;
    case MergeError::corrupt: return kExitShardCorrupt;
    case MergeError::shrink: return kExitShrink;
    case MergeError::none:
    case MergeError::write: break;
  }
  return kExitWrite;
}

}  // namespace

int main(int argc, char** argv) {
  auto args = parse_args(argc, argv);
  if (!args.ok()) {
    std::cerr << "merian-tiler: " << args.errors.front() << "\n";
    return kExitArgs;
  }
  CliArgs& a = *args.value;
  if (a.help) {
    std::cout << help_text();
    return kExitOk;
  }
  if (a.version) {
    std::cout << "merian-tiler " MERIAN_VERSION "\n";
    return kExitOk;
  }
  if (!a.inspect.empty()) return inspect(a.inspect);
  if (!a.replicate_in.empty()) {
    auto r = replicate_osm(a.replicate_in, a.replicate_out, a.replicate);
    if (!r.ok()) {
      std::cerr << "merian-tiler: " << r.errors.front() << "\n";
      return kExitRead;
    }
    if (!a.quiet)
      std::cerr << "merian-tiler: " << a.replicate.n << " x " << a.replicate.n << " copies, " << r.value->nodes << " nodes, "
                << r.value->ways << " ways, " << r.value->relations << " relations → " << a.replicate_out << "\n";
    return kExitOk;
  }

  if (!a.merge_out.empty()) {
    auto m = merge_shards(a.merge_out, a.merge_shards, a.tiler.allow_shrink);
    for (const auto& w : m.warnings) std::cerr << "merian-tiler: warning: " << w << "\n";
    if (!m.errors.empty()) {
      std::cerr << "merian-tiler: merge: " << m.errors.front() << "\n";
      return exit_code(m.value ? m.value->error : MergeError::write);
    }
    const auto& c = m.value->report["counts"];
    if (!a.quiet)
      std::cerr << "merian-tiler: merged " << a.merge_shards.size() << " shards: " << c["buildings_out"] << " buildings in "
                << c["tiles"] << " tiles → " << a.merge_out << "\n";
    return kExitOk;
  }

  const Progress progress = make_progress(a.quiet ? ProgressMode::none : a.progress, stderr);
  install_interrupt_handler();
  auto r = run_tiler(a.tiler, progress);
  for (const auto& w : r.warnings) std::cerr << "merian-tiler: warning: " << w << "\n";
  if (!r.errors.empty()) {
    std::cerr << "merian-tiler: " << r.errors.front() << "\n";
    // A failed run without an outcome failed before it could classify: a write error.
    return exit_code(r.value ? r.value->error : RunError::write);
  }
  if (!r.value->kept.empty()) {
    if (!a.quiet) std::cerr << "merian-tiler: " << a.tiler.output << " is up to date (" << r.value->kept << "): kept\n";
    return kExitOk;
  }
  const auto& c = r.value->report["counts"];
  if (!a.quiet)
    std::cerr << "merian-tiler: " << c["buildings_out"] << " buildings in " << c["tiles"] << " tiles, "
              << c["incomplete"] << " incomplete → " << a.tiler.output << "\n";
  return kExitOk;
}
