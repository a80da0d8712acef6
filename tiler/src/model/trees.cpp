// Trees (docs/tile-format.md "Trees"): the input's natural=tree nodes and
// tree_row nodes, plus trees scattered in wood, forest and scrub areas, each
// standing on the ground with a prototype, height, crown and yaw. Vegetation
// as a few prototypes varied per instance by a seed follows Döllner & Buchholz
// (Non-Photorealism in 3D Geovirtual Environments, §5.3): the seed comes from
// the tree's source id, so the same input gives the same trees anywhere.
//
// Scattering is a jittered grid (one point per cell, uniform in the cell;
// Cook 1986, "Stochastic sampling in computer graphics"): even cover without
// the clumps of uniform random points. Its offset and jitter are seeded by
// the area's id; the cell is sqrt(1 ha / density), widened by sqrt(n / max)
// and tried again while more than max_per_area points fall inside, so a large
// forest is scattered sparser, never cut off at one side.
#include <algorithm>
#include <cmath>
#include <cstring>
#include <unordered_map>

#include "geometry2d.h"
#include "merian/pipeline.h"

namespace merian {
namespace {

constexpr double kPi = 3.14159265358979323846;

// [0, 1) from the seed's k-th draw.
double unit(uint64_t seed, uint64_t k) { return static_cast<double>(splitmix64(seed ^ splitmix64(k)) >> 11) * 0x1p-53; }

// Genera whose trees are conifers (OSM genus values seen in European extracts).
constexpr const char* kConiferGenera[] = {"Pinus", "Picea", "Abies", "Larix", "Juniperus", "Taxus", "Thuja", "Pseudotsuga", "Cedrus",
                                          "Tsuga", "Cupressus", "Chamaecyparis", "Sequoia", "Metasequoia"};

TreeKind kind_of(const std::string& leaf_type, const std::string& genus, const std::string& area_kind, uint64_t seed) {
  if (area_kind == "natural=scrub") return TreeKind::shrub;
  if (leaf_type == "needleleaved") return TreeKind::conifer;
  if (leaf_type == "broadleaved") return TreeKind::broadleaf;
  for (const char* g : kConiferGenera)
    if (genus == g) return TreeKind::conifer;
  // a wood or forest without leaf_type is mixed; a street or park tree broadleaved
  if (!area_kind.empty() && unit(seed, 7) < 0.5) return TreeKind::conifer;
  return TreeKind::broadleaf;
}

// Seeded ranges per kind (m): height when untagged, crown diameter as a part of the height.
struct KindRange {
  double h0, h1, c0, c1;
};
constexpr KindRange kRanges[kTreeKinds] = {
    {10, 22, 0.30, 0.45},  // conifer: narrow
    {8, 18, 0.55, 0.80},   // broadleaf: wide crown
    {1.5, 3.5, 1.0, 1.6},  // shrub: wider than tall
};

// Height, crown and yaw of a tree from its tags and seed; the height tag, if
// it parses (heights.cpp: units, lists, decimal commas counted), else seeded.
void shape(Tree& t, const std::string& height_tag, TreeStats& stats) {
  const uint64_t seed = tree_seed(t.source_id);
  const KindRange& r = kRanges[static_cast<int>(t.kind)];
  t.height = r.h0 + (r.h1 - r.h0) * unit(seed, 1);
  if (!height_tag.empty()) {
    Tags tags;
    tags.items.emplace_back("height", height_tag);
    HeightOptions hopt;
    hopt.max_height = 150;  // taller than any tree: clamped, and counted as not a tree's height
    Building b;
    Counters invalid;
    resolve_heights(tags, hopt, b, invalid);
    const bool fell_back = std::any_of(b.fallbacks.begin(), b.fallbacks.end(),
                                       [](const std::string& f) { return f == "default_height" || f == "height_clamped"; });
    if (!fell_back && b.height > 0) t.height = b.height;
    else stats.invalid_tags.add("height");
  }
  t.crown = t.height * (r.c0 + (r.c1 - r.c0) * unit(seed, 2));
  t.yaw = 2 * kPi * unit(seed, 3);
}

// An area's polygons in the root frame (outer rings and holes, even-odd).
struct AreaRings {
  std::vector<Ring> rings;
  geo2::Box box{1e300, 1e300, -1e300, -1e300};
  bool inside(const Vec2& p) const {
    bool in = false;
    for (const auto& r : rings)
      if (geo2::inside(r, p)) in = !in;
    return in;
  }
};

// Buildings' footprints by their boxes: is a point under one?
class Footprints {
 public:
  explicit Footprints(const std::vector<Building>& b) : b_(b), grid_(25.0, 1L << 62) {
    for (uint32_t i = 0; i < b.size(); ++i)
      for (const auto& p : b[i].footprint) grid_.insert(geo2::ring_box(p.outer), i);
  }
  bool covers(const Vec2& p) {
    bool hit = false;
    grid_.query({p.x, p.y, p.x, p.y}, [&](uint32_t i) {
      for (const auto& poly : b_[i].footprint) {
        if (!geo2::inside(poly.outer, p)) continue;
        bool in_hole = false;
        for (const auto& h : poly.holes) in_hole = in_hole || geo2::inside(h, p);
        if (!in_hole) hit = true;
      }
      return hit;
    });
    return hit;
  }

