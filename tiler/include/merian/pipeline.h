// The tiler's stages, one free function each (after gltfpack's gltfpack.h), in
// the order a run (tiler.h run_tiler) chains them:
//
//   read → frame → repair → heights      per source object (build_building)
//   → parts → landmarks → party walls     over all buildings
//   → partition                           quadtree of leaves
//   → build_tile                          per leaf: model (roofs / prisms / landmarks),
//                                         edges, edge records, shadow volumes
//   → encode (write_glb) → tileset → report
//
// Each takes plain data (model.h) and returns plain data; failures of a stage
// are values (result.h), bad input data is counted, never thrown. No stage
// mutates the output of an earlier one except where it says so (the model
// stages refine the building list in place, in order).
#pragma once
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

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
  int speed = 5;                  // Draco encoder speed 0 (best) .. 10
};
// The whole run's options (the CLI's option table fills them, tiler.h runs them).
struct TilerOptions {
  std::vector<std::string> inputs;
  std::vector<std::string> landmarks;  // --landmarks CityJSON files (src/model/landmarks.cpp)
  std::string output;  // directory; replaced atomically at the end
  RepairOptions repair;
  HeightOptions heights;
  RoofOptions roofs;
  EdgeOptions edges;
  ShadowOptions shadows;
  PartitionOptions partition;
  EncodeOptions encode;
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
// CityJSON 1.1/2.0 (src/io/read_cityjson.cpp, merian/cityjson.h): every
// Building and BuildingPart with a footprint; roofType and eaves/ridge
// heights become roof:shape, height, roof:height tags.
Result<SourceData> read_cityjson(const std::string& path);
// Picks the reader by file name and content (.pbf/.osm → OSM, .city.json or
// JSON with "type": "CityJSON" → CityJSON, anything else → OGR).
Result<SourceData> read_input(const std::string& path);

// ---- 2 frame (src/geo) -----------------------------------------------------

// Root frame at the centre of the lon/lat bounding box, height 0.
Frame make_frame(const SourceData& data);
// WGS84 → ECEF → ENU of the frame (GeographicLib LocalCartesian), x y only.
void to_enu(const Frame& frame, const LonLatRing& in, Ring& out);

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
EdgeRecords derive_edge_records(const TileContent& c, double smooth_min_degrees = 1.0);

// 9d shadow volumes (src/derive/shadow_volumes.cpp): derive_shadow_volumes in
// merian/shadow_volume.h.

// What one leaf becomes; the tree itself is not touched (the run copies
// bounds, centre and max_height into it for the tileset stage).
struct TileStats {
  double model_ms = 0, derive_ms = 0;
  std::size_t vertices = 0, triangles = 0, edges = 0;
  ShadowStats shadow;
};
struct BuiltTile {
  TileContent content;  // ready for write_glb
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


// ---- 12 report (src/pipeline/report.cpp) -----------------------------------

// The counts of one run, for report.json (docs/tile-format.md "report.json").
struct RunCounts {
  std::size_t buildings_in = 0, buildings_out = 0, parts = 0, incomplete = 0, tiles = 0;
  long represented_by_parts = 0, party_wall_buildings = 0;
  std::size_t vertices = 0, triangles = 0, outline_edges = 0, glb_bytes = 0;
  ShadowStats shadow;
  LandmarkStats landmarks;
};
// report.json: input files and origin, options, counts, fallbacks, incomplete
// objects (sorted by id), invalid tags and stage timings.
nlohmann::json make_report(const TilerOptions& opt, const std::vector<std::string>& inputs, const Frame& frame,
                           const RunCounts& counts, const Counters& fallbacks, const std::vector<Incomplete>& incomplete,
                           const Counters& invalid_tags, const nlohmann::json& timings_ms);

// Canonical JSON text: sorted keys, 2-space indent, trailing newline.
std::string canonical_json(const nlohmann::json& j);

}  // namespace merian
