#include "options.h"

#include <cmath>
#include <cstdlib>
#include <functional>
#include <type_traits>

namespace merian {
namespace {

using Setter = std::function<bool(CliArgs&, const char*)>;

struct Option {
  const char* group;
  const char* name;   // long name without "--"
  char short_name;    // 0: none
  const char* arg;    // nullptr: a flag
  const char* help;
  Setter set;
};

// The field a chain of member pointers leads to: field(t, &A::b, &B::c) is t.b.c.
template <typename T>
T& field(T& x) {
  return x;
}
template <typename T, typename M, typename... Ms>
auto& field(T& x, M T::*m, Ms... ms) {
  return field(x.*m, ms...);
}

// The one numeric option parser, for every numeric field type: the whole argument is a
// number in [lo, hi] (integral fields: a whole number), stored in a.tiler.<path>.
template <typename... Ms>
Setter num(double lo, double hi, Ms... path) {
  return [=](CliArgs& a, const char* s) {
    auto& out = field(a.tiler, path...);
    using T = std::remove_reference_t<decltype(out)>;
    static_assert(std::is_arithmetic_v<T>, "num() sets numeric fields");
    char* end = nullptr;
    const double v = std::strtod(s, &end);
    if (end == s || *end != 0 || !(v >= lo && v <= hi)) return false;
    if (std::is_integral_v<T> && v != std::floor(v)) return false;
    out = static_cast<T>(v);
    return true;
  };
}

using O = TilerOptions;

const std::vector<Option>& table() {
  static const std::vector<Option> t = {
      {"Output", "output", 'o', "DIR", "output directory (tileset.json, tiles/, report.json); replaced atomically",
       [](CliArgs& a, const char* s) { a.tiler.output = s; return true; }},
      {"Tiling", "max-features-per-tile", 0, "N", "split a quadtree node holding more buildings (default 256)",
       num(1, 65535, &O::partition, &PartitionOptions::max_features_per_tile)},
      {"Tiling", "max-depth", 0, "N", "deepest quadtree level (default 12)", num(0, 30, &O::partition, &PartitionOptions::max_depth)},
      {"Encoding", "position-error", 0, "M", "allowed position error in metres; sets Draco bits (default 0.001)",
       num(1e-6, 100, &O::encode, &EncodeOptions::position_error)},
      {"Encoding", "position-bits", 0, "N", "force Draco position bits 10..20 instead (benchmarks)",
       num(10, 20, &O::encode, &EncodeOptions::position_bits)},
      {"Encoding", "normal-bits", 0, "N", "Draco normal bits (default 10)", num(4, 16, &O::encode, &EncodeOptions::normal_bits)},
      {"Encoding", "draco-speed", 0, "N", "Draco encoder speed 0 (smallest) .. 10 (fastest) (default 5)",
       num(0, 10, &O::encode, &EncodeOptions::speed)},
      {"Model", "level-height", 0, "M", "metres per building:level (default 3)", num(0.5, 20, &O::heights, &HeightOptions::level_height)},
      {"Model", "default-height", 0, "M", "height when nothing is tagged (default 9)",
       num(0.5, 500, &O::heights, &HeightOptions::default_height)},
      {"Model", "max-height", 0, "M", "higher is absurd and clamped (default 1000)", num(1, 10000, &O::heights, &HeightOptions::max_height)},
      {"Model", "landmarks", 0, "FILE", "CityJSON LoD2/LoD3 models replacing the buildings with their id or that they overlap most (repeatable)",
       [](CliArgs& a, const char* s) { a.tiler.landmarks.emplace_back(s); return true; }},
      {"Roofs", "lod1", 0, nullptr, "flat LoD1 prisms only (no roofs)", [](CliArgs& a, const char*) { a.tiler.roofs.lod1_only(); return true; }},
      {"Roofs", "default-roof", 0, "SHAPE", "roof where roof:shape is missing: flat or plausible (default flat)",
       [](CliArgs& a, const char* s) {
         const std::string v = s;
         if (v != "flat" && v != "plausible") return false;
         a.tiler.roofs.default_shape = v;
         return true;
       }},
      {"Roofs", "roof-angle", 0, "DEG", "pitch when neither roof:height nor roof:angle is tagged (default 30)",
       num(1, 80, &O::roofs, &RoofOptions::default_angle)},
      {"Roofs", "roof-height-scale", 0, "F", "panoramic maps: scale roof heights (default 1)", num(0, 10, &O::roofs, &RoofOptions::roof_height_scale)},
      {"Roofs", "body-height-scale", 0, "F", "panoramic maps: scale bodies below the eaves (default 1)",
       num(0.1, 10, &O::roofs, &RoofOptions::body_height_scale)},
      {"Roofs", "half-hip", 0, "F", "half-hipped: gable wall height as a part of the roof height (default 0.5)",
       num(0.05, 0.95, &O::roofs, &RoofOptions::half_hip_fraction)},
      {"Roofs", "simplify-tolerance", 0, "M", "footprint simplification before the second skeleton try (default 0.5)",
       num(0, 100, &O::roofs, &RoofOptions::simplify_tolerance)},
      {"Roofs", "skeleton-timeout", 0, "MS", "time bound per straight-skeleton call (default 2000)",
       num(10, 600000, &O::roofs, &RoofOptions::skeleton_timeout_ms)},
      {"Roofs", "skeleton-workers", 0, "N", "skeleton worker processes; 0 runs CGAL in the tiler's process (default 2)",
       num(0, 64, &O::roofs, &RoofOptions::skeleton_workers)},
      {"Edges", "roof-crease-angle", 0, "DEG", "crease threshold where a roof face takes part (default 5)",
       num(0, 180, &O::edges, &EdgeOptions::roof_crease_degrees)},
      {"Edges", "crease-angle", 0, "DEG", "dihedral angle above which an edge is drawn (default 30)",
       num(0, 180, &O::edges, &EdgeOptions::crease_degrees)},
      {"Run", "threads", 'j', "N", "worker threads (default: one per CPU)", num(1, 256, &O::threads)},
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
      "INPUT: OSM .osm.pbf/.osm (buildings, building:part, multipolygons), CityJSON\n"
      "1.1/2.0 (.city.json: Buildings and BuildingParts) or any OGR vector source such as\n"
      "GeoJSON (every polygon feature is a building).\n";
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
