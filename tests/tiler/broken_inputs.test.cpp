// The broken-input corpus: every case is run against a previous good output
// and must end with its named exit code and a message naming the file (or
// the output it refuses to replace) and the reason, leave the previous
// output byte for byte, leave no staging dir, and never crash. Text inputs
// are fixtures in tests/data/tiler/broken/ (named by what they break);
// the OSM PBF cases are made here from tests/data/tiler/osm_relations.osm,
// cut at each blob boundary, cut inside each blob and with bits flipped in
// each part of a blob (OSM PBF format: a 4-byte big-endian BlobHeader size,
// the BlobHeader with the Blob's datasize, then the Blob, zlib data here).
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include <osmium/io/pbf_output.hpp>
#include <osmium/io/xml_input.hpp>
#include <protozero/pbf_reader.hpp>

#include "merian/exit_codes.h"
#include "run_helpers.h"

namespace fs = std::filesystem;
using merian::test::data;
using merian::test::leftovers;
using merian::test::tiler;

namespace {

std::string bytes_of(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

void write_bytes(const std::string& path, const std::string& bytes) { std::ofstream(path, std::ios::binary) << bytes; }

// An OSM XML file rewritten as PBF by libosmium (one blob per object kind).
void xml_to_pbf(const std::string& xml, const std::string& pbf) {
  osmium::io::Reader reader{xml};
  osmium::io::Writer writer{pbf, reader.header(), osmium::io::overwrite::allow};
  while (osmium::memory::Buffer buffer = reader.read()) writer(std::move(buffer));
  writer.close();
  reader.close();
}

// One blob of a PBF file: where its size prefix, header and data start.
struct Blob {
  std::size_t at = 0, header = 0, data = 0, end = 0;
  std::size_t type = 0;  // offset of the type string ("OSMHeader" / "OSMData") in the file
};

std::vector<Blob> blobs_of(const std::string& pbf) {
  std::vector<Blob> out;
  for (std::size_t at = 0; at + 4 <= pbf.size();) {
    Blob b;
    b.at = at, b.header = at + 4;
    const auto u = [&](std::size_t i) { return static_cast<uint32_t>(static_cast<uint8_t>(pbf[i])); };
    const uint32_t hlen = u(at) << 24 | u(at + 1) << 16 | u(at + 2) << 8 | u(at + 3);
    protozero::pbf_reader header{pbf.data() + b.header, hlen};
    std::size_t datasize = 0;
    while (header.next()) {
      if (header.tag() == 1) {  // BlobHeader.type
        const auto v = header.get_view();
        b.type = static_cast<std::size_t>(v.data() - pbf.data());
      } else if (header.tag() == 3) {  // BlobHeader.datasize
        datasize = static_cast<std::size_t>(header.get_int32());
      } else {
        header.skip();
      }
    }
    b.data = b.header + hlen, b.end = b.data + datasize;
    out.push_back(b);
    at = b.end;
  }
  return out;
}

struct Case {
  std::string name;    // for the failure message
  std::string input;   // file to tile
  int code;            // expected exit code
  std::vector<std::string> says;  // each must appear in stderr
};

// The PBF cases, written into `dir` from a good PBF (blob by blob).
std::vector<Case> pbf_cases(const std::string& good, const std::string& dir) {
  const std::string pbf = bytes_of(good);
  const std::vector<Blob> blobs = blobs_of(pbf);
  EXPECT_EQ(blobs.size(), 4u);  // header, nodes, ways, relations
  EXPECT_EQ(blobs.back().end, pbf.size());
  std::vector<Case> cases;
  auto add = [&](const std::string& name, const std::string& bytes, int code, std::vector<std::string> says) {
    const std::string path = dir + "/" + name + ".osm.pbf";
    write_bytes(path, bytes);
    says.insert(says.begin(), code == merian::kExitShrink ? "refusing to replace it" : path + ": ");
    cases.push_back({name, path, code, says});
  };
  // a cut at a blob boundary reads as a smaller (or empty) city: the guard refuses it
  add("cut_before_blob_0", "", merian::kExitRead, {"PBF error"});
  for (std::size_t k = 1; k < blobs.size(); ++k)
    add("cut_before_blob_" + std::to_string(k), pbf.substr(0, blobs[k].at), merian::kExitShrink,
        {k < 3 ? "an empty result" : "below 90 % of it"});
  for (std::size_t k = 0; k < blobs.size(); ++k) {
    const Blob& b = blobs[k];
    const std::string n = std::to_string(k);
    // inside the size prefix, inside the header, inside the data
    for (const auto& [part, at] : {std::pair{"size prefix", b.at + 2}, std::pair{"header", (b.header + b.data) / 2},
                                   std::pair{"data", (b.data + b.end) / 2}})
      add("cut_in_" + std::string(part).substr(0, 4) + "_of_blob_" + n, pbf.substr(0, at), merian::kExitRead,
          {"PBF truncated inside the " + std::string(part) + " of blob " + n + " (the file ends at byte " +
           std::to_string(at) + ")"});
    auto flipped = [&](std::size_t at, uint8_t bit) {
      std::string s = pbf;
      s[at] = static_cast<char>(s[at] ^ bit);
      return s;
    };
    // a header size of 16 MiB more: past the end of the file, and over the format's 64 KiB limit
    add("flip_size_of_blob_" + n, flipped(b.at + 1, 0x01), merian::kExitRead, {"PBF error"});
    add("flip_type_of_blob_" + n, flipped(b.type, 0x20), merian::kExitRead, {"blob does not have expected type"});
    // zlib's adler32 catches any flip in the compressed bytes
    add("flip_data_of_blob_" + n, flipped(b.end - 6, 0x04), merian::kExitRead, {"failed to uncompress data"});
  }
  return cases;
}

}  // namespace

TEST(BrokenInputs, RefusedWithTheReasonAndThePreviousOutputKept) {
  const std::string dir = merian::test::fresh_dir("broken");
  fs::create_directories(dir);
  const std::string good = dir + "/osm_relations.osm.pbf";
  xml_to_pbf(data("osm_relations.osm"), good);
  const std::string out = dir + "/out";
  const auto first = tiler(good + " -q -o " + out);
  ASSERT_EQ(first.code, merian::kExitOk) << first.text;
  const auto before = merian::test::files_of(out);
  ASSERT_FALSE(before.empty());

  std::vector<Case> cases = pbf_cases(good, dir);
  const std::string broken = data("broken/");
  const std::vector<Case> files = {
      {"osm xml cut inside a way", broken + "osm_truncated_inside_a_way.osm", merian::kExitRead,
       {"osm_truncated_inside_a_way.osm: XML parsing error at line 57"}},
      {"osm node at lat=nan", broken + "osm_nan_coordinate.osm", merian::kExitRead,
       {"osm_nan_coordinate.osm: wrong format for coordinate: 'nan'"}},
      {"every osm node at lat 95", broken + "osm_latitude_out_of_range.osm", merian::kExitShrink,
       {out + ": refusing to replace it with an empty result (0 buildings with geometry, the previous output has 5; "
              // libosmium keeps no location outside ±90: the nodes read as missing
              "without geometry: relation/201 (nodes missing from the extract), relation/202 (member ways missing "
              "from the extract), way/104 (nodes missing from the extract) and 5 more)"}},
      {"geojson cut inside a feature", broken + "geojson_truncated_in_a_feature.geojson", merian::kExitRead,
       {"geojson_truncated_in_a_feature.geojson: cannot open as a vector data source (At line 78, character 7: Unterminated array)"}},
      {"geojson NaN in every building", broken + "geojson_nan_coordinates.geojson", merian::kExitShrink,
       {out + ": refusing to replace it with an empty result (0 buildings with geometry, the previous output has 5; "
              "without geometry: courtyard (non-finite coordinate (lon nan, lat 60.17) at outer ring 0 point 1)"}},
      {"geojson 1e308 and 1e400 in every building", broken + "geojson_overflowing_coordinates.geojson",
       merian::kExitShrink,
       {out + ": refusing to replace it with an empty result (0 buildings with geometry, the previous output has 5; "
              "without geometry: courtyard (longitude outside ±180 (lon 1e+308"}},
      {"geojson rows that parse, outlines that all fail", broken + "geojson_degenerate_outlines.geojson",
       merian::kExitShrink,
       {out + ": refusing to replace it with an empty result (0 buildings with geometry, the previous output has 5; "
              "without geometry: empty_ring (zero_area_ring,no_footprint)"}},
      {"cityjson cut in half", broken + "cityjson_truncated.city.json", merian::kExitRead,
       {"cityjson_truncated.city.json: not JSON (", "unexpected end of input"}},
      {"cityjson scale 1e308", broken + "cityjson_overflowing_scale.city.json", merian::kExitRead,
       {"cityjson_overflowing_scale.city.json: vertex 0 is not finite after the transform"}},
      {"cityjson vertex index out of range", data("cityjson_bad_index.city.json"), merian::kExitRead,
       {"cityjson_bad_index.city.json: CityObject 'B2': vertex index 41 out of range (36 vertices)"}},
  };
  cases.insert(cases.end(), files.begin(), files.end());

  for (const Case& c : cases) {
    SCOPED_TRACE(c.name);
    const auto r = tiler(c.input + " -q -o " + out);
    EXPECT_LT(r.code, 128) << "crashed: " << r.text;
    EXPECT_EQ(r.code, c.code) << r.text;
    for (const auto& s : c.says) EXPECT_NE(r.text.find(s), std::string::npos) << "no '" << s << "' in: " << r.text;
    EXPECT_EQ(merian::test::files_of(out), before);  // byte for byte
    EXPECT_TRUE(leftovers(out).empty());
  }
}
