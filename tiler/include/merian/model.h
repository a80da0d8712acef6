// Plain data passed between the tiler's stages (pipeline.h). No
// behaviour here: every stage in pipeline.h is a free function from these
// structs to these structs, so each can be tested alone.
#pragma once
#include <algorithm>
#include <array>
#include <cstdint>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace merian {

// ---------------------------------------------------------------- read ----

struct LonLat {
  double lon = 0, lat = 0;  // degrees, WGS84
};
using LonLatRing = std::vector<LonLat>;

// The tags a stage may look at, in source order. Kept generic so that GeoJSON
// attributes and OSM tags look the same to the model stage.
struct Tags {
  std::vector<std::pair<std::string, std::string>> items;

  const std::string* find(std::string_view key) const {
    for (const auto& kv : items)
      if (kv.first == key) return &kv.second;
    return nullptr;
  }
};

// One building object of the input, as read: rings still in lon/lat, possibly
// broken (unclosed, duplicated points, self-intersecting...).
struct SourceBuilding {
  std::string source_id;  // "way/123", "relation/456", GeoJSON feature id
  bool is_part = false;   // OSM building:part (Simple 3D Buildings)
  std::vector<LonLatRing> outers;
  std::vector<LonLatRing> inners;  // holes; assigned to their outer by repair
  Tags tags;
  // OSM entrance=* nodes (not "no") of its outline: the doors of its façades
  // (docs/tile-format.md "Façades"); other inputs have none
  LonLatRing entrances;
};

// An input object that cannot leave as a feature (report.json `incomplete`).
struct Incomplete {
  std::string id;
  std::string reason;
};

// A line of the input (OSM highway, railway, waterway, natural=coastline):
// the ground features drawn as areas of a width (src/model/ground.cpp) and,
// those with `cell_border`, the borders of cells (src/generalize/cells.cpp).
struct SourceLine {
  std::string kind;  // "highway=residential", "railway=rail", "waterway=river", "natural=coastline"
  LonLatRing points;
  std::string source_id;     // "way/123"
  std::string width;         // the `width` tag as given, "" if none
  bool cell_border = true;   // bounds blocks (streets, rails, rivers, coastline; not paths or service roads)
};

// A ground area of the input (natural=water, leisure=park, ...; config/ground.json
// says which): rings in lon/lat as read, `cls` the ground class it was read as.
struct SourceArea {
  std::string source_id;
  std::string cls;
  std::vector<LonLatRing> outers;
  std::vector<LonLatRing> inners;
  // Trees are scattered in natural=wood, landuse=forest and natural=scrub areas
  // (src/model/trees.cpp): `kind` is that tag ("natural=wood"), "" for any
  // other area; `leaf_type` the area's leaf_type tag, "" if none.
  std::string kind;
  std::string leaf_type;
};

// A tree of the input: natural=tree nodes and the nodes of tree_row ways
// (a node that is both is one tree, the node's).
struct SourceTree {
  std::string source_id;  // "node/123", or "way/7/3" for the 3rd node of tree row way/7
  LonLat at;
  std::string height;     // the `height` tag as given (the row's for a row), "" if none
  std::string leaf_type;  // leaf_type tag ("needleleaved", "broadleaved"), "" if none
  std::string genus;      // genus tag ("Pinus", ...), "" if none
  bool row = false;       // a tree_row node
};

struct SourceData {
  std::vector<SourceBuilding> buildings;
  std::vector<SourceLine> lines;
  std::vector<SourceArea> areas;
  std::vector<SourceTree> trees;
  std::vector<Incomplete> incomplete;         // buildings only (report: buildings_in counts them)
  std::vector<Incomplete> ground_incomplete;  // ground areas that cannot be assembled
  std::vector<Incomplete> tree_incomplete;    // tree rows with nodes missing from the extract
  std::vector<std::string> inputs;  // paths read, for the report
};

// --------------------------------------------------------------- frames ---

struct Vec2 {
  double x = 0, y = 0;
};
struct Vec3 {
  double x = 0, y = 0, z = 0;
};
using Ring = std::vector<Vec2>;

// A polygon in the root ENU frame (metres): outer ring counter-clockwise,
// holes clockwise (after repair).
struct Polygon {
  Ring outer;
  std::vector<Ring> holes;
};

