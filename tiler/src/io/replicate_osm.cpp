// Scale test data (`merian-tiler replicate`): an N × N city built from one
// real OSM extract. Copy (i, j) is the extract moved i extents east and j
// extents north (plus a gap), with every id shifted by (j·N + i) · stride, so
// copies never share an object. Footprints, streets and tags stay as they are
// — real shapes, real street blocks — which is what cell-based generalization
// and the benchmarks need. Output order is all nodes, then all ways, then all
// relations (as PBFs are), each by copy, so read_osm's one pass works on it.
#include <algorithm>
#include <cmath>

#include <osmium/io/any_input.hpp>
#include <osmium/io/any_output.hpp>
#include <osmium/memory/buffer.hpp>
#include <osmium/osm.hpp>

#include "merian/pipeline.h"

namespace merian {

Result<ReplicateStats> replicate_osm(const std::string& in, const std::string& out, const ReplicateOptions& opt) {
  using R = Result<ReplicateStats>;
  if (opt.n < 1) return R::failure("replicate: N must be at least 1");
  ReplicateStats st;
  try {
    osmium::memory::Buffer src = osmium::io::read_file(in, osmium::osm_entity_bits::nwr);
    double lon0 = 1e300, lat0 = 1e300, lon1 = -1e300, lat1 = -1e300;
    osmium::object_id_type max_id = 0;
    for (const auto& obj : src.select<osmium::OSMObject>()) {
      max_id = std::max(max_id, std::abs(obj.id()));
      if (obj.type() != osmium::item_type::node) continue;
      const auto& loc = static_cast<const osmium::Node&>(obj).location();
      if (!loc.valid()) continue;
      lon0 = std::min(lon0, loc.lon()), lon1 = std::max(lon1, loc.lon());
      lat0 = std::min(lat0, loc.lat()), lat1 = std::max(lat1, loc.lat());
    }
    if (lon0 > lon1) return R::failure(in + ": no node with a location to replicate");
    // ids: a power of ten above every id, so copy k's ids read as k followed by the original
    osmium::object_id_type stride = 10;
    while (stride <= max_id) stride *= 10;
    const double kmax = static_cast<double>(opt.n) * opt.n;
    if (static_cast<double>(stride) * kmax > 9.0e18) return R::failure("replicate: N too large for 64-bit ids");
    const double dlon = (lon1 - lon0) * (1 + opt.gap), dlat = (lat1 - lat0) * (1 + opt.gap);
    if (lat0 + dlat * (opt.n - 1) + (lat1 - lat0) > 85) return R::failure("replicate: copies would pass 85° latitude");
    st.extent_lon = dlon * opt.n, st.extent_lat = dlat * opt.n;

    osmium::io::Header header;
    header.set("generator", "merian-tiler replicate");
    osmium::io::Writer writer{out, header, osmium::io::overwrite::allow};
    for (const auto type : {osmium::item_type::node, osmium::item_type::way, osmium::item_type::relation}) {
      for (int j = 0; j < opt.n; ++j)
        for (int i = 0; i < opt.n; ++i) {
          const osmium::object_id_type shift = static_cast<osmium::object_id_type>(j * opt.n + i) * stride;
          auto moved = [&](osmium::object_id_type id) { return id < 0 ? id - shift : id + shift; };
          osmium::memory::Buffer buf{src.committed(), osmium::memory::Buffer::auto_grow::yes};
          for (const auto& obj : src.select<osmium::OSMObject>()) {
            if (obj.type() != type) continue;
            buf.add_item(obj);
            buf.commit();
          }
          for (auto& obj : buf.select<osmium::OSMObject>()) {
            obj.set_id(moved(obj.id()));
            if (type == osmium::item_type::node) {
              auto& node = static_cast<osmium::Node&>(obj);
              if (node.location().valid())
                node.set_location(osmium::Location{node.location().lon() + i * dlon, node.location().lat() + j * dlat});
              ++st.nodes;
            } else if (type == osmium::item_type::way) {
              for (auto& nr : static_cast<osmium::Way&>(obj).nodes()) nr.set_ref(moved(nr.ref()));
              ++st.ways;
            } else {
              for (auto& m : static_cast<osmium::Relation&>(obj).members()) m.set_ref(moved(m.ref()));
              ++st.relations;
            }
          }
          writer(std::move(buf));
        }
    }
    writer.close();
  } catch (const std::exception& e) {
    return R::failure(in + " → " + out + ": " + e.what());
  }
  return R::success(st);
}

}  // namespace merian
