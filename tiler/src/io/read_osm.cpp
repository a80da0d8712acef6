// OSM reader (libosmium). Building objects are ways and type=multipolygon
// relations tagged `building` or `building:part` (value not "no").
// One pass (files sorted nodes → ways → relations, as PBFs are): every node
// location goes into an index that tolerates missing nodes; building ways
// become rings at once; every way's node list is kept (compactly) because a
// relation read later may use it as a member; after the pass, building
// relations assemble their rings from member ways by joining shared end
// nodes. One pass instead of osmium's usual two halves the decoding time;
// the price, node ids of all ways in memory, is small for city extracts.
// Objects that reference nodes or ways missing from the extract (clipped at
// its border) are reported `incomplete` — they never stop the run, and other
// multipolygons (coastline, landuse) are never looked at.
// Lines go to SourceData::lines: ways tagged with a street class of kStreets,
// railway (rail, tram, light_rail, narrow_gauge), waterway (river, canal,
// stream) or natural=coastline are the borders of the cells that
// generalization aggregates (src/generalize/cells.cpp, `cell_border`); the
// other line kinds of config/ground.json (paths, service roads, ...) are
// ground features only: they cut blocks, not bound them. Tunnels are left out.
// Ground areas (config/ground.json "areas": closed ways and multipolygons)
// go to SourceData::areas, those that cannot be assembled to
// ground_incomplete; natural=tree nodes and the nodes of natural=tree_row
// ways to SourceData::trees (a row's node that is a natural=tree node too
// is that one tree; a node shared by two rows, one tree), the kind of the
// areas trees are scattered in (natural=wood, landuse=forest, natural=scrub)
// to SourceArea::kind.
#include <algorithm>
#include <cstring>
#include <fstream>
#include <unordered_map>
#include <unordered_set>

#include <osmium/handler.hpp>
#include <osmium/handler/node_locations_for_ways.hpp>
#include <osmium/index/map/flex_mem.hpp>
#include <osmium/io/any_input.hpp>
#include <osmium/visitor.hpp>
#include <protozero/pbf_reader.hpp>

#include "merian/pipeline.h"

