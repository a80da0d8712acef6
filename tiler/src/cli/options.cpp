#include "options.h"

#include <cstdlib>
#include <functional>

namespace merian {
namespace {

struct Option {
  const char* group;
  const char* name;   // long name without "--"
  char short_name;    // 0: none
  const char* arg;    // nullptr: a flag
  const char* help;
  std::function<bool(CliArgs&, const char*)> set;
};

bool number(const char* s, double lo, double hi, double& out) {
  char* end = nullptr;
  out = std::strtod(s, &end);
  return end != s && *end == 0 && out >= lo && out <= hi;
}
#define MERIAN_NUM(expr, lo, hi, cast)            \
  [](CliArgs& a, const char* s) {                 \
    double v;                                     \
    if (!number(s, lo, hi, v)) return false;      \
    a.tiler.expr = static_cast<cast>(v);          \
    return true;                                  \
  }

const std::vector<Option>& table() {
  static const std::vector<Option> t = {
      {"Output", "output", 'o', "DIR", "output directory (tileset.json, tiles/, report.json); replaced atomically",
       [](CliArgs& a, const char* s) { a.tiler.output = s; return true; }},
      {"Tiling", "max-features-per-tile", 0, "N", "split a quadtree node holding more buildings (default 256)",
       MERIAN_NUM(partition.max_features_per_tile, 1, 65535, int)},
      {"Tiling", "max-depth", 0, "N", "deepest quadtree level (default 12)", MERIAN_NUM(partition.max_depth, 0, 30, int)},
      {"Encoding", "position-error", 0, "M", "allowed position error in metres; sets Draco bits (default 0.001)",
       MERIAN_NUM(encode.position_error, 1e-6, 100, double)},
      {"Encoding", "position-bits", 0, "N", "force Draco position bits 10..20 instead (benchmarks)",
       MERIAN_NUM(encode.position_bits, 10, 20, int)},
      {"Encoding", "normal-bits", 0, "N", "Draco normal bits (default 10)", MERIAN_NUM(encode.normal_bits, 4, 16, int)},
      {"Encoding", "draco-speed", 0, "N", "Draco encoder speed 0 (smallest) .. 10 (fastest) (default 5)",
       MERIAN_NUM(encode.speed, 0, 10, int)},
      {"Model", "level-height", 0, "M", "metres per building:level (default 3)", MERIAN_NUM(heights.level_height, 0.5, 20, double)},
      {"Model", "default-height", 0, "M", "height when nothing is tagged (default 9)",
       MERIAN_NUM(heights.default_height, 0.5, 500, double)},
      {"Model", "max-height", 0, "M", "higher is absurd and clamped (default 1000)", MERIAN_NUM(heights.max_height, 1, 10000, double)},
      {"Roofs", "lod1", 0, nullptr, "flat LoD1 prisms only (no roofs)", [](CliArgs& a, const char*) { a.tiler.roofs.lod1_only(); return true; }},
      {"Roofs", "default-roof", 0, "SHAPE", "roof where roof:shape is missing: flat or plausible (default flat)",
       [](CliArgs& a, const char* s) {
         const std::string v = s;
         if (v != "flat" && v != "plausible") return false;
         a.tiler.roofs.default_shape = v;
         return true;
       }},
      {"Roofs", "roof-angle", 0, "DEG", "pitch when neither roof:height nor roof:angle is tagged (default 30)",
       MERIAN_NUM(roofs.default_angle, 1, 80, double)},
      {"Roofs", "roof-height-scale", 0, "F", "panoramic maps: scale roof heights (default 1)", MERIAN_NUM(roofs.roof_height_scale, 0, 10, double)},
      {"Roofs", "body-height-scale", 0, "F", "panoramic maps: scale bodies below the eaves (default 1)",
       MERIAN_NUM(roofs.body_height_scale, 0.1, 10, double)},
      {"Roofs", "half-hip", 0, "F", "half-hipped: gable wall height as a part of the roof height (default 0.5)",
       MERIAN_NUM(roofs.half_hip_fraction, 0.05, 0.95, double)},
      {"Roofs", "simplify-tolerance", 0, "M", "footprint simplification before the second skeleton try (default 0.5)",
       MERIAN_NUM(roofs.simplify_tolerance, 0, 100, double)},
      {"Roofs", "skeleton-timeout", 0, "MS", "time bound per straight-skeleton call (default 2000)",
       MERIAN_NUM(roofs.skeleton_timeout_ms, 10, 600000, double)},
      {"Roofs", "skeleton-workers", 0, "N", "skeleton worker processes; 0 runs CGAL in the tiler's process (default 2)",
       MERIAN_NUM(roofs.skeleton_workers, 0, 64, int)},
      {"Edges", "roof-crease-angle", 0, "DEG", "crease threshold where a roof face takes part (default 5)",
       MERIAN_NUM(edges.roof_crease_degrees, 0, 180, double)},
      {"Edges", "crease-angle", 0, "DEG", "dihedral angle above which an edge is drawn (default 30)",
       MERIAN_NUM(edges.crease_degrees, 0, 180, double)},
      {"Run", "threads", 'j', "N", "worker threads (default: one per CPU)", MERIAN_NUM(threads, 1, 256, int)},
      {"Run", "quiet", 'q', nullptr, "no progress on the terminal", [](CliArgs& a, const char*) { return a.quiet = true; }},
      {"Run", "help", 'h', nullptr, "this text", [](CliArgs& a, const char*) { return a.help = true; }},
      {"Run", "version", 0, nullptr, "print the version", [](CliArgs& a, const char*) { return a.version = true; }},
  };
  return t;
}

}  // namespace

std::string help_text() {
  std::string s =
      "usage: merian-tiler [options] INPUT... -o OUTDIR\n"
      "       merian-tiler inspect TILE.glb     (print a tile as canonical JSON)\n\n"
      "INPUT: OSM .osm.pbf/.osm (buildings, building:part, multipolygons) or any OGR\n"
      "vector source such as GeoJSON (every polygon feature is a building).\n";
  const char* group = "";
  for (const auto& o : table()) {
    if (std::string(group) != o.group) s += std::string("\n") + (group = o.group) + ":\n";
    std::string left = "  ";
    left += o.short_name ? std::string("-") + o.short_name + ", " : "    ";
    left += std::string("--") + o.name + (o.arg ? std::string(" ") + o.arg : "");
    if (left.size() < 32) left.resize(32, ' ');
    else left += "  ";
    s += left + o.help + "\n";
  }
  return s;
}

Result<CliArgs> parse_args(int argc, char** argv) {
  using R = Result<CliArgs>;
  CliArgs a;
  int i = 1;
  if (argc >= 2 && std::string(argv[1]) == "inspect") {
    if (argc != 3) return R::failure("usage: merian-tiler inspect TILE.glb");
    a.inspect = argv[2];
    return R::success(a);
  }
  for (; i < argc; ++i) {
    std::string s = argv[i];
    if (s == "--") {
      for (++i; i < argc; ++i) a.tiler.inputs.push_back(argv[i]);
      break;
    }
    if (s.size() < 2 || s[0] != '-') {
      a.tiler.inputs.push_back(s);
      continue;
    }
    const Option* opt = nullptr;
    std::string value;
    bool has_value = false;
    if (s[1] == '-') {
      std::string name = s.substr(2);
      if (auto eq = name.find('='); eq != std::string::npos) value = name.substr(eq + 1), name.resize(eq), has_value = true;
      for (const auto& o : table())
        if (name == o.name) opt = &o;
    } else if (s.size() == 2) {
      for (const auto& o : table())
        if (o.short_name == s[1]) opt = &o;
    }
    if (!opt) return R::failure("unknown option " + s + " (see --help)");
    if (opt->arg && !has_value) {
      if (i + 1 >= argc) return R::failure(s + " needs a value " + opt->arg);
      value = argv[++i];
    } else if (!opt->arg && has_value) {
      return R::failure(s + " takes no value");
    }
    if (!opt->set(a, value.c_str())) return R::failure("bad value '" + value + "' for --" + opt->name + " (" + opt->help + ")");
  }
  if (a.help || a.version) return R::success(a);
  if (a.tiler.inputs.empty()) return R::failure("no INPUT given (see --help)");
  if (a.tiler.output.empty()) return R::failure("no output directory: -o OUTDIR (see --help)");
  return R::success(a);
}

}  // namespace merian
