// The shard grid and the tile tree anchored on it (docs/tile-format.md
// "Shards"). Shards made by different processes must agree on which building
// is whose and on the tiles they write, so both the grid and the tree below a
// cell depend on nothing but the building's position: Web Mercator tile
// coordinates (the slippy-map scheme, EPSG:3857), split at powers of two,
// which doubles represent exactly, so a node's quadrant is floor() of the
// point's coordinates at the child's level, the same test as the cell's.
#include <algorithm>
#include <cmath>
#include <map>

#include "nearest_leaf.h"
#include "merian/pipeline.h"

namespace merian {
namespace {

constexpr double kPi = 3.14159265358979323846;
// The Web Mercator sphere's circumference (WGS84 semi-major axis × 2π): a
// tile's side at the equator is this / 2^level.
constexpr double kEquator = 40075016.685578488;
// Tile coordinates stay in 32 bits: levels below a cell are capped here.
constexpr int kMaxLevel = 30;


// Tile (x, y south) of the unit point at `level`.
long tile_coord(double unit, int level) { return static_cast<long>(std::floor(std::ldexp(unit, level))); }

// Fills the node's square from its tile: x0, y0 the root-frame position of
// the tile's south-west corner, size its side on the ground at its centre.
void place(TileNode& n, long ys, const Frame& frame) {
  const double scale = std::ldexp(1.0, -n.level);
  auto lat_of = [](double unit_y) { return std::atan(std::sinh(kPi * (1 - 2 * unit_y))) * 180 / kPi; };
  const double lon0 = n.x * scale * 360 - 180, lat0 = lat_of((ys + 1) * scale);
  const double lat_mid = lat_of((ys + 0.5) * scale);
  Ring corner;
  to_enu(frame, {{lon0, lat0}}, corner);
  n.x0 = corner[0].x, n.y0 = corner[0].y;
  n.size = kEquator * std::cos(lat_mid * kPi / 180) * scale;
}

struct Anchored {
  const std::vector<Building>& bs;
  const std::vector<Vec2>& unit;  // per building, mercator_unit of its centroid
  const Frame& frame;
  int max_level;
  int max_features;

  // y south of a node (TileNode::y grows north)
  static long south(const TileNode& n) { return (1L << n.level) - 1 - n.y; }

  void split(TileNode& node) {
    if (static_cast<int>(node.buildings.size()) <= max_features || node.level >= max_level) return;
    std::map<int, TileNode> kids;  // by quadrant: x bit | north bit << 1
    const int level = node.level + 1;
    for (uint32_t i : node.buildings) {
      const long x = tile_coord(unit[i].x, level), ys = tile_coord(unit[i].y, level);
      const long yn = (1L << level) - 1 - ys;
      const int q = static_cast<int>((x & 1) | ((yn & 1) << 1));
      TileNode& k = kids[q];
      if (k.buildings.empty()) {
        k.level = level, k.x = static_cast<int>(x), k.y = static_cast<int>(yn);
        place(k, ys, frame);
      }
      k.buildings.push_back(i);
    }
    node.buildings.clear();
    for (auto& [q, k] : kids) {
      split(k);
      node.children.push_back(std::move(k));
    }
  }