namespace merian {
namespace {

// Tags a later stage reads; anything else stays behind.
constexpr const char* kKeys[] = {"building", "building:part", "name", "height", "min_height",
                                 "building:levels", "building:min_level", "roof:height",
                                 "roof:levels", "roof:shape", "roof:angle", "roof:direction",
                                 "roof:orientation", "roof:colour",
                                 // the landmark rule's keys (config/landmarks.json)
                                 "historic", "tourism", "amenity", "wikidata", "heritage", "man_made",
                                 // trees (src/model/trees.cpp)
                                 "leaf_type"};

// Areas trees are scattered in (src/model/trees.cpp), as "key=value".
constexpr const char* kTreeAreas[][2] = {{"natural", "wood"}, {"landuse", "forest"}, {"natural", "scrub"}};

std::string tree_area_kind(const osmium::TagList& tags) {
  for (const auto& kv : kTreeAreas)
    if (const char* v = tags.get_value_by_key(kv[0]); v && std::strcmp(v, kv[1]) == 0) return std::string(kv[0]) + "=" + kv[1];
  return "";
}
std::string tag_or_empty(const osmium::TagList& tags, const char* key) {
  const char* v = tags.get_value_by_key(key);
  return v ? v : "";
}
// Street classes that bound blocks (Glander & Döllner's cells).
constexpr const char* kStreets[] = {"motorway", "trunk", "primary", "secondary", "tertiary", "unclassified",
                                    "residential", "living_street", "pedestrian", "motorway_link", "trunk_link",
                                    "primary_link", "secondary_link", "tertiary_link"};
constexpr const char* kRailways[] = {"rail", "tram", "light_rail", "narrow_gauge"};
constexpr const char* kWaterways[] = {"river", "canal", "stream"};

template <std::size_t N>
bool one_of(const char* v, const char* const (&set)[N]) {
  if (!v) return false;
  for (const char* s : set)
    if (std::strcmp(v, s) == 0) return true;
  return false;
}

// "highway=residential" etc. if the way is a line of the street network
// (`border`: it bounds cells) or a ground line of config/ground.json, else "".
std::string line_kind(const osmium::TagList& tags, bool& border) {
  border = true;
  const char* tunnel = tags.get_value_by_key("tunnel");
  if (tunnel && std::strcmp(tunnel, "no") != 0) return "";
  const char* area = tags.get_value_by_key("area");
  if (area && std::strcmp(area, "yes") == 0) return "";
  if (const char* v = tags.get_value_by_key("highway"); one_of(v, kStreets)) return std::string("highway=") + v;
  if (const char* v = tags.get_value_by_key("railway"); one_of(v, kRailways)) return std::string("railway=") + v;
  if (const char* v = tags.get_value_by_key("waterway"); one_of(v, kWaterways)) return std::string("waterway=") + v;
  if (const char* v = tags.get_value_by_key("natural"); v && std::strcmp(v, "coastline") == 0) return "natural=coastline";
  border = false;
  for (const char* key : {"highway", "railway", "waterway"})
    if (const char* v = tags.get_value_by_key(key)) {
      std::string kind = std::string(key) + "=" + v;
      if (ground_line_rule(default_ground_rules(), kind)) return kind;
    }
  return "";
}

// The ground class name of an area (config/ground.json "areas"), "" if none.
// highway areas need area=yes (a closed highway way is a loop of street otherwise).
std::string area_class(const osmium::TagList& tags) {
  const char* area = tags.get_value_by_key("area");
  for (const auto& r : default_ground_rules().areas) {
    const char* v = tags.get_value_by_key(r.key.c_str());
    if (!v || r.value != v) continue;
    if (r.key == "highway" && !(area && std::strcmp(area, "yes") == 0)) continue;
    return ground_class_name(r.cls);
  }
  return "";
}

bool is_building(const osmium::TagList& tags, bool& part) {
  const char* b = tags.get_value_by_key("building");
  const char* p = tags.get_value_by_key("building:part");
  part = false;
  if (b && std::strcmp(b, "no") != 0) return true;
  if (p && std::strcmp(p, "no") != 0) return part = true;
  return false;
}

Tags copy_tags(const osmium::TagList& tags) {
  Tags t;
  for (const char* k : kKeys)
    if (const char* v = tags.get_value_by_key(k)) t.items.emplace_back(k, v);
  return t;
}

struct MemberWay {
  std::vector<osmium::object_id_type> nodes;
  LonLatRing coords;
  bool missing_location = false;
};

struct Relation {
  osmium::object_id_type id;
  bool part;
  std::string ground;  // ground class of a ground multipolygon, "" for buildings
  std::string tree_kind;  // tree_area_kind of a ground multipolygon
  Tags tags;
  std::vector<std::pair<osmium::object_id_type, bool>> members;  // way id, inner?
};

using Index = osmium::index::map::FlexMem<osmium::unsigned_object_id_type, osmium::Location>;

class Pass : public osmium::handler::Handler {
 public:
  explicit Pass(SourceData& out) : out_(out) {}
  std::vector<Relation> relations;
  // every way's node ids: way id → [begin, end) in refs
  std::unordered_map<osmium::object_id_type, std::pair<uint32_t, uint32_t>> ways;
  std::vector<osmium::object_id_type> refs;
  // nodes already planted: natural=tree nodes and tree_row nodes (files are
  // sorted nodes first, so a row sees every tree node before it)
  std::unordered_set<osmium::object_id_type> planted;

  // entrance=* nodes (not "no"): the doors of the buildings whose outline holds them
  std::unordered_map<osmium::object_id_type, LonLat> entrances;

