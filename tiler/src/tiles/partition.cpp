// Spatial partition (docs/tile-format.md "tileset.json"): a quadtree over the
// footprint centroids in the root frame. A node splits while it holds more
// than max_features_per_tile buildings and is above max_depth; empty
// quadrants get no node. Leaf building lists stay in input order (sorted by
// source id), which makes feature ids stable.
#include <algorithm>
#include <cmath>

#include "merian/pipeline.h"
#include "nearest_leaf.h"

namespace merian {
namespace {

void split(TileNode& node, const std::vector<Building>& bs, const PartitionOptions& opt) {
  if (static_cast<int>(node.buildings.size()) <= opt.max_features_per_tile || node.level >= opt.max_depth) return;
  const double half = node.size / 2;
  TileNode kids[4];
  for (int q = 0; q < 4; ++q) {
    kids[q].level = node.level + 1;
    kids[q].x = 2 * node.x + (q & 1);
    kids[q].y = 2 * node.y + (q >> 1);
    kids[q].x0 = node.x0 + (q & 1) * half;
    kids[q].y0 = node.y0 + (q >> 1) * half;
    kids[q].size = half;
  }
  for (uint32_t i : node.buildings) {
    const Vec2& c = bs[i].centroid;
    const int q = (c.x >= node.x0 + half ? 1 : 0) | (c.y >= node.y0 + half ? 2 : 0);
    kids[q].buildings.push_back(i);
  }
  node.buildings.clear();
  for (auto& k : kids)
    if (!k.buildings.empty()) {
      split(k, bs, opt);
      node.children.push_back(std::move(k));
    }
}

// The leaf whose square holds p, or failing that the nearest child at each level.
TileNode& locate(TileNode& node, const Vec2& p) {
  return nearest_leaf(node, p, [](const TileNode& k) { return Square{k.x0, k.y0, k.size}; });
}

}  // namespace

TileNode partition(const std::vector<Building>& bs, const PartitionOptions& opt) {
  TileNode root;
  double x0 = 1e300, y0 = 1e300, x1 = -1e300, y1 = -1e300;
  std::vector<uint32_t> loose;
  for (uint32_t i = 0; i < bs.size(); ++i) {
    if (bs[i].footprint.empty()) { loose.push_back(i); continue; }
    root.buildings.push_back(i);
    x0 = std::min(x0, bs[i].centroid.x), y0 = std::min(y0, bs[i].centroid.y);
    x1 = std::max(x1, bs[i].centroid.x), y1 = std::max(y1, bs[i].centroid.y);
  }
  if (root.buildings.empty()) return root;
  root.x0 = x0, root.y0 = y0;
  root.size = std::max({x1 - x0, y1 - y0, 1.0}) * (1 + 1e-9);
  split(root, bs, opt);
  for (uint32_t i : loose) {
    TileNode& leaf = locate(root, bs[i].centroid);
    leaf.buildings.insert(std::upper_bound(leaf.buildings.begin(), leaf.buildings.end(), i), i);
  }
  return root;
}

std::vector<TileNode*> tile_leaves(TileNode& root) {
  std::vector<TileNode*> out;
  std::vector<TileNode*> stack{&root};
  while (!stack.empty()) {
    TileNode* n = stack.back();
    stack.pop_back();
    if (n->leaf() && !n->buildings.empty()) out.push_back(n);
    for (auto k = n->children.rbegin(); k != n->children.rend(); ++k) stack.push_back(&*k);
  }
  return out;
}

}  // namespace merian
