// The tiler's stages, one free function each (after gltfpack's gltfpack.h), in
// the order a run (tiler.h run_tiler) chains them:
//
//   read → frame → repair → heights      per source object (build_building)
//   → ground                              the ground (merian/ground.h): the plane, or --dem
//   → parts → landmarks → party walls     over all buildings
//   → partition                           quadtree of leaves (--shard: the share, on the grid-anchored tree)
//   → build_tile                          per leaf: model (roofs / prisms / landmarks),
//                                         edges, edge records, shadow volumes
//   → encode (write_glb) → tileset → report → manifest
//
// --resume looks at the output's manifest.json twice (src/pipeline/manifest.h):
// before read (the same input files and options: kept unread) and, with
// --shard, after partition (the share's input objects unchanged: kept).
//
// Each takes plain data (model.h) and returns plain data; failures of a stage
// are values (result.h), bad input data is counted, never thrown. No stage
// mutates the output of an earlier one except where it says so (the model
// stages refine the building list in place, in order).
#pragma once
#include <array>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "merian/ground.h"
#include "merian/model.h"
#include "merian/result.h"
#include "merian/shadow_volume.h"

namespace merian {

// ---- options (one struct per stage; TilerOptions holds them all) -----------

struct RepairOptions {
  double snap = 0.005;           // m: vertices closer than this are merged
  double collinear_sine = 1e-4;  // |sin| of the turn below which a vertex is dropped
  double min_area = 0.5;         // m²: smaller rings are zero-area
};
struct HeightOptions {
  double level_height = 3.0;    // m per building:level (and roof:level)
  double default_height = 9.0;  // m when nothing is tagged (three levels)
  double max_height = 1000.0;   // m: higher is absurd → clamped
};
struct PartyWallOptions {
  double distance = 0.3;        // m: the other edge's ends at most this far from the edge's line
  double angle_degrees = 5;     // anti-parallel within this angle
  double min_overlap = 1.0;     // m of common length for a pair of edges to count
  double min_total = 2.0;       // m of party wall in the winning direction
  double group_degrees = 15;    // party walls within this angle form one direction
};
struct PartitionOptions {
  int max_features_per_tile = 256;
  int max_depth = 12;
};
struct RoofOptions {
  bool lod2 = true;                        // false: every building is an LoD1 prism
  std::string default_shape = "flat";      // no roof:shape tag: "flat" or "plausible" (from the footprint)
  double default_angle = 30;               // degrees, when neither roof:height nor roof:angle is tagged
  double max_roof_fraction = 0.8;          // roof height at most this part of the building's height
  double half_hip_fraction = 0.5;          // half-hipped: gable wall up to this part of the roof height
  double roof_height_scale = 1;            // panoramic maps: roofs lower...
  double body_height_scale = 1;            // ...and bodies higher (Merian-style views)
  double simplify_tolerance = 0.5;         // m, footprint simplification of the second skeleton try
  double skeleton_timeout_ms = 2000;       // per call in a worker process; then the next fallback
  int skeleton_workers = 2;                // forked skeleton processes; 0: call CGAL in-process (unsafe)
  std::string skeleton_fault;              // tests only: "hang" or "crash" makes every worker call do that
  // benchmarks/tests only (scripts/bench/roofs.sh): "flat" builds every roof flat at the building's
  // top (where the fallback puts it); "skeleton_simplified" simplifies each footprint polygon by
  // simplify_tolerance before the normal chain; "" is the normal chain.
  std::string force_method;
  void lod1_only() { lod2 = false; }
};
struct EdgeOptions {
  double crease_degrees = 30.0;  // dihedral angle above which an edge is drawn
  double roof_crease_degrees = 5.0;  // lower threshold where a roof face meets anything (ridges, hips, eaves of flat pitches)
};
struct EncodeOptions {
  double position_error = 0.001;  // m
  int normal_bits = 10;
  int position_bits = 0;          // >0 forces the bit count (benchmarks)
  // Draco encoder speed 0 (best) .. 10. 0 (edgebreaker valence coding, more
  // prediction schemes): geometry 194 -> 146 B per building on Helsinki, encoding
  // +50 % (+13 % of the run), decoding no slower (scripts/bench/tiler.sh sweeps it)
  int speed = 0;
  double height_offset = 0;       // m added to every height above the ellipsoid (--height-offset)
};
struct CellOptions {
  double max_cell_area = 250000;  // m²: a larger face is no block (a park, the sea, the whole extract)
};
struct GeneralizeOptions {
  bool enabled = false;           // --generalize: inner tiles get generalized levels, refine REPLACE; else the leaves alone, refine ADD
  std::string landmark_rules;     // --landmark-rules FILE; "" = config/landmarks.json as compiled in
  CellOptions cells;
  double pixels_per_tile = 256;   // a tile's tolerance is its size / this (one pixel of a 256 px tile)
  double outlier_factor = 1.8;    // taller than this × the cell's weighted height: its own solid...
  double outlier_min_excess = 8;  // ...and at least this many metres above it
  double grid_pixels = 32;        // fallback grid cell = this × the tolerance
  double min_grid = 60;           // m, smallest fallback grid cell
};
struct GroundOptions {
  bool enabled = true;            // --no-ground: buildings alone
  double tile_size = 500;         // m, side of a ground tile (a grid over the extent)
  double lift = 0.05;             // m above the ground plane (drawn over it, under every wall)
  double max_segment_error = 0.1; // m: round joins of street areas approximate the circle this closely
};
struct TreeOptions {
  bool enabled = true;            // --no-trees: no tree tiles
  double density = 100;           // trees per hectare scattered in wood, forest and scrub areas
  int max_per_area = 5000;        // at most this many in one area: a larger one is scattered sparser
  double tile_size = 500;         // m, side of a tree tile (the ground's grid)
};
struct TerrainOptions {
  double error = 0.5;  // m: the leaves' vertical error bound; it doubles per level up
  int cells = 64;      // grid cells per tile side (a power of two)
};
struct DemOptions {
  std::vector<std::string> files;  // --dem, in order of precedence
  double spacing = 0;              // m between ground nodes; 0: the finest DEM's pixel size
  double margin = 100;             // m of ground around the buildings' extent
};
// --shard i/N (docs/tile-format.md "Shards"): the run tiles the buildings whose
// centroid lies in the shard grid's cells assigned to share `index` of `count`,
// on a tile tree anchored on that grid. count 0: no sharding, the whole input.
struct ShardOptions {
  int index = 0, count = 0;
  bool enabled() const { return count > 0; }
};
// The whole run's options (the CLI's option table fills them, tiler.h runs them).
struct TilerOptions {
  std::vector<std::string> inputs;
  std::vector<std::string> landmarks;  // --landmarks CityJSON files (src/model/landmarks.cpp)
  DemOptions dem;      // --dem: the ground (merian/ground.h); none: the plane z = 0
  TerrainOptions terrain;  // terrain tiles of a --dem ground
  std::string output;  // directory; replaced atomically at the end
  bool allow_shrink = false;  // replace it even with an empty or shrunken result (output_guard.h)
  bool resume = false;        // keep the output when its manifest.json says it is up to date (src/pipeline/manifest.h)
  RepairOptions repair;
  HeightOptions heights;
  RoofOptions roofs;
  EdgeOptions edges;
  ShadowOptions shadows;
  PartitionOptions partition;
  EncodeOptions encode;
  GeneralizeOptions generalize;
  GroundOptions ground;
  TreeOptions trees;
  ShardOptions shard;  // --shard i/N: this process tiles part N's share i (src/tiles/shard_grid.cpp)
  int threads = 0;  // 0: one per CPU
  static TilerOptions defaults() { return {}; }
};

// ---- 1 read (src/io) -------------------------------------------------------

// OSM PBF/XML via libosmium: building ways, building multipolygon relations
// (inner members as holes) and building:part ways/relations. Objects whose
// nodes or member ways are missing from the extract go to `incomplete`.
Result<SourceData> read_osm(const std::string& path);
// GeoJSON (or any OGR vector source): every Polygon/MultiPolygon feature is a
// building; attributes become tags.
Result<SourceData> read_ogr(const std::string& path);
// A source as messages, report.json and manifest.json show it: a connection
// string's password=VALUE becomes password=***.
std::string shown_source(const std::string& path);
// CityJSON 1.1/2.0 (src/io/read_cityjson.cpp, merian/cityjson.h): every
// Building and BuildingPart with a footprint; roofType and eaves/ridge
// heights become roof:shape, height, roof:height tags.
Result<SourceData> read_cityjson(const std::string& path);
// Picks the reader by file name and content (.pbf/.osm → OSM, .city.json or
// JSON with "type": "CityJSON" → CityJSON, anything else → OGR).
Result<SourceData> read_input(const std::string& path);
// Moves every building with a non-finite coordinate or one outside lon ±180 /
// lat ±90 to `incomplete`, naming the point (src/io/coordinates.cpp); the
// number moved. read_input applies it to every reader's result.
std::size_t refuse_invalid_coordinates(SourceData& data);

// Scale test data (src/io/replicate_osm.cpp, `merian-tiler replicate`): the
// extract copied N × N, copy (i, j) moved i extents east and j north (plus a
// gap) with every id shifted by a power of ten per copy.
struct ReplicateOptions {
  int n = 3;
  double gap = 0.05;  // between copies, as a part of the extract's extent
};
struct ReplicateStats {
  long nodes = 0, ways = 0, relations = 0;
  double extent_lon = 0, extent_lat = 0;  // degrees covered by the copies
};
Result<ReplicateStats> replicate_osm(const std::string& in, const std::string& out, const ReplicateOptions& opt);

// ---- 2 frame (src/geo) -----------------------------------------------------

// Root frame at the centre of the lon/lat bounding box, height 0.
Frame make_frame(const SourceData& data);
// WGS84 → ECEF → ENU of the frame (GeographicLib LocalCartesian), x y only.
void to_enu(const Frame& frame, const LonLatRing& in, Ring& out);
// Its exact inverse for one point of the frame's plane: {lon, lat} in degrees.
LonLat to_lonlat(const Frame& frame, const Vec2& enu);
// The input's linework (SourceData::lines) in the root frame, in input order.
std::vector<Line> project_lines(const Frame& frame, const std::vector<SourceLine>& lines);
// Tile frames (docs/tile-format.md "Frames"): the stages model in the root
// frame's plane (x, y) with z the height; a tile's content is written in the
// ENU frame of the ellipsoid point under its centre, every vertex through the
// exact map (x, y, z) → the ellipsoid point whose root-frame x, y these are
// (to_enu's inverse), raised z + height_offset along its normal. No flat frame
// is kept, so the vertical error does not grow with the extent.
// ENU → ECEF of the tile frame under root-frame point `centre`, its origin
// `height` above the ellipsoid (the ground: --height-offset), so that the
// tile's plane z = 0 is the ground there.
Mat4 tile_frame(const Frame& frame, const Vec2& centre, double height = 0);
// ECEF of root-frame point (x, y) at height h above the ellipsoid.
Vec3 root_to_ecef(const Frame& frame, const Vec3& p);
// Moves `mesh`, given in the glTF frame relative to root-frame point `centre`,
// into the tile frame `tile` (glTF y-up again): positions exactly, normals by
// the map's inverse-transpose Jacobian. Returns the positions' box in the
// tile frame (z up).
Box to_tile_frame(const Frame& frame, const Vec3& centre, double height_offset, const Mat4& tile, Mesh& mesh);
// The rows' entrances (TileContent::doors) into the tile frame, then written into
// FeatureRow::entrances as glTF x, z in decimetres (docs/tile-format.md "Façades").
// Returns the entrances left out: beyond the INT16 range (±3276.7 m of the tile centre).
std::size_t entrances_to_rows(const Frame& frame, const Vec3& centre, double height_offset, const Mat4& tile, TileContent& c);
// One coordinate of an entrance in the tile frame (m) as INT16 decimetres; false if
// it does not round into [-32767, 32767] (-32768 is left unused, symmetric range).
bool entrance_decimetres(double metres, int16_t& out);

// ---- 3 repair, 4 heights (src/model), per source object --------------------

// Normalises one building's rings into valid polygons: closes rings, removes
// duplicate and collinear vertices, drops zero-area rings, orients outer CCW
// and holes CW, assigns holes to outers, repairs self-intersections (or falls
// back to the convex hull) and drops holes that touch or cross their shell.
// Every fix taken is appended to `fallbacks` (and counted).
std::vector<Polygon> repair_footprint(const std::vector<Ring>& outers,
                                      const std::vector<Ring>& inners,
                                      const RepairOptions& opt,
                                      std::vector<std::string>& fallbacks);

// Resolves height/min_height/levels/roof from tags (docs in heights.cpp).
// Unparseable tags are counted in `invalid_tags` by key.
void resolve_heights(const Tags& tags, const HeightOptions& opt, Building& b,
                     Counters& invalid_tags);

// Whole model stage for one source object: frame, repair, heights, metadata.
Building build_building(const SourceBuilding& src, const Frame& frame,
                        const RepairOptions& ropt, const HeightOptions& hopt,
                        Counters& invalid_tags);

// ---- 4b ground (src/io/read_dem.cpp, merian/ground.h), over all footprints
// The one ground every later stage stands things on (docs/tile-format.md
// "Ground"): without --dem the plane z = 0 (Ground{}); the queries
// ground_height, ground_has_data and ground_range are declared in ground.h.

// The heightfield of the DEMs (GDAL rasters in any CRS) over `extent` (root
// frame, grown by `margin`), at `spacing` metres (0: the finest DEM's pixel
// size on the ground). The first DEM with data at a node gives its height;
// nodes without data are filled from their neighbours (ground.h `measured`).
// A DEM that cannot be opened or georeferenced is an error naming it; one
// that covers nothing of the extent, a warning; none covering anything gives
// the plane, with a warning.
Result<Ground> read_dem(const DemOptions& opt, const Frame& frame, const Box& extent);

// Terrain mesh of the ground over the square [x0, x0 + size]² (src/model/terrain.cpp,
// docs/tile-format.md "Terrain tiles"): RTIN over (cells + 1)² samples (cells a
// power of two), split where a midpoint's error exceeds `max_error`; skirts
// `skirt` metres deep under the border edges.
struct TerrainMesh {
  std::vector<Vec3> vertices;  // root frame
  std::vector<Vec3> normals;   // unit, smooth over the surface; skirts face out
  std::vector<uint32_t> indices;  // counter-clockwise seen from outside; surface first, then skirts
  std::size_t surface_triangles = 0;
  double max_error = 0;  // measured: largest |mesh − ground| at the ground's nodes in the square
  double skirt = 0;
};
TerrainMesh mesh_terrain(const Ground& g, double x0, double y0, double size, int cells, double max_error, double skirt);

// ---- 5 parts, 6 landmarks, 7 party walls (src/model), over all buildings ---

// Outlines whose building:parts cover them keep no geometry of their own
// (Simple 3D Buildings: the parts represent them). Returns how many.
long apply_building_parts(std::vector<Building>& buildings);

// Landmarks (--landmarks, src/model/landmarks.cpp): detailed CityJSON LoD2/LoD3
// buildings that replace generated ones.
struct Landmark {
  std::string id;                  // the top-level CityObject's id
  std::vector<Vec3> triangles;     // root ENU frame, z above the landmark's lowest point
  std::vector<uint8_t> surfaces;   // Surface per triangle
  std::vector<Polygon> ground;     // its GroundSurfaces (xy), else the convex hull of all vertices
  Ring hull;                       // convex hull of all vertices (xy)
  double height = 0;
};
// Reads every top-level Building (with its BuildingParts), Bridge, Tunnel,
// OtherConstruction or GenericCityObject of a CityJSON file (highest LoD ≤ 3)
// and triangulates its surfaces into the frame.
Result<std::vector<Landmark>> read_landmarks(const std::string& path, const Frame& frame);
struct LandmarkStats {
  long placed = 0, by_id = 0, by_overlap = 0, added = 0, replaced = 0;
};
// Each landmark takes the place of the building with its id, else of the one
// whose footprint it overlaps most; other buildings lying mostly (≥ 50 %) under
// it keep their rows but lose their geometry (`replaced_by_landmark`). A
// landmark overlapping nothing becomes a building of its own ("landmark/<id>").
// Keeps `buildings` sorted by source id.
LandmarkStats apply_landmarks(std::vector<Landmark> landmarks, std::vector<Building>& buildings);

// Party walls (src/model/party_walls.cpp): outer footprint edges that are
// collinear with, overlap and face an edge of another building's footprint
// (terraced / row houses, semi-detached pairs). Per building, the party walls
// grouped by direction; the longest group (at least `min_total` metres) gives
// Roof::party_ridge, perpendicular to it: gabled roofs without
// roof:direction / roof:orientation run their ridge from party wall to party
// wall. Uniform grid over the edges; deterministic. Returns how many
// buildings got a direction.
long find_party_walls(std::vector<Building>& buildings, const PartyWallOptions& opt = {});

// ---- 8 partition (src/tiles) -----------------------------------------------

// Quadtree over the centroids of the buildings that have geometry (buildings
// sorted by source id); the others join the leaf nearest to their centroid,
// so that every building is in exactly one leaf and no leaf is without
// geometry.
TileNode partition(const std::vector<Building>& buildings, const PartitionOptions& opt);
// ---- 8 partition, sharded (src/tiles/shard_grid.cpp) ------------------------
// The shard grid: Web Mercator (slippy-map) tiles at zoom kShardLevel, about
// 611 m × cos(latitude) a side, fixed for every input so that shards made on
// different machines agree. A cell holds a point when floor() of the point's
// tile coordinates is the cell, so a point on a border lies in exactly one cell.
constexpr int kShardLevel = 16;
struct ShardCell {
  int x = 0, y = 0;  // slippy-map tile at kShardLevel (y grows south)
  bool operator<(const ShardCell& o) const { return x != o.x ? x < o.x : y < o.y; }
  bool operator==(const ShardCell& o) const { return x == o.x && y == o.y; }
};
// Web Mercator tile coordinates of a point in [0, 1)² of the world (x east, y south).
Vec2 mercator_unit(double lon, double lat);
ShardCell shard_cell(double lon, double lat);
// The share a cell belongs to: a fixed 64-bit mix (splitmix64) of the cell's
// coordinates modulo `count`, so neighbouring cells spread over the shares.
int shard_of(const ShardCell& c, int count);
// The shard cell of a point of the root frame.
ShardCell shard_cell_of(const Frame& frame, const Vec2& enu);
// The tree anchored on the grid: one node per cell holding buildings (level
// kShardLevel, x east, y north, of the world's tiles), split like partition()
// in Web Mercator quadrants while a node holds more than max_features_per_tile
// buildings and is fewer than max_depth levels below its cell; above the cells,
// their ancestors up to the one common to all, nodes with a single child left
// out. A node's size is its tile's side on the ground at its centre. Buildings
// without geometry join the nearest leaf of their own cell; returned in
// `orphans` when their cell has no building with geometry.
TileNode partition_anchored(const std::vector<Building>& buildings, const Frame& frame, const PartitionOptions& opt,
                            std::vector<uint32_t>& orphans);

// The leaves that hold buildings, in tree order (children in quadrant order):
// the tiles build_tile makes. Empty for an empty tree.
std::vector<TileNode*> tile_leaves(TileNode& root);

// ---- 9 build_tile (src/pipeline): model, edges, edge records, shadow volumes

// 9a model (src/model): one closed solid per building, in the tile's frame.

// Appends the building's landmark triangles (flat normals, surfaces tagged) like build_lod2 does.
void emit_landmark(const Building& b, const Vec3& origin, uint32_t feature_id, Mesh& mesh);

// Triangulates a polygon with holes (CGAL constrained Delaunay). Vertices are
// numbered outer first, then each hole in order; appends CCW triangles.
// Returns false if CGAL had to add vertices (input not simple).
bool triangulate_polygon(const Polygon& poly, std::vector<uint32_t>& triangles);
// The polygon triangulated with `cuts` (segments) as constraints too, so that
// no triangle crosses a cut: `points` are its vertices (crossings included),
// `triangles` CCW indices into them. False if nothing is left inside.
bool triangulate_polygon_cut(const Polygon& poly, const std::vector<std::array<Vec2, 2>>& cuts, std::vector<Vec2>& points,
                             std::vector<uint32_t>& triangles);

// LoD1 prism: walls, top cap and bottom cap, closed and watertight, appended
// to `mesh` in the glTF frame relative to `origin` (root ENU) with the given
// feature id. Returns false if the caps could not be triangulated cleanly.
bool extrude_lod1(const Building& b, const Vec3& origin, uint32_t feature_id,
                  Mesh& mesh, std::vector<uint32_t>& scratch);

// How a building's geometry was made, for the report and the metadata.
struct RoofOutcome {
  std::string method;                   // "lod1", "flat", "skeleton", "skeleton_simplified", "skillion", "pyramid", "gable", "barrel", "revolution"
  std::vector<std::string> fallbacks;   // reasons taken on the way (docs/tile-format.md)
  std::string detail;                   // the last failure's explanation (debugging, tests)
};
// The building's top after panoramic scaling (what the mesh reaches).
double scaled_top(const Building& b, const RoofOptions& opt);
// LoD2: walls, roof (by roof:shape, straight skeleton where needed) and
// ground as one closed 2-manifold solid per footprint polygon, surfaces
// tagged. Falls back skeleton → simplified skeleton → flat; returns false
// (nothing appended) only if even the flat solid failed.
bool build_lod2(const Building& b, const Vec3& origin, uint32_t feature_id, const RoofOptions& opt,
                Mesh& mesh, RoofOutcome& outcome);

// 9b edges (src/derive/edges.cpp): principal edges of the triangles
// [first_index, indices.size()) of `mesh`: creases (dihedral angle above the
// threshold) and borders (one triangle).
void derive_edges(const Mesh& mesh, std::size_t first_index,
                  const EdgeOptions& opt, EdgeSet& edges);

// 9c edge records (src/derive/edge_records.cpp): MERIAN_npr_edges per outline
// edge, then the smooth seams whose dihedral angle is at least
// `smooth_min_degrees` (below that they are triangulation diagonals and can
// never be seen as silhouettes). Welds vertices by (feature, exact position).
// Not stored in tiles: the readers run it on the decoded primitive
// (tile_reader.cpp; client/src/core/npr_edges.js is its twin).
EdgeRecords derive_edge_records(const TileContent& c, double smooth_min_degrees = 1.0);

// 9d shadow volumes (src/derive/shadow_volumes.cpp): derive_shadow_volumes in
// merian/shadow_volume.h.

// One solid of a generalized level: an extruded footprint standing for `members`.
struct GenSolid {
  std::vector<Polygon> footprint;  // root frame, outer CCW, holes CW
  double height = 0;               // top above ground
  std::vector<uint32_t> members;   // building indices, ascending
  bool outlier = false;            // one building kept as its own simplified solid
  bool keep_roof = false;          // outlier whose roof is at least a pixel high: LoD2 on the simplified footprint
};
struct GenLevel {
  std::vector<GenSolid> solids;  // by cell key, then outliers by building index
  double error_xy = 0;            // m: Hausdorff distance of the depicted footprints from the full-detail ones
  double error_z = 0;             // m: largest |depicted − full-detail| height of a member
  long merged = 0;                // buildings standing in a block solid
  long outliers = 0;              // buildings kept as their own solid
  long below_pixel = 0;           // buildings whose block vanished (smaller than the level's pixel)
  std::size_t cells = 0;
  std::size_t solid_count = 0;    // solids made (kept when the solids are moved out)
};
// What one leaf becomes; the tree itself is not touched (the run copies
// bounds, centre and max_height into it for the tileset stage).
struct TileStats {
  double model_ms = 0, derive_ms = 0;
  std::size_t vertices = 0, triangles = 0, edges = 0;
  ShadowStats shadow;
  long doors = 0, doors_left_out = 0;  // entrances written, and beyond the INT16 range (entrances_to_rows)
};
struct BuiltTile {
  TileContent content;  // ready for write_glb
  double geometric_error = 0;  // inner tiles: measured deviation from full detail (build_generalized_tile)
  GenLevel level;       // inner tiles: the level's solids are moved out; its counts stay
  Box bounds;           // root frame: footprints from min_height to the scaled top
  Vec3 centre;          // tile frame origin in the root frame
  double max_height = 0;
  std::vector<std::pair<uint32_t, std::string>> extra_fallbacks;  // (building index, reason) taken here
  TileStats stats;
};
// The leaf's buildings in leaf order (feature id = position in leaf.buildings):
// LoD2 solids (roofs.cpp; LoD1 prisms with --lod1, or the convex hull's prism
// if everything else fails) or landmark triangles, their principal edges,
// edge records, shadow volumes and property rows.
BuiltTile build_tile(const TileNode& leaf, const std::vector<Building>& buildings, const TilerOptions& opt);
// 9c + 9d for a tile whose mesh, edges and rows are made: edge records and shadow volumes.
void finish_tile(TileContent& c, const TilerOptions& opt, TileStats& stats);
// An inner tile's content (src/pipeline/build_generalized_tile.cpp,
// docs/tile-format.md "Levels"): every building below it at the level's
// tolerance (node size / pixels_per_tile): generalize_level's block and
// outlier solids, plus the landmark tier's buildings below it (simplified,
// never merged, never dropped), with edges, edge records, shadow volumes,
// member lists and the measured geometric error.
struct CellMap;
BuiltTile build_generalized_tile(const TileNode& node, const std::vector<Building>& buildings, const CellMap& cells,
                                 const TilerOptions& opt);

// Terrain tiles (src/pipeline/build_terrain.cpp, docs/tile-format.md "Terrain
// tiles"): a quadtree of squares over the ground's grid, the leaves sampling
// the ground's own nodes (cells × spacing each), the root covering the grid;
// a node's error bound is TerrainOptions::error × 2^(levels below it).
struct TerrainNode {
  int level = 0, x = 0, y = 0;
  double x0 = 0, y0 = 0, size = 0;  // the square in the root frame (size 0: no terrain)
  double max_error = 0;             // the RTIN bound of its mesh
  double geometric_error = 0;       // measured, never below a child's (set by the run)
  Box bounds;                       // root frame, its subtree's meshes (set by the run)
  Vec3 centre;                      // tile frame origin in the root frame
  Mat4 frame{};                     // tile frame → ECEF (set by the run)
  Box frame_bounds;                 // its mesh in its own frame (set by the run)
  std::vector<TerrainNode> children;
};
TerrainNode terrain_tree(const Ground& g, const TerrainOptions& opt);
std::vector<TerrainNode*> terrain_nodes(TerrainNode& root);  // pre-order; empty without terrain
std::string terrain_uri(const TerrainNode& n);                // terrain/<level>/<x>/<y>.glb
// The node's content: its RTIN mesh with skirts `skirt` metres deep, one
// feature (source_id terrain/<level>/<x>/<y>, building "terrain"), every face
// tagged ground; geometric_error = the mesh's measured error, stats.triangles
// its surface triangles.
BuiltTile build_terrain_tile(const TerrainNode& n, const Ground& g, const TerrainOptions& opt, double skirt);

// The surface the terrain leaves draw (src/model/terrain_surface.cpp): every
// leaf's RTIN mesh at the leaves' bound, on the ground's grid, so that the ground
// features are draped on what a viewer sees at the finest level, not on the
// bilinear ground it approximates (docs/tile-format.md "Ground features").
struct TerrainSurface {
  struct Leaf {
    int ix = 0, iy = 0;                      // its square in leaves: nodes from (ix, iy) × cells
    std::vector<std::array<int, 6>> tris;    // surface triangles as grid nodes (i, j) × 3, counter-clockwise
    std::vector<std::array<double, 3>> z;    // their corners' heights
    std::vector<std::vector<uint32_t>> cells;  // per grid cell of the leaf (cells²): the triangles touching it
  };
  const Ground* ground = nullptr;  // beyond every leaf the ground itself (ground_height)
  double x0 = 0, y0 = 0, spacing = 0;  // the ground's grid: node (i, j) at (x0 + i spacing, y0 + j spacing)
  int cells = 0;                   // grid cells per leaf side
  std::vector<Leaf> leaves;        // sorted by (iy, ix)
  bool empty() const { return leaves.empty(); }
};
// Empty without terrain (a flat ground).
TerrainSurface terrain_surface(const Ground& g, const TerrainNode& root, const TerrainOptions& opt);
struct SurfacePoint {
  double z = 0;
  Vec3 normal{0, 0, 1};
  bool on_leaf = false;  // false: beyond every leaf, the ground's height
};
// The leaves' surface at (x, y): where leaves meet (their borders need not
// share vertices, "No cracks"), the highest of them.
SurfacePoint surface_at(const TerrainSurface& s, double x, double y);
// Every edge of the leaves' triangles that meets `box` (xy), once per leaf, in the root frame.
std::vector<std::array<Vec2, 2>> surface_edges(const TerrainSurface& s, const Box& box);

// ---- 10 encode (src/tiles/gltf_writer.cpp) ---------------------------------

// Position quantisation rule of docs/tile-format.md.
int position_bits_for(double extent, double error);
// Writes one .glb (Draco + EXT_mesh_features + EXT_structural_metadata +
// CESIUM_primitive_outline and MERIAN_npr_edges indices remapped to the
// decoded Draco vertices + the shadow-volume primitive). Encodes only: the
// content must be fully derived (build_tile), else it is an error.
Result<std::vector<uint8_t>> write_glb(const TileContent& content, const EncodeOptions& opt);


// ---- 11 tileset (src/tiles/tileset_writer.cpp) -----------------------------

// Fills inner nodes' bounds and max_height from their children (post-order).
void finish_bounds(TileNode& node);

// tileset.json for the tree (content URIs tiles/<level>/<x>/<y>.glb). An
// empty tree (a root leaf without buildings) gives a valid tileset whose root
// has no content and a unit box at the origin, so consumers need no special
// case.
nlohmann::json make_tileset(const TileNode& root, const Frame& frame,
                            const std::string& generator);
std::string tile_uri(const TileNode& node);
// The tileset with terrain beside the buildings: a root (ENU→ECEF, refine ADD)
// whose children are the buildings' root and the terrain's (refine REPLACE),
// and the ground for cameras as tileset `extras.merian_ground` (at most
// 128 × 128 nodes of it, heights to the centimetre; docs/tile-format.md).
nlohmann::json add_terrain(const nlohmann::json& tileset, const TerrainNode& terrain, const Ground& ground, const Frame& frame);


// ---- ground (src/model/ground*.cpp, src/pipeline/build_ground_tile.cpp) ---
// Streets, rails, water and green as flat areas under the buildings
// (docs/tile-format.md "Ground features"), read from the same OSM input.

// config/ground.json: which ways and areas become which class, line widths,
// the overlap priority.
struct GroundRules {
  struct LineRule {
    std::string key, value;
    Surface cls = Surface::street;
    double width = 0;  // m, when the way has no usable width tag
  };
  struct AreaRule {
    std::string key, value;
    Surface cls = Surface::green;
  };
  std::vector<LineRule> lines;
  std::vector<AreaRule> areas;
  std::vector<Surface> priority;  // first wins an overlap
  Surface coastline = Surface::water;
};
// Parses the rules' JSON text; errors name the offending member.
Result<GroundRules> parse_ground_rules(const std::string& json_text);
// config/ground.json as compiled in, parsed once.
const GroundRules& default_ground_rules();
// The ground class name of a surface ("street", ...), "" for building surfaces.
const char* ground_class_name(Surface s);
// The rule a line's kind ("highway=footway") matches, or null.
const GroundRules::LineRule* ground_line_rule(const GroundRules& rules, const std::string& kind);

// One ground feature in the root frame: an OSM object (or the sea of the
// coastline) as polygons, before overlaps are resolved.
struct GroundFeature {
  std::string source_id;
  Surface cls = Surface::street;
  std::vector<Polygon> area;  // outer CCW, holes CW
  Box bounds;                 // xy of `area`
};
struct GroundStats {
  long lines = 0, areas = 0, sea = 0;  // features made from each source
  long width_tag = 0;                  // lines whose width tag gave the width
  Counters invalid;                    // reason → objects left out (also in ground_incomplete)
};
// Areas and lines (buffered by their width tag, else the class width) as
// ground features, plus the sea from the coastline within `extent`
// (make_sea). Objects that give no area go to `incomplete` with the reason.
std::vector<GroundFeature> make_ground_features(const std::vector<Line>& lines, const std::vector<SourceArea>& areas,
                                                const Frame& frame, const Box& extent, const GroundRules& rules,
                                                const GroundOptions& opt, GroundStats& stats,
                                                std::vector<Incomplete>& incomplete);
// The sea (src/model/ground_sea.cpp): natural=coastline ways have the land
// on their left (OSM). Ways are joined end to end into chains; a closed
// chain is an island (or a lake-like water ring when clockwise); an open
// chain, clipped by the extract, is extended from its ends straight to the
// nearest side of `extent` and the sea is closed along the extent's border
// clockwise from a chain's end to the next chain's start. Coastline islands
// alone (no open chain) leave the sea all around them. Empty without a coastline.
std::vector<Polygon> make_sea(const std::vector<Line>& lines, const Box& extent);
// The sea cuts the ground (docs/tile-format.md "Ground"): every ground node
// under the sea is lowered to sea level, z = min(z, 0) (the DEM's datum), so
// that neither the terrain nor what stands on the coast rises above the water
// where a DEM's pixels blur the coast or its voids were filled from the land
// around. Returns the nodes lowered; nothing for a flat ground.
long cut_sea(Ground& g, const std::vector<Polygon>& sea);

// One ground tile: the features clipped to the square, overlaps resolved by
// the priority (then by source id), triangulated at `lift`, feature rows
// (source id, class in `building`), surface = class, border edges (except
// along the square's border, where the clip cut them).
struct GroundTile {
  int x = 0, y = 0;                 // grid cell
  double x0 = 0, y0 = 0, size = 0;  // the square in the root frame
  std::vector<uint32_t> features;   // indices into the feature list whose bounds touch the square
};
// With a terrain `drape` (non-empty) each feature is cut along the leaves'
// triangles and laid `lift` above their surface; else flat at `lift`.
BuiltTile build_ground_tile(const GroundTile& tile, const std::vector<GroundFeature>& features,
                            const GroundRules& rules, const TilerOptions& opt, const TerrainSurface* drape = nullptr);
// The grid over `extent` (tile_size squares) with the features touching each
// square; squares without features are left out.
std::vector<GroundTile> ground_grid(const std::vector<GroundFeature>& features, const Box& extent, double tile_size);
std::string ground_tile_uri(const GroundTile& t);
// A written ground tile, for the tileset.
struct GroundTileOut {
  std::string uri;
  Box bounds;   // root frame
  Vec3 centre;  // tile frame origin in the root frame
  Mat4 frame{};       // tile frame → ECEF
  Box frame_bounds;   // in the tile frame
};
// Appends the ground subtree to tileset.json's root (tileset_writer.cpp): one
// node without content (refine ADD) over the ground tiles; a root without
// children gets a geometric error so that clients refine into it.
void add_ground(nlohmann::json& tileset, const std::vector<GroundTileOut>& tiles, const TileNode& root);

// ---- trees (src/model/trees.cpp, tree_prototypes.cpp, src/pipeline/build_tree_tile.cpp)
// Vegetation as instanced prototypes (docs/tile-format.md "Trees"; Döllner &
// Buchholz: a few shapes varied in height, crown and orientation by a seed).

enum class TreeKind : uint8_t { conifer = 0, broadleaf = 1, shrub = 2 };
constexpr int kTreeKinds = 3;
const char* tree_kind_name(TreeKind k);  // "conifer", "broadleaf", "shrub"
// One tree to draw, in the root frame.
struct Tree {
  std::string source_id;  // "node/1", "way/7/3" (row node), "way/9/t12" (scattered in way/9)
  Vec3 at;                // where the trunk meets the ground (z: ground_height)
  double height = 0;      // m, the `height` tag or seeded by kind
  double crown = 0;       // m, crown diameter, seeded
  double yaw = 0;         // radians about the vertical, seeded
  TreeKind kind = TreeKind::broadleaf;
  enum Source : uint8_t { node = 0, row = 1, area = 2 } source = node;
};
struct TreeStats {
  long nodes = 0, rows = 0, scattered = 0;  // planted by source
  long areas = 0;                 // areas scattered in
  long sparser = 0;               // areas scattered sparser than the density (max_per_area)
  long in_footprint = 0;          // scattered points left out under a building's footprint
  Counters invalid_tags;          // `height` tags that do not parse (the tree gets a seeded height)
};
// The trees of the input: every SourceTree, plus a jittered grid in every
// area with a SourceArea::kind (density per hectare, seeded by the area's id,
// the grid widened until at most max_per_area fall inside), outside every
// building footprint; each on the ground. Sorted by source id.
std::vector<Tree> plant_trees(const SourceData& src, const Frame& frame, const Ground& ground,
                              const std::vector<Building>& buildings, const TreeOptions& opt, TreeStats& stats);
// splitmix64's finaliser (shard_grid.cpp): a fixed 64-bit mix, the one hash of
// stable seeds (shard shares, trees).
uint64_t splitmix64(uint64_t z);
// A tree's stable 64-bit seed: splitmix64 over the FNV-1a hash of its source id
// (the same id gives the same tree on every machine and in every run).
uint64_t tree_seed(const std::string& source_id);
// The prototype of a kind (tree_prototypes.cpp): a closed low-poly solid of
// unit height and unit crown diameter in the glTF frame (y up, the trunk's
// foot at the origin), flat normals, feature id 0, surfaces wall (trunk) and
// roof (crown).
const Mesh& tree_prototype(TreeKind k);

// One tree tile: the trees whose foot lies in the grid square.
struct TreeTile {
  int x = 0, y = 0;                 // grid cell
  double x0 = 0, y0 = 0, size = 0;  // the square in the root frame
  std::vector<uint32_t> trees;      // indices into the tree list, in its order
};
// The grid of `tile_size` squares anchored at `origin` (the ground's grid)
// with the trees standing in each; squares without trees are left out.
std::vector<TreeTile> tree_grid(const std::vector<Tree>& trees, const Vec2& origin, double tile_size);
std::string tree_tile_uri(const TreeTile& t);  // tiles/trees/<x>/<y>.glb
// What write_tree_glb encodes: per kind used, the prototype with its edges
// and shadow volume derived, and its instances in the tile frame (glTF y up).
struct TreeInstances {
  TileContent prototype;             // feature id 0 for every vertex; one dummy row
  std::vector<float> translations;   // xyz per instance, tile frame
  std::vector<float> rotations;      // xyzw quaternion per instance
  std::vector<float> scales;         // xyz per instance
  std::vector<uint16_t> rows;        // per instance: its row in the tile's property table
};
struct TreeTileContent {
  std::vector<TreeInstances> kinds;  // kinds with instances, in TreeKind order
  std::vector<Tree> rows;            // the property table: one row per tree (source id, height, building "tree:<kind>")
};
struct BuiltTreeTile {
  TreeTileContent content;
  Vec3 centre;        // tile frame origin in the root frame
  Mat4 frame{};       // tile frame → ECEF
  Box bounds;         // root frame
  Box frame_bounds;   // in the tile frame
};
// The square's trees sorted by source id, each prototype's instances moved
// into the tile frame (the foot exactly, as to_tile_frame moves a vertex).
BuiltTreeTile build_tree_tile(const TreeTile& tile, const std::vector<Tree>& trees, const Frame& frame, const TilerOptions& opt);
// One .glb (gltf_writer.cpp): a Draco mesh per prototype with its outline,
// MERIAN_npr_edges and MERIAN_shadow_volume, drawn by a node with
// EXT_mesh_gpu_instancing (TRANSLATION, ROTATION, SCALE, _FEATURE_ID_0) and
// EXT_instance_features over a property table of class "building" (building = "tree:<kind>").
Result<std::vector<uint8_t>> write_tree_glb(const TreeTileContent& content, const EncodeOptions& opt);

// ---- 12 report (src/pipeline/report.cpp) -----------------------------------

// The counts of one run, for report.json (docs/tile-format.md "report.json").
struct RunCounts {
  std::size_t buildings_in = 0, buildings_out = 0, parts = 0, incomplete = 0, tiles = 0;
  long represented_by_parts = 0, party_wall_buildings = 0;
  std::size_t vertices = 0, triangles = 0, outline_edges = 0, glb_bytes = 0;
  ShadowStats shadow;
  long doors = 0, doors_left_out = 0;  // entrances in the leaves' rows; beyond the INT16 range
  LandmarkStats landmarks;
  // generalization (docs/tile-format.md "Levels"), summed over the inner tiles
  std::size_t generalized_tiles = 0, generalized_solids = 0, generalized_triangles = 0, generalized_glb_bytes = 0;
  long generalized_merged = 0, generalized_outliers = 0, generalized_below_pixel = 0, landmark_tier = 0;
  std::size_t cells = 0, cell_fallback = 0, street_segments = 0;
};
// report.json: input files and origin, options, counts, fallbacks, incomplete
// objects (sorted by id), invalid tags and stage timings.
nlohmann::json make_report(const TilerOptions& opt, const std::vector<std::string>& inputs, const Frame& frame,
                           const RunCounts& counts, const Counters& fallbacks, const std::vector<Incomplete>& incomplete,
                           const Counters& invalid_tags, const nlohmann::json& timings_ms);

// Every option that shapes the tiles (not the output path, threads or the
// shard's index): shards whose records differ cannot be merged.
nlohmann::json options_record(const TilerOptions& opt);
// report.json `shard` of a --shard run: index, count, the grid (web-mercator,
// level), the cells it holds, whether it is empty, and options_record.
nlohmann::json shard_report(const TilerOptions& opt, std::size_t cells, bool empty);

// Canonical JSON text: sorted keys, 2-space indent, trailing newline.
std::string canonical_json(const nlohmann::json& j);

// ---- generalize (src/generalize) -------------------------------------------
// Inner tiles depict every building below them at their level of abstraction
// (docs/tile-format.md "Levels"): cell-based aggregation after Glander &
// Döllner 2009 ("Abstract representations for interactive visualization of
// virtual 3D city models"), landmarks kept apart in an always-drawn tier.

// Landmark rule (config/landmarks.json; src/generalize/landmark_rule.cpp).
struct LandmarkRule {
  struct Match {
    std::string key;
    std::vector<std::string> values;  // empty: any value
  };
  std::vector<Match> any_of;
  double min_height = 1e300;  // m: at least this tall is a landmark too
};
// Parses the rule's JSON text; errors name the offending member.
Result<LandmarkRule> parse_landmark_rule(const std::string& json_text);
// config/landmarks.json as compiled in (the default rule).
const std::string& default_landmark_rule_json();
// Why the building is a landmark ("tag:<key>" or "height"), "" if it is not.
std::string landmark_reason(const Tags& tags, double height, const LandmarkRule& rule);
// building:parts whose centroid lies in a landmark's outline join its tier
// ("part_of_landmark"). Returns how many parts joined.
long mark_landmark_parts(std::vector<Building>& buildings);

// Cells (src/generalize/cells.cpp): the faces of the planar arrangement of
// the street network (CGAL Arrangement_2, exact constructions), each building
// in the face holding its centroid. Buildings in the unbounded face, or in a
// face larger than max_cell_area, get cell -1: they fall back to grid cells
// of their level (cell_key).
struct CellMap {
  std::vector<int32_t> cell_of;  // per building (-1: grid fallback)
  std::size_t cells = 0;         // bounded faces used
  std::size_t segments = 0;      // street segments inserted
  std::size_t huge = 0;          // buildings in faces over max_cell_area
  std::size_t outside = 0;       // buildings in the unbounded face
};
CellMap locate_cells(const std::vector<Line>& lines, const std::vector<Building>& buildings, const CellOptions& opt = {});
// The cell a building belongs to at a level whose fallback grid is `grid` metres:
// its face, or (for -1) the grid square holding its centroid. Distinct keys, distinct cells.
int64_t cell_key(const CellMap& cells, const std::vector<Building>& buildings, uint32_t i, double grid);

// Generalizes `members` (building indices, no landmarks) at `tolerance`
// metres: per cell, outliers out; the footprints' union closed by the
// tolerance, opened by half of it, simplified (Douglas–Peucker) by it,
// parts below a pixel (tolerance²) dropped; extruded at the area-weighted mean height.
GenLevel generalize_level(const std::vector<Building>& buildings, const std::vector<uint32_t>& members,
                          const CellMap& cells, double tolerance, const GeneralizeOptions& opt = {});
// Douglas–Peucker of each polygon by `tolerance` (a polygon whose simplified
// form would not be valid keeps its own).
std::vector<Polygon> simplify_footprint(const std::vector<Polygon>& polys, double tolerance);
// The Hausdorff distance between two polygon sets (sampled along the boundaries
// every `step` metres, so at most step/2 short of the exact value).
double hausdorff_distance(const std::vector<Polygon>& a, const std::vector<Polygon>& b, double step);
// Its one-sided half: the largest distance from a point of `from` to `to`.
double directed_hausdorff(const std::vector<Polygon>& from, const std::vector<Polygon>& to, double step);

}  // namespace merian