  void node(const osmium::Node& n) {
    if (const char* e = n.tags().get_value_by_key("entrance"); e && std::strcmp(e, "no") != 0 && n.location().valid())
      entrances.emplace(n.id(), LonLat{n.location().lon(), n.location().lat()});
    const char* natural = n.tags().get_value_by_key("natural");
    if (!natural || std::strcmp(natural, "tree") != 0 || !n.location().valid()) return;
    planted.insert(n.id());
    const auto& t = n.tags();
    out_.trees.push_back({"node/" + std::to_string(n.id()), {n.location().lon(), n.location().lat()}, tag_or_empty(t, "height"),
                          tag_or_empty(t, "leaf_type"), tag_or_empty(t, "genus"), false});
  }

  void way(const osmium::Way& w) {
    const auto begin = static_cast<uint32_t>(refs.size());
    for (const auto& n : w.nodes()) refs.push_back(n.ref());
    ways.emplace(w.id(), std::make_pair(begin, static_cast<uint32_t>(refs.size())));
    bool part;
    if (!is_building(w.tags(), part)) {
      ground_way(w);
      return;
    }
    const std::string id = "way/" + std::to_string(w.id());
    SourceBuilding b;
    LonLatRing ring;
    ring.reserve(w.nodes().size());
    for (const auto& n : w.nodes()) {
      if (!n.location().valid()) {
        out_.incomplete.push_back({id, "nodes missing from the extract"});
        return;
      }
      ring.push_back({n.location().lon(), n.location().lat()});
    }
    b.source_id = id;
    b.is_part = part;
    b.tags = copy_tags(w.tags());
    // a closed way repeats its first node: each entrance once
    const std::size_t nn = w.nodes().size();
    const std::size_t last = nn > 1 && w.nodes()[0].ref() == w.nodes()[nn - 1].ref() ? nn - 1 : nn;
    for (std::size_t k = 0; k < last; ++k)
      if (auto it = entrances.find(w.nodes()[k].ref()); it != entrances.end()) b.entrances.push_back(it->second);
    // As given: an unclosed way is passed on as is; repair closes it (and says so).
    b.outers.push_back(std::move(ring));
    out_.buildings.push_back(std::move(b));
  }

  // A way that is no building: a line, a ground area or a tree row.
  void ground_way(const osmium::Way& w) {
    const std::string id = "way/" + std::to_string(w.id());
    bool border;
    if (std::string kind = line_kind(w.tags(), border); !kind.empty()) {
      // a street clipped at the extract's border keeps the nodes it has
      const char* width = w.tags().get_value_by_key("width");
      SourceLine line{std::move(kind), {}, id, width ? width : "", border};
      for (const auto& n : w.nodes())
        if (n.location().valid()) line.points.push_back({n.location().lon(), n.location().lat()});
      if (line.points.size() >= 2) out_.lines.push_back(std::move(line));
      return;
    }
    if (std::string cls = area_class(w.tags()); !cls.empty()) {
      SourceArea a{id, std::move(cls), {}, {}, tree_area_kind(w.tags()), tag_or_empty(w.tags(), "leaf_type")};
      LonLatRing ring;
      for (const auto& n : w.nodes()) {
        if (!n.location().valid()) {
          out_.ground_incomplete.push_back({id, "nodes missing from the extract"});
          return;
        }
        ring.push_back({n.location().lon(), n.location().lat()});
      }
      if (w.nodes().size() < 4 || w.nodes().front().ref() != w.nodes().back().ref()) {
        out_.ground_incomplete.push_back({id, "area way is not closed"});
        return;
      }
      a.outers.push_back(std::move(ring));
      out_.areas.push_back(std::move(a));
      return;
    }
    const char* natural = w.tags().get_value_by_key("natural");
    if (natural && std::strcmp(natural, "tree_row") == 0) {
      // every node of a tree row is a tree (the row's id and the node's place in
      // it), once: a node tagged natural=tree itself, or already in another row, is planted
      std::size_t k = 0, missing = 0;
      const auto& t = w.tags();
      for (const auto& n : w.nodes()) {
        ++k;
        if (!n.location().valid()) {
          ++missing;
          continue;
        }
        if (!planted.insert(n.ref()).second) continue;
        out_.trees.push_back({id + "/" + std::to_string(k), {n.location().lon(), n.location().lat()}, tag_or_empty(t, "height"),
                              tag_or_empty(t, "leaf_type"), tag_or_empty(t, "genus"), true});
      }
      if (missing) out_.tree_incomplete.push_back({id, std::to_string(missing) + " of " + std::to_string(k) + " row nodes missing from the extract"});
    }
  }

