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
// The street network goes to SourceData::lines: ways tagged with a street
// class of kStreets, railway (rail, tram, light_rail, narrow_gauge),
// waterway (river, canal, stream) or natural=coastline — the borders of the
// cells that generalization aggregates (src/generalize/cells.cpp). Paths,
// service roads and tunnels are left out: they cut blocks, not bound them.
#include <algorithm>
#include <cstring>
#include <unordered_map>
#include <unordered_set>

#include <osmium/handler.hpp>
#include <osmium/handler/node_locations_for_ways.hpp>
#include <osmium/index/map/flex_mem.hpp>
#include <osmium/io/any_input.hpp>
#include <osmium/visitor.hpp>

#include "merian/pipeline.h"

namespace merian {
namespace {

// Tags a later stage reads; anything else stays behind.
constexpr const char* kKeys[] = {"building", "building:part", "name", "height", "min_height",
                                 "building:levels", "building:min_level", "roof:height",
                                 "roof:levels", "roof:shape", "roof:angle", "roof:direction",
                                 "roof:orientation", "roof:colour",
                                 // the landmark rule's keys (config/landmarks.json)
                                 "historic", "tourism", "amenity", "wikidata", "heritage", "man_made"};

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

// "highway=residential" etc. if the way is part of the street network, else "".
std::string line_kind(const osmium::TagList& tags) {
  const char* tunnel = tags.get_value_by_key("tunnel");
  if (tunnel && std::strcmp(tunnel, "no") != 0) return "";
  const char* area = tags.get_value_by_key("area");
  if (area && std::strcmp(area, "yes") == 0) return "";
  if (const char* v = tags.get_value_by_key("highway"); one_of(v, kStreets)) return std::string("highway=") + v;
  if (const char* v = tags.get_value_by_key("railway"); one_of(v, kRailways)) return std::string("railway=") + v;
  if (const char* v = tags.get_value_by_key("waterway"); one_of(v, kWaterways)) return std::string("waterway=") + v;
  if (const char* v = tags.get_value_by_key("natural"); v && std::strcmp(v, "coastline") == 0) return "natural=coastline";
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

  void way(const osmium::Way& w) {
    const auto begin = static_cast<uint32_t>(refs.size());
    for (const auto& n : w.nodes()) refs.push_back(n.ref());
    ways.emplace(w.id(), std::make_pair(begin, static_cast<uint32_t>(refs.size())));
    bool part;
    if (!is_building(w.tags(), part)) {
      if (std::string kind = line_kind(w.tags()); !kind.empty()) {
        // a street clipped at the extract's border keeps the nodes it has
        SourceLine line{std::move(kind), {}};
        for (const auto& n : w.nodes())
          if (n.location().valid()) line.points.push_back({n.location().lon(), n.location().lat()});
        if (line.points.size() >= 2) out_.lines.push_back(std::move(line));
      }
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
    // As given: an unclosed way is passed on as is; repair closes it (and says so).
    b.outers.push_back(std::move(ring));
    out_.buildings.push_back(std::move(b));
  }

  void relation(const osmium::Relation& r) {
    const char* type = r.tags().get_value_by_key("type");
    bool part;
    if (!type || std::strcmp(type, "multipolygon") != 0 || !is_building(r.tags(), part)) return;
    Relation rel{r.id(), part, copy_tags(r.tags()), {}};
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

}  // namespace

Result<SourceData> read_osm(const std::string& path) {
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
        out.incomplete.push_back({id, reason});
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
