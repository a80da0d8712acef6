// merian-tiler's option table (merian/option_table.h): the parser and --help
// both read it; defaults shown in --help come from TilerOptions itself.
#include "options.h"

#include <cstdio>
#include <cstdlib>

namespace merian {
namespace {

using Opt = cli::Option<CliArgs>;
using O = TilerOptions;
namespace fs = std::filesystem;

// A numeric option at a.tiler.<path>, and its default for --help.
template <typename... Ms>
cli::Setter<CliArgs> num(double lo, double hi, Ms... path) {
  return cli::number<CliArgs>(lo, hi, &CliArgs::tiler, path...);
}
template <typename... Ms>
std::function<std::string(const CliArgs&)> dflt(Ms... path) {
  return cli::shown<CliArgs>(&CliArgs::tiler, path...);
}
// A flag that stores true.
cli::Setter<CliArgs> set_true(bool CliArgs::*f) {
  return [f](CliArgs& a, const std::string&, const fs::path&) { a.*f = true; return std::string(); };
}

const std::vector<Opt>& table() {
  static const std::vector<Opt> t = {
      {"Output", "output", 'o', "DIR", "output directory (tileset.json, tiles/, report.json); replaced atomically",
       [](CliArgs& a, const std::string& s, const fs::path&) { a.tiler.output = s; return std::string(); }},
      {"Output", "allow-shrink", 0, nullptr,
       "replace a previous output even with an empty result or fewer than 90 % of its buildings with geometry",
       [](CliArgs& a, const std::string&, const fs::path&) { a.tiler.allow_shrink = true; return std::string(); }},
      {"Output", "resume", 0, nullptr,
       "keep the output if its manifest.json shows it up to date: the same input files and options, or with --shard the "
       "same input objects in the share; its files are checked against their SHA-256 first",
       [](CliArgs& a, const std::string&, const fs::path&) { a.tiler.resume = true; return std::string(); }},
      {"Tiling", "max-features-per-tile", 0, "N", "split a quadtree node holding more buildings",
       num(1, 65535, &O::partition, &PartitionOptions::max_features_per_tile),
       dflt(&O::partition, &PartitionOptions::max_features_per_tile)},
      {"Tiling", "max-depth", 0, "N", "deepest quadtree level", num(0, 30, &O::partition, &PartitionOptions::max_depth),
       dflt(&O::partition, &PartitionOptions::max_depth)},
      {"Encoding", "position-error", 0, "M", "allowed position error in metres; sets Draco bits",
       num(1e-6, 100, &O::encode, &EncodeOptions::position_error), dflt(&O::encode, &EncodeOptions::position_error)},
      {"Encoding", "height-offset", 0, "M",
       "metres added to every height: the ground's height above the WGS84 ellipsoid (e.g. the geoid undulation, to sit on "
       "another globe's terrain)",
       num(-11000, 11000, &O::encode, &EncodeOptions::height_offset), dflt(&O::encode, &EncodeOptions::height_offset)},
      {"Encoding", "position-bits", 0, "N", "force Draco position bits 10..20 instead (benchmarks)",
       num(10, 20, &O::encode, &EncodeOptions::position_bits)},
      {"Encoding", "normal-bits", 0, "N", "Draco normal bits", num(4, 16, &O::encode, &EncodeOptions::normal_bits),
       dflt(&O::encode, &EncodeOptions::normal_bits)},
      {"Encoding", "draco-speed", 0, "N", "Draco encoder speed 0 (smallest) .. 10 (fastest)",
       num(0, 10, &O::encode, &EncodeOptions::speed), dflt(&O::encode, &EncodeOptions::speed)},
      {"Model", "level-height", 0, "M", "metres per building:level", num(0.5, 20, &O::heights, &HeightOptions::level_height),
       dflt(&O::heights, &HeightOptions::level_height)},
      {"Model", "default-height", 0, "M", "height when nothing is tagged",
       num(0.5, 500, &O::heights, &HeightOptions::default_height), dflt(&O::heights, &HeightOptions::default_height)},
      {"Model", "max-height", 0, "M", "higher is absurd and clamped", num(1, 10000, &O::heights, &HeightOptions::max_height),
       dflt(&O::heights, &HeightOptions::max_height)},
      {"Model", "landmarks", 0, "FILE", "CityJSON LoD2/LoD3 models replacing the buildings with their id or that they overlap most (repeatable)",
       [](CliArgs& a, const std::string& s, const fs::path&) { a.tiler.landmarks.push_back(s); return std::string(); }, {}, true},
      {"Ground", "dem", 0, "FILE", "DEM (any GDAL raster: GeoTIFF, SRTM .hgt, /vsizip/...; any CRS) the buildings stand on; the first with data wins (repeatable; none: the plane z = 0)",
       [](CliArgs& a, const std::string& s, const fs::path&) { a.tiler.dem.files.push_back(s); return std::string(); }, {}, true},
      {"Ground", "dem-spacing", 0, "M", "metres between ground nodes (0: the finest DEM's pixel size)",
       num(0, 10000, &O::dem, &DemOptions::spacing), dflt(&O::dem, &DemOptions::spacing)},
      {"Ground", "terrain-error", 0, "M", "terrain tiles: the leaves' vertical error bound in metres, doubling per level up",
       num(0.01, 1000, &O::terrain, &TerrainOptions::error), dflt(&O::terrain, &TerrainOptions::error)},
      {"Roofs", "lod1", 0, nullptr, "flat LoD1 prisms only (no roofs)",
       [](CliArgs& a, const std::string&, const fs::path&) { a.tiler.roofs.lod1_only(); return std::string(); }},
      {"Roofs", "default-roof", 0, "SHAPE", "roof where roof:shape is missing: flat or plausible",
       [](CliArgs& a, const std::string& v, const fs::path&) -> std::string {
         if (v != "flat" && v != "plausible") return "expects flat or plausible, got '" + v + "'";
         a.tiler.roofs.default_shape = v;
         return {};
       },
       dflt(&O::roofs, &RoofOptions::default_shape)},
      {"Roofs", "roof-angle", 0, "DEG", "pitch when neither roof:height nor roof:angle is tagged",
       num(1, 80, &O::roofs, &RoofOptions::default_angle), dflt(&O::roofs, &RoofOptions::default_angle)},
      {"Roofs", "roof-height-scale", 0, "F", "panoramic maps: scale roof heights", num(0, 10, &O::roofs, &RoofOptions::roof_height_scale),
       dflt(&O::roofs, &RoofOptions::roof_height_scale)},
      {"Roofs", "body-height-scale", 0, "F", "panoramic maps: scale bodies below the eaves",
       num(0.1, 10, &O::roofs, &RoofOptions::body_height_scale), dflt(&O::roofs, &RoofOptions::body_height_scale)},
      {"Roofs", "half-hip", 0, "F", "half-hipped: gable wall height as a part of the roof height",
       num(0.05, 0.95, &O::roofs, &RoofOptions::half_hip_fraction), dflt(&O::roofs, &RoofOptions::half_hip_fraction)},
      {"Roofs", "simplify-tolerance", 0, "M", "footprint simplification before the second skeleton try",
       num(0, 100, &O::roofs, &RoofOptions::simplify_tolerance), dflt(&O::roofs, &RoofOptions::simplify_tolerance)},
      {"Roofs", "skeleton-timeout", 0, "MS", "wall-clock guard per straight-skeleton call against a hang (load-dependent: report.json load_dependent)",
       num(10, 600000, &O::roofs, &RoofOptions::skeleton_timeout_ms), dflt(&O::roofs, &RoofOptions::skeleton_timeout_ms)},
      {"Roofs", "skeleton-workers", 0, "N", "skeleton worker processes; 0 runs CGAL in the tiler's process",
       num(0, 64, &O::roofs, &RoofOptions::skeleton_workers), dflt(&O::roofs, &RoofOptions::skeleton_workers)},
      {"Edges", "roof-crease-angle", 0, "DEG", "crease threshold where a roof face takes part",
       num(0, 180, &O::edges, &EdgeOptions::roof_crease_degrees), dflt(&O::edges, &EdgeOptions::roof_crease_degrees)},
      {"Edges", "crease-angle", 0, "DEG", "dihedral angle above which an edge is drawn",
       num(0, 180, &O::edges, &EdgeOptions::crease_degrees), dflt(&O::edges, &EdgeOptions::crease_degrees)},
      {"Levels", "generalize", 0, nullptr, "inner tiles depict everything below them (generalized levels, landmark tier, refine REPLACE); the default",
       [](CliArgs& a, const std::string&, const fs::path&) { a.tiler.generalize.enabled = true; return std::string(); }},
      {"Levels", "no-generalize", 0, nullptr, "leaves only: inner tiles without content, refine ADD (far buildings vanish)",
       [](CliArgs& a, const std::string&, const fs::path&) { a.tiler.generalize.enabled = false; return std::string(); }},
      {"Levels", "pixels-per-tile", 0, "N", "a level's tolerance is its tile size / N metres",
       num(16, 4096, &O::generalize, &GeneralizeOptions::pixels_per_tile), dflt(&O::generalize, &GeneralizeOptions::pixels_per_tile)},
      {"Levels", "landmark-rules", 0, "FILE", "which OSM buildings are landmarks (default: config/landmarks.json, built in)",
       [](CliArgs& a, const std::string& s, const fs::path&) { a.tiler.generalize.landmark_rules = s; return std::string(); }},
      {"Levels", "max-cell-area", 0, "M2", "a street block larger than this falls back to grid cells",
       num(100, 1e9, &O::generalize, &GeneralizeOptions::cells, &CellOptions::max_cell_area),
       dflt(&O::generalize, &GeneralizeOptions::cells, &CellOptions::max_cell_area)},
      {"Ground", "no-ground", 0, nullptr, "buildings alone: no streets, water and green (config/ground.json)",
       [](CliArgs& a, const std::string&, const fs::path&) { a.tiler.ground.enabled = false; return std::string(); }},
      {"Ground", "ground-tile-size", 0, "M", "side of a ground tile",
       num(50, 100000, &O::ground, &GroundOptions::tile_size), dflt(&O::ground, &GroundOptions::tile_size)},
      {"Trees", "no-trees", 0, nullptr, "no trees (natural=tree nodes, tree rows, trees scattered in wood, forest and scrub)",
       [](CliArgs& a, const std::string&, const fs::path&) { a.tiler.trees.enabled = false; return std::string(); }},
      {"Trees", "tree-density", 0, "N", "trees per hectare scattered in wood, forest and scrub areas (0: none scattered)",
       num(0, 10000, &O::trees, &TreeOptions::density), dflt(&O::trees, &TreeOptions::density)},
      {"Trees", "max-trees-per-area", 0, "N", "at most this many trees in one area: a larger area is scattered sparser",
       num(1, 1000000, &O::trees, &TreeOptions::max_per_area), dflt(&O::trees, &TreeOptions::max_per_area)},
      {"Batch", "shard", 0, "I/N",
       "tile share I of N (0 <= I < N): the buildings whose centroid lies in the Web Mercator zoom-16 cells "
       "assigned to I, on a tile tree anchored on that grid; `merian-tiler merge` joins the N outputs "
       "(--shard 0/1: the whole input on the same tree)",
       [](CliArgs& a, const std::string& v, const fs::path&) -> std::string {
         int i = 0, n = 0;
         char rest = 0;
         if (std::sscanf(v.c_str(), "%d/%d%c", &i, &n, &rest) != 2 || n < 1 || n > 100000 || i < 0 || i >= n)
           return "expects I/N with 0 <= I < N <= 100000, got '" + v + "'";
         a.tiler.shard = {i, n};
         return {};
       }},
      {"Run", "threads", 'j', "N", "worker threads (default: one per CPU)", num(1, 256, &O::threads)},
      {"Run", "quiet", 'q', nullptr, "no progress and no summary on stderr", set_true(&CliArgs::quiet)},
      {"Run", "progress", 0, "MODE",
       "progress on stderr: auto (a line on a terminal, else none), terminal, json (JSON lines for batch logs: "
       "stage, done/total tiles, buildings_done/total, elapsed_s, eta_s), none",
       [](CliArgs& a, const std::string& v, const fs::path&) -> std::string {
         if (!parse_progress_mode(v, a.progress)) return "expects auto, terminal, json or none, got '" + v + "'";
         return {};
       }},
      {"Run", "help", 'h', nullptr, "this text", set_true(&CliArgs::help)},
      {"Run", "version", 0, nullptr, "print the version", set_true(&CliArgs::version)},
  };
  return t;
}

}  // namespace

std::string help_text() {
  return "usage: merian-tiler [options] INPUT... -o OUTDIR\n"
         "       merian-tiler inspect TILE.glb     (print a tile as canonical JSON)\n"
         "       merian-tiler replicate N IN.osm.pbf OUT.osm.pbf\n"
         "                                         (scale test data: the extract copied N x N, new ids)\n"
         "       merian-tiler merge [-q] [--allow-shrink] OUT SHARD_DIR...\n"
         "                                         (the outputs of --shard 0/N ... N-1/N as one tileset)\n\n"
         "INPUT: OSM .osm.pbf/.osm (buildings, building:part, multipolygons), CityJSON\n"
         "1.1/2.0 (.city.json: Buildings and BuildingParts) or any OGR vector source such as\n"
         "GeoJSON (every polygon feature is a building). Defaults in [brackets].\n" +
         cli::help_text(table(), CliArgs{}) + "\n" +
         cli::exit_codes_text({kExitOk, kExitArgs, kExitRead, kExitEncode, kExitShardMismatch, kExitShardCorrupt, kExitWrite, kExitInspect, kExitShrink, kExitInterrupted});
}

Result<CliArgs> parse_args(int argc, char** argv) {
  using R = Result<CliArgs>;
  CliArgs a;
  if (argc >= 2 && std::string(argv[1]) == "inspect") {
    if (argc != 3) return R::failure("usage: merian-tiler inspect TILE.glb");
    a.inspect = argv[2];
    return R::success(a);
  }
  if (argc >= 2 && std::string(argv[1]) == "replicate") {
    if (argc != 5) return R::failure("usage: merian-tiler replicate N IN.osm.pbf OUT.osm.pbf");
    char* end = nullptr;
    const long n = std::strtol(argv[2], &end, 10);
    if (end == argv[2] || *end != 0 || n < 1 || n > 100) return R::failure(std::string("replicate: N must be 1..100, not '") + argv[2] + "'");
    a.replicate.n = static_cast<int>(n);
    a.replicate_in = argv[3];
    a.replicate_out = argv[4];
    return R::success(a);
  }
  if (argc >= 2 && std::string(argv[1]) == "merge") {
    for (int i = 2; i < argc; ++i) {
      const std::string v = argv[i];
      if (v == "-q" || v == "--quiet") a.quiet = true;
      else if (v == "--allow-shrink") a.tiler.allow_shrink = true;
      else if (!v.empty() && v[0] == '-') return R::failure("merge: unknown option '" + v + "'");
      else if (a.merge_out.empty()) a.merge_out = v;
      else a.merge_shards.push_back(v);
    }
    if (a.merge_out.empty() || a.merge_shards.empty()) return R::failure("usage: merian-tiler merge [-q] [--allow-shrink] OUT SHARD_DIR...");
    return R::success(a);
  }
  auto cl = cli::split_command_line(table(), std::vector<std::string>(argv + 1, argv + argc));
  if (!cl.ok()) return R::failure(cl.errors.front());
  for (const auto& [opt, value] : cl.value->given)
    if (auto err = cli::apply(*opt, a, value, fs::current_path()); !err.empty()) return R::failure(err);
  a.tiler.inputs = cl.value->positional;
  if (a.help || a.version) return R::success(a);
  if (a.tiler.inputs.empty()) return R::failure("no INPUT given (see --help)");
  if (a.tiler.output.empty()) return R::failure("no output directory: -o OUTDIR (see --help)");
  // each share would write the whole terrain, and landmark counts belong to no cell
  if (a.tiler.shard.enabled() && !a.tiler.dem.files.empty()) return R::failure("--shard with --dem is not supported");
  if (a.tiler.shard.enabled() && !a.tiler.landmarks.empty()) return R::failure("--shard with --landmarks is not supported");
  return R::success(a);
}

}  // namespace merian