  void relation(const osmium::Relation& r) {
    const char* type = r.tags().get_value_by_key("type");
    bool part = false;
    if (!type || std::strcmp(type, "multipolygon") != 0) return;
    std::string ground;
    if (!is_building(r.tags(), part) && (ground = area_class(r.tags())).empty()) return;
    Relation rel{r.id(), part, std::move(ground), tree_area_kind(r.tags()), copy_tags(r.tags()), {}};
    for (const auto& m : r.members())
      if (m.type() == osmium::item_type::way) rel.members.emplace_back(m.ref(), std::strcmp(m.role(), "inner") == 0);
    relations.push_back(std::move(rel));
  }

  // A member way with its coordinates, or nodes empty if not in the extract.
  MemberWay member(osmium::object_id_type id, const Index& index) const {
    MemberWay mw;
    auto it = ways.find(id);
    if (it == ways.end()) return mw;
    mw.nodes.assign(refs.begin() + it->second.first, refs.begin() + it->second.second);
    for (auto ref : mw.nodes) {
      const osmium::Location loc = index.get_noexcept(static_cast<osmium::unsigned_object_id_type>(ref));
      if (!loc.valid()) { mw.missing_location = true; continue; }
      mw.coords.push_back({loc.lon(), loc.lat()});
    }
    return mw;
  }