// A SourceLine in the root frame.
struct Line {
  std::string kind;
  Ring points;
  std::string source_id;
  std::string width;
  bool cell_border = true;
};

// The root frame of a dataset (docs/tile-format.md "Frames").
using Mat4 = std::array<double, 16>;  // column-major 4x4

struct Frame {
  double lon0 = 0, lat0 = 0, h0 = 0;
  std::array<double, 16> enu_to_ecef{};  // column-major
};

// ---------------------------------------------------------------- model ---

// Roof description (OSM Simple 3D Buildings roof:* tags). LoD1 only uses
// `height` (the roof is part of the prism); the LoD2 builder (src/model/roofs*)
// reads all of it.
struct Roof {
  std::string shape;         // roof:shape as given, "" if none
  double height = 0;         // roof:height (or roof:levels × level height), m; 0 if unknown
  double angle = -1;         // roof:angle, degrees; -1 if unknown
  double direction = -1;     // roof:direction, degrees clockwise from north; -1 if unknown
  std::string orientation;   // roof:orientation: "along", "across" or ""
  std::string colour;        // roof:colour as "#rrggbb", "" if none or unreadable
  // Not a tag: the ridge direction (unit, ENU) from the party walls the footprint
  // shares with neighbours (src/model/party_walls.cpp), perpendicular to them;
  // {0, 0} when it shares none.
  Vec2 party_ridge;
};

struct Building {
  std::string source_id;
  std::string name;
  std::string building;  // `building` or `building:part` value
  bool is_part = false;
  std::vector<Polygon> footprint;  // ENU metres, repaired; empty → no geometry
  double height = 0;       // top above ground (m)
  double min_height = 0;   // bottom above ground (m)
  // z of the ground it stands on (root frame, m): the lowest ground under its
  // footprint (merian/ground.h ground_range); 0 on the plane. Its solid is
  // built from base + min_height to base + height.
  double base = 0;
  int levels = -1;         // building:levels, -1 unknown
  std::vector<Vec2> entrances;  // SourceBuilding::entrances in the root plane (m)
  Roof roof;
  Vec2 centroid;           // footprint centroid, for partitioning
  double area = 0;         // footprint area, m²
  std::vector<std::string> fallbacks;  // reasons, in the order they happened
  // --landmarks (src/model/landmarks.cpp): the landmark's own triangles (3 vertices
  // each, root ENU frame, z above ground) and a Surface per triangle; when set they
  // are the building's geometry instead of a generated solid.
  std::vector<Vec3> landmark;
  std::vector<uint8_t> landmark_surfaces;
  // Why the building is in the landmark tier (docs/tile-format.md "Landmark
  // tier"): "cityjson", "tag:<key>", "height", "part_of_landmark"; "" if not.
  std::string landmark_tier;
};

// Tallies a stage adds to; merged into report.json.
struct Counters {
  std::vector<std::pair<std::string, long>> items;  // kept sorted by key
  void add(std::string_view key, long n = 1);
  long get(std::string_view key) const;
};

// ------------------------------------------------------------ mesh/edges --

// Triangle mesh in the glTF frame of one tile (y up, metres, relative to the
// tile centre). Flat normals: vertices are not shared across faces.
struct Mesh {
  std::vector<float> positions;       // xyz
  std::vector<float> normals;         // xyz
  std::vector<uint32_t> feature_ids;  // per vertex
  std::vector<uint32_t> indices;      // triangles, counter-clockwise seen from outside
  // Per vertex Surface, or empty when unknown (docs/tile-format.md _FEATURE_ID_1).
  std::vector<uint8_t> surfaces;
  std::size_t vertex_count() const { return feature_ids.size(); }
};

// Which part of a building a face belongs to, or which ground class
// (docs/tile-format.md "Surface tags"; the ground classes in the order of
// config/ground.json "classes").
enum class Surface : uint8_t {
  ground = 0, wall = 1, roof = 2,
  street = 3, rail = 4, pedestrian = 5, water = 6, green = 7, wood = 8
};
constexpr int kSurfaceCount = 9;

enum class EdgeClass : uint8_t { crease = 0, border = 1 };