  // The leaf of the subtree nearest to p (unit coordinates), like partition()'s
  // locate: the child whose tile holds p, else the nearest one at each level.
  TileNode& locate(TileNode& node, const Vec2& p) {
    return nearest_leaf(node, p, [](const TileNode& k) {
      const double s = std::ldexp(1.0, -k.level);
      return Square{k.x * s, south(k) * s, s};
    });
  }
};

}  // namespace

// splitmix64's finaliser (Steele, Lea & Flood 2014, "Fast splittable
// pseudorandom number generators"): every bit of the input moves the output.
uint64_t splitmix64(uint64_t z) {
  z += 0x9e3779b97f4a7c15ULL;
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

Vec2 mercator_unit(double lon, double lat) {
  // Web Mercator stops at ±85.0511°, where the map is square
  const double phi = std::clamp(lat, -85.05112878, 85.05112878) * kPi / 180;
  const double x = (lon + 180) / 360;
  const double y = (1 - std::asinh(std::tan(phi)) / kPi) / 2;
  // the east and south borders of the world belong to its last tile
  const double below_one = std::nextafter(1.0, 0.0);
  return {std::clamp(x, 0.0, below_one), std::clamp(y, 0.0, below_one)};
}

ShardCell shard_cell(double lon, double lat) {
  const Vec2 u = mercator_unit(lon, lat);
  return {static_cast<int>(tile_coord(u.x, kShardLevel)), static_cast<int>(tile_coord(u.y, kShardLevel))};
}

int shard_of(const ShardCell& c, int count) {
  const uint64_t key = (static_cast<uint64_t>(static_cast<uint32_t>(c.x)) << 32) | static_cast<uint32_t>(c.y);
  return static_cast<int>(splitmix64(key) % static_cast<uint64_t>(count));
}

ShardCell shard_cell_of(const Frame& frame, const Vec2& enu) {
  const LonLat ll = to_lonlat(frame, enu);
  return shard_cell(ll.lon, ll.lat);
}

TileNode partition_anchored(const std::vector<Building>& bs, const Frame& frame, const PartitionOptions& opt,
                            std::vector<uint32_t>& orphans) {
  std::vector<Vec2> unit(bs.size());
  for (uint32_t i = 0; i < bs.size(); ++i) {
    const LonLat ll = to_lonlat(frame, bs[i].centroid);
    unit[i] = mercator_unit(ll.lon, ll.lat);
  }
  Anchored a{bs, unit, frame, std::min(kShardLevel + opt.max_depth, kMaxLevel), opt.max_features_per_tile};
  // the cells, by (x, y south): each holds its buildings with geometry in input order
  std::map<ShardCell, TileNode> cells;
  std::vector<uint32_t> loose;
  for (uint32_t i = 0; i < bs.size(); ++i) {
    if (bs[i].footprint.empty()) { loose.push_back(i); continue; }
    const ShardCell c{static_cast<int>(tile_coord(unit[i].x, kShardLevel)), static_cast<int>(tile_coord(unit[i].y, kShardLevel))};
    TileNode& n = cells[c];
    if (n.buildings.empty()) {
      n.level = kShardLevel, n.x = c.x, n.y = static_cast<int>((1L << kShardLevel) - 1 - c.y);
      place(n, c.y, frame);
    }
    n.buildings.push_back(i);
  }
  for (auto& [c, n] : cells) a.split(n);
  for (uint32_t i : loose) {
    const ShardCell c{static_cast<int>(tile_coord(unit[i].x, kShardLevel)), static_cast<int>(tile_coord(unit[i].y, kShardLevel))};
    auto it = cells.find(c);
    if (it == cells.end()) { orphans.push_back(i); continue; }
    TileNode& leaf = a.locate(it->second, unit[i]);
    leaf.buildings.insert(std::upper_bound(leaf.buildings.begin(), leaf.buildings.end(), i), i);
  }
  if (cells.empty()) return TileNode{};

  // above the cells: parents level by level until one node is left; a parent
  // with a single child is that child (no tile repeats another one coarser)
  std::vector<TileNode> level;
  for (auto& [c, n] : cells) level.push_back(std::move(n));
  for (int l = kShardLevel; level.size() > 1; --l) {
    std::map<std::pair<long, long>, std::vector<TileNode>> groups;  // parent (y south, x) → children
    // a child left alone further down is deeper than l: its ancestor at l - 1 decides
    for (auto& n : level) {
      const int up_by = n.level - l + 1;
      groups[{Anchored::south(n) >> up_by, static_cast<long>(n.x) >> up_by}].push_back(std::move(n));
    }
    std::vector<TileNode> up;
    for (auto& [key, kids] : groups) {
      if (kids.size() == 1) { up.push_back(std::move(kids.front())); continue; }
      TileNode p;
      p.level = l - 1, p.x = static_cast<int>(key.second), p.y = static_cast<int>((1L << p.level) - 1 - key.first);
      place(p, key.first, frame);
      // quadrant order, as partition(): x bit, then the north bit
      auto quadrant = [l](const TileNode& u) {
        const int by = u.level - l;
        return std::make_pair((u.y >> by) & 1, (u.x >> by) & 1);
      };
      std::sort(kids.begin(), kids.end(), [&](const TileNode& u, const TileNode& v) { return quadrant(u) < quadrant(v); });
      p.children = std::move(kids);
      up.push_back(std::move(p));
    }
    level = std::move(up);
  }
  return std::move(level.front());
}

}  // namespace merian
