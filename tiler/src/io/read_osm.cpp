// OSM reader (libosmium). Building objects are ways and type=multipolygon
// relations tagged `building` or `building:part` (value not "no").
// Pass 1 reads the building relations and notes their member ways; pass 2
// stores every node location (an index that ignores missing nodes) and turns
// building ways, and the member ways' node lists, into rings. Rings of a
// relation are assembled from member ways by joining shared end nodes.
// Objects that reference nodes or ways missing from the extract (clipped at
// its border) are reported `incomplete` — they never stop the run, and other
// multipolygons (coastline, landuse) are never looked at.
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
                                 "roof:levels", "roof:shape"};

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

class RelationPass : public osmium::handler::Handler {
 public:
  std::vector<Relation> relations;
  std::unordered_map<osmium::object_id_type, MemberWay> member_ways;

  void relation(const osmium::Relation& r) {
    const char* type = r.tags().get_value_by_key("type");
    bool part;
    if (!type || std::strcmp(type, "multipolygon") != 0 || !is_building(r.tags(), part)) return;
    Relation rel{r.id(), part, copy_tags(r.tags()), {}};
    for (const auto& m : r.members()) {
      if (m.type() != osmium::item_type::way) continue;
      rel.members.emplace_back(m.ref(), std::strcmp(m.role(), "inner") == 0);
      member_ways.emplace(m.ref(), MemberWay{});
    }
    relations.push_back(std::move(rel));
  }
};

class WayPass : public osmium::handler::Handler {
 public:
  WayPass(SourceData& out, std::unordered_map<osmium::object_id_type, MemberWay>& members)
      : out_(out), members_(members) {}

  void way(const osmium::Way& w) {
    auto mit = members_.find(w.id());
    bool part;
    const bool building = is_building(w.tags(), part);
    if (!building && mit == members_.end()) return;
    LonLatRing ring;
    ring.reserve(w.nodes().size());
    bool missing = false;
    for (const auto& n : w.nodes()) {
      if (!n.location().valid()) { missing = true; continue; }
      ring.push_back({n.location().lon(), n.location().lat()});
    }
    if (mit != members_.end()) {
      auto& mw = mit->second;
      mw.missing_location = missing;
      mw.coords = ring;
      for (const auto& n : w.nodes()) mw.nodes.push_back(n.ref());
    }
    if (!building) return;
    const std::string id = "way/" + std::to_string(w.id());
    if (missing) {
      out_.incomplete.push_back({id, "nodes missing from the extract"});
      return;
    }
    SourceBuilding b;
    b.source_id = id;
    b.is_part = part;
    b.tags = copy_tags(w.tags());
    // As given: an unclosed way is passed on as is; repair closes it (and says so).
    b.outers.push_back(std::move(ring));
    out_.buildings.push_back(std::move(b));
  }

 private:
  SourceData& out_;
  std::unordered_map<osmium::object_id_type, MemberWay>& members_;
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
    RelationPass rp;
    {
      osmium::io::Reader reader{path, osmium::osm_entity_bits::relation, osmium::io::read_meta::no};
      osmium::apply(reader, rp);  // (metadata — users, versions — is never needed)
      reader.close();
    }
    using Index = osmium::index::map::FlexMem<osmium::unsigned_object_id_type, osmium::Location>;
    Index index;
    osmium::handler::NodeLocationsForWays<Index> locations{index};
    locations.ignore_errors();  // missing nodes leave invalid locations; we check them
    WayPass wp{out, rp.member_ways};
    {
      osmium::io::Reader reader{path, osmium::osm_entity_bits::node | osmium::osm_entity_bits::way,
                                osmium::io::read_meta::no};
      osmium::apply(reader, locations, wp);
      reader.close();
    }
    for (const auto& rel : rp.relations) {
      const std::string id = "relation/" + std::to_string(rel.id);
      std::vector<const MemberWay*> outer, inner;
      std::string reason;
      for (const auto& [wid, is_inner] : rel.members) {
        const auto& mw = rp.member_ways.at(wid);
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