// Principal edges as vertex index pairs into a Mesh; each pair is an edge of
// one of the mesh's triangles.
struct EdgeSet {
  std::vector<uint32_t> lines;  // pairs
  std::vector<EdgeClass> classes;  // one per pair
};

// Edge classes of MERIAN_npr_edges `info` bits 0-2 (docs/tile-format.md).
enum class NprEdgeClass : uint8_t {
  ridge = 0, hip = 1, valley = 2, eave = 3, wall_corner = 4, footprint = 5, border = 6, verge = 7
};

// What stylized strokes need per principal edge beside the outline pair
// (derive_edge_records, MERIAN_npr_edges): the two faces' normals, a class
// from the geometry and a stable seed, plus the smooth seams (below the
// crease angle) that can only be drawn as silhouettes.
struct EdgeRecords {
  EdgeSet smooth;                  // smooth seams: vertex pairs into the mesh (not outline edges)
  // Per edge, outline edges first (same order), then `smooth`:
  std::vector<float> normal_a;     // xyz, the face whose triangle holds the pair
  std::vector<float> normal_b;     // xyz, the other face (= normal_a for borders)
  std::vector<uint16_t> info;      // class | smooth << 3 | seed << 4
};

// ---------------------------------------------------------------- tiles ---

struct Box {
  Vec3 lo{1e300, 1e300, 1e300}, hi{-1e300, -1e300, -1e300};
  bool empty() const { return lo.x > hi.x; }
  void add(const Vec3& p) {
    lo = {std::min(lo.x, p.x), std::min(lo.y, p.y), std::min(lo.z, p.z)};
    hi = {std::max(hi.x, p.x), std::max(hi.y, p.y), std::max(hi.z, p.z)};
  }
  void add(const Box& b) {
    if (!b.empty()) { add(b.lo); add(b.hi); }
  }
};

// A quadtree node. Leaves hold building indices (into the building vector,
// sorted by source id); inner nodes hold children only.
struct TileNode {
  int level = 0, x = 0, y = 0;  // x grows east, y grows north, per level
  double x0 = 0, y0 = 0, size = 0;  // the node's square in the root frame
  std::vector<uint32_t> buildings;
  std::vector<TileNode> children;
  Box bounds;                 // root frame, filled when the content is built
  double max_height = 0;      // of buildings in the subtree
  Vec3 centre;                // tile frame origin in the root frame (tiles with content)
  Mat4 frame{};               // tile frame → ECEF (tiles with content, tile_frame)
  Box frame_bounds;           // the content in its own frame
  // generalized inner tiles (docs/tile-format.md "Levels"): content written,
  // the content's own bounds, the measured geometric error
  bool content = false;
  Box content_bounds;
  double geometric_error = 0;
  // --shard: a node above the shard grid's cells depicts its share alone, so
  // its URI names the share ("shard-<i>-of-<N>"); "" for every other node
  std::string share;
  bool leaf() const { return children.empty(); }
};

// One row of the property table (docs/tile-format.md).
struct FeatureRow {
  std::string source_id, name, building, roof_shape, roof_colour, fallbacks;
  float height = 0, min_height = 0;
  int16_t levels = -1;
  // Generalized solids: the source ids of the buildings it stands for
  // (comma-separated) and how many; leaves have none.
  std::string members;
  uint32_t member_count = 0;
  std::string landmark;  // why it is in the landmark tier (Building::landmark_tier), "" if not
  // the building's entrances in the tile frame: glTF x, z pairs in decimetres (INT16,
  // within ±3276.7 m of the tile centre), empty if none (docs/tile-format.md
  // "Façades"); written by entrances_to_rows
  std::vector<int16_t> entrances;
};

// What write_glb encodes: everything derived, nothing left to compute.
struct TileContent {
  Mesh mesh;
  EdgeSet edges;                     // outline (CESIUM_primitive_outline)
  std::vector<FeatureRow> features;  // feature id i = row i
  Mesh shadow;  // light-independent shadow volumes (shadow_volume.h); empty: none
  // the rows' entrances as points (glTF frame like `mesh`, feature id = row), moved
  // into the tile frame with the mesh and then written into FeatureRow::entrances
  Mesh doors;
};

}  // namespace merian