 private:
  const std::vector<Building>& b_;
  geo2::BoxGrid grid_;
};

// The jittered grid of one area at cell `s`: the points inside it.
std::vector<Vec2> jittered(const AreaRings& a, double s, uint64_t seed) {
  std::vector<Vec2> out;
  // the grid's origin is seeded too, so that neighbouring areas do not line up
  const double ox = a.box.x0 - s * unit(seed, 11), oy = a.box.y0 - s * unit(seed, 12);
  const long nx = static_cast<long>(std::ceil((a.box.x1 - ox) / s)), ny = static_cast<long>(std::ceil((a.box.y1 - oy) / s));
  for (long j = 0; j < ny; ++j)
    for (long i = 0; i < nx; ++i) {
      const uint64_t cell = seed ^ splitmix64(static_cast<uint64_t>(j) << 32 ^ static_cast<uint64_t>(i));
      const Vec2 p{ox + (i + unit(cell, 21)) * s, oy + (j + unit(cell, 22)) * s};
      if (a.inside(p)) out.push_back(p);
    }
  return out;
}

}  // namespace

uint64_t tree_seed(const std::string& source_id) {
  uint64_t h = 0xcbf29ce484222325ULL;  // FNV-1a 64
  for (unsigned char c : source_id) h = (h ^ c) * 0x100000001b3ULL;
  return splitmix64(h);
}

std::vector<Tree> plant_trees(const SourceData& src, const Frame& frame, const Ground& ground, const std::vector<Building>& buildings,
                              const TreeOptions& opt, TreeStats& stats) {
  std::vector<Tree> out;
  auto place = [&](Tree& t, const Vec2& p) { t.at = {p.x, p.y, ground_height(ground, p.x, p.y)}; };
  for (const auto& s : src.trees) {
    Tree t;
    t.source_id = s.source_id;
    t.source = s.row ? Tree::row : Tree::node;
    t.kind = kind_of(s.leaf_type, s.genus, "", tree_seed(s.source_id));
    Ring r;
    to_enu(frame, {s.at}, r);
    place(t, r.front());
    shape(t, s.height, stats);
    (s.row ? stats.rows : stats.nodes) += 1;
    out.push_back(std::move(t));
  }
  Footprints footprints(buildings);
  const double cell = 100.0 / std::sqrt(std::max(opt.density, 1e-9));  // 1 ha = 100 m × 100 m
  for (const auto& area : src.areas) {
    if (area.kind.empty() || !(opt.density > 0) || opt.max_per_area <= 0) continue;
    AreaRings a;
    for (const auto* rings : {&area.outers, &area.inners})
      for (const auto& ll : *rings) {
        Ring r;
        to_enu(frame, ll, r);
        if (r.size() < 3) continue;
        const geo2::Box b = geo2::ring_box(r);
        a.box = {std::min(a.box.x0, b.x0), std::min(a.box.y0, b.y0), std::max(a.box.x1, b.x1), std::max(a.box.y1, b.y1)};
        a.rings.push_back(std::move(r));
      }
    if (a.rings.empty()) continue;
    const uint64_t seed = tree_seed(area.source_id);
    double s = cell;
    std::vector<Vec2> pts = jittered(a, s, seed);
    bool sparser = false;
    while (static_cast<long>(pts.size()) > opt.max_per_area) {
      s *= std::sqrt(static_cast<double>(pts.size()) / opt.max_per_area) * 1.01;
      pts = jittered(a, s, seed);
      sparser = true;
    }
    stats.areas += 1, stats.sparser += sparser;
    long k = 0;
    for (const Vec2& p : pts) {
      ++k;
      // no tree grows through a roof: a point under a footprint is left out (and counted)
      if (footprints.covers(p)) {
        stats.in_footprint += 1;
        continue;
      }
      Tree t;
      t.source_id = area.source_id + "/t" + std::to_string(k);
      t.source = Tree::area;
      t.kind = kind_of(area.leaf_type, "", area.kind, tree_seed(t.source_id));
      place(t, p);
      shape(t, "", stats);
      stats.scattered += 1;
      out.push_back(std::move(t));
    }
  }
  std::sort(out.begin(), out.end(), [](const Tree& a, const Tree& b) { return a.source_id < b.source_id; });
  return out;
}

}  // namespace merian