 private:
  SourceData& out_;
};

// Joins member ways into closed rings by their end nodes. Returns false if
// some ways do not close up.
bool assemble_rings(const std::vector<const MemberWay*>& ways, std::vector<LonLatRing>& rings) {
  std::vector<bool> used(ways.size(), false);
  for (std::size_t start = 0; start < ways.size(); ++start) {
    if (used[start] || ways[start]->nodes.empty()) continue;
    used[start] = true;
    std::vector<osmium::object_id_type> nodes = ways[start]->nodes;
    LonLatRing coords = ways[start]->coords;
    while (nodes.front() != nodes.back()) {
      bool grown = false;
      for (std::size_t j = 0; j < ways.size() && !grown; ++j) {
        if (used[j] || ways[j]->nodes.empty()) continue;
        const auto& wn = ways[j]->nodes;
        const auto& wc = ways[j]->coords;
        if (wn.front() == nodes.back()) {
          nodes.insert(nodes.end(), wn.begin() + 1, wn.end());
          coords.insert(coords.end(), wc.begin() + 1, wc.end());
          grown = used[j] = true;
        } else if (wn.back() == nodes.back()) {
          nodes.insert(nodes.end(), wn.rbegin() + 1, wn.rend());
          coords.insert(coords.end(), wc.rbegin() + 1, wc.rend());
          grown = used[j] = true;
        }
      }
      if (!grown) return false;
    }
    rings.push_back(std::move(coords));
  }
  return true;
}

// Where a PBF file ends inside a blob, or "" when it ends on a blob boundary
// (OSM PBF: a 4-byte big-endian BlobHeader size, the BlobHeader holding the
// Blob's datasize, the Blob). libosmium reads a file cut inside a size
// prefix as a clean end; only the framing can tell. A cut exactly at a
// boundary reads as a smaller city (PBF has no footer): the output guard
// (output_guard.h) refuses that. A malformed header is left to libosmium.
std::string pbf_cut_inside_a_blob(const std::string& path) {
  std::ifstream in(path, std::ios::binary | std::ios::ate);
  if (!in) return "";
  const auto size = static_cast<uint64_t>(in.tellg());
  in.seekg(0);
  uint64_t at = 0;
  for (std::size_t blob = 0; at < size; ++blob) {
    const auto cut = [&](const char* part) {
      return "PBF truncated inside the " + std::string(part) + " of blob " + std::to_string(blob) + " (the file ends at byte " +
             std::to_string(size) + ")";
    };
    if (size - at < 4) return cut("size prefix");
    unsigned char be[4];
    in.read(reinterpret_cast<char*>(be), 4);
    const uint32_t hlen = uint32_t(be[0]) << 24 | uint32_t(be[1]) << 16 | uint32_t(be[2]) << 8 | be[3];
    if (hlen > 64 * 1024) return "";  // not a size: libosmium names the error
    if (size - at - 4 < hlen) return cut("header");
    std::string header(hlen, '\0');
    in.read(header.data(), hlen);
    uint64_t datasize = 0;
    try {
      protozero::pbf_reader h{header};
      while (h.next())
        if (h.tag() == 3) datasize = static_cast<uint32_t>(h.get_int32());  // BlobHeader.datasize
        else h.skip();
    } catch (const std::exception&) {
      return "";
    }
    at += 4 + hlen;
    if (size - at < datasize) return cut("data");
    at += datasize;
    in.seekg(static_cast<std::streamoff>(at));
  }
  return "";
}

}  // namespace

Result<SourceData> read_osm(const std::string& path) {
  const bool pbf = path.size() >= 4 && path.compare(path.size() - 4, 4, ".pbf") == 0;
  if (const std::string cut = pbf ? pbf_cut_inside_a_blob(path) : ""; !cut.empty())
    return Result<SourceData>::failure(path + ": " + cut);
  SourceData out;
  out.inputs.push_back(path);
  try {
    Index index;
    osmium::handler::NodeLocationsForWays<Index> locations{index};
    locations.ignore_errors();  // missing nodes leave invalid locations; we check them
    Pass pass{out};
    {
      // metadata (users, versions) is never needed
      osmium::io::Reader reader{path, osmium::osm_entity_bits::nwr, osmium::io::read_meta::no};
      osmium::apply(reader, locations, pass);
      reader.close();
    }
    for (const auto& rel : pass.relations) {
      const std::string id = "relation/" + std::to_string(rel.id);
      std::vector<MemberWay> members;
      members.reserve(rel.members.size());
      for (const auto& m : rel.members) members.push_back(pass.member(m.first, index));
      std::vector<const MemberWay*> outer, inner;
      std::string reason;
      for (std::size_t k = 0; k < members.size(); ++k) {
        const bool is_inner = rel.members[k].second;
        const auto& mw = members[k];
        if (mw.nodes.empty()) reason = "member ways missing from the extract";
        else if (mw.missing_location && reason.empty()) reason = "nodes missing from the extract";
        (is_inner ? inner : outer).push_back(&mw);
      }
      SourceBuilding b;
      if (reason.empty() && (!assemble_rings(outer, b.outers) || !assemble_rings(inner, b.inners)))
        reason = "member ways do not form closed rings";
      if (reason.empty() && b.outers.empty()) reason = "no outer ring";
      if (!reason.empty()) {
        (rel.ground.empty() ? out.incomplete : out.ground_incomplete).push_back({id, reason});
        continue;
      }
      if (!rel.ground.empty()) {
        const std::string* leaf = rel.tags.find("leaf_type");
        out.areas.push_back({id, rel.ground, std::move(b.outers), std::move(b.inners), rel.tree_kind, leaf ? *leaf : ""});
        continue;
      }
      b.source_id = id;
      b.is_part = rel.part;
      b.tags = rel.tags;
      out.buildings.push_back(std::move(b));
    }
  } catch (const std::exception& e) {
    return Result<SourceData>::failure(path + ": " + e.what());
  }
  return Result<SourceData>::success(std::move(out));
}

}  // namespace merian
