// Rules from the glTF EXT_structural_metadata extension and the 3D Metadata
// Specification ("Binary Table Format"), as the 3d-tiles-validator applies them:
// - a property table has a `class` of the schema and `count` >= 1 rows; every
//   `required` class property is present, no property outside the class is;
// - `noData` and `default` only on properties that are not required, of the
//   property's type;
// - `values`: a buffer view whose byteOffset is a multiple of the component size
//   and whose byteLength is exact: count × components × size (fixed-length), the
//   last string offset (STRING), ceil(n / 8) (BOOLEAN);
// - `stringOffsets` / `arrayOffsets`: (n + 1) offsets of the offset type
//   (UINT8..UINT64, default UINT32), exact byteLength, aligned, ascending, from 0;
//   array offsets count elements (a VEC2 is one), the last one the values' elements;
//   merian's own rule on top: the smallest offset type that holds the last offset;
// - strings are UTF-8; buffer views lie inside the GLB's BIN chunk, byteLength >= 1.
#include "metadata_conformance.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <map>

#include <nlohmann/json.hpp>

namespace merian::test {
namespace {

using json = nlohmann::json;

struct Bin {
  const uint8_t* data = nullptr;
  std::size_t size = 0;
};

struct Span {
  const uint8_t* data = nullptr;
  std::size_t offset = 0, length = 0;
};

const std::map<std::string, std::size_t> kComponentSize = {
    {"INT8", 1}, {"UINT8", 1}, {"INT16", 2}, {"UINT16", 2}, {"INT32", 4}, {"UINT32", 4},
    {"INT64", 8}, {"UINT64", 8}, {"FLOAT32", 4}, {"FLOAT64", 8}};
const std::map<std::string, std::size_t> kTypeComponents = {
    {"SCALAR", 1}, {"VEC2", 2}, {"VEC3", 3}, {"VEC4", 4}, {"MAT2", 4}, {"MAT3", 9}, {"MAT4", 16}};

uint64_t read_uint(const uint8_t* p, std::size_t size) {
  uint64_t v = 0;
  std::memcpy(&v, p, size);  // little-endian host, as everywhere merian runs
  return v;
}

bool valid_utf8(const uint8_t* s, std::size_t n) {
  for (std::size_t i = 0; i < n;) {
    const uint8_t c = s[i];
    const std::size_t len = c < 0x80 ? 1 : (c >> 5) == 6 ? 2 : (c >> 4) == 14 ? 3 : (c >> 3) == 30 ? 4 : 0;
    if (!len || i + len > n) return false;
    for (std::size_t k = 1; k < len; ++k)
      if ((s[i + k] >> 6) != 2) return false;
    i += len;
  }
  return true;
}

bool component_fits(const json& v, const json& def);

// Whether a JSON noData/default value has the shape and range of the property: an
// array property's an array (of `count` elements if fixed; a variable-length array's
// may be empty), a VECn/MATn element an array of its components.
bool value_fits(const json& v, const json& def) {
  const std::string type = def.value("type", "");
  auto element_fits = [&](const json& e) {
    const std::size_t comps = kTypeComponents.count(type) ? kTypeComponents.at(type) : 1;
    if (comps == 1) return component_fits(e, def);
    if (!e.is_array() || e.size() != comps) return false;
    return std::all_of(e.begin(), e.end(), [&](const json& c) { return component_fits(c, def); });
  };
  if (def.value("array", false)) {
    if (!v.is_array() || (def.contains("count") && v.size() != def["count"].get<std::size_t>())) return false;
    return std::all_of(v.begin(), v.end(), element_fits);
  }
  return element_fits(v);
}

bool component_fits(const json& v, const json& def) {
  const std::string type = def.value("type", "");
  if (type == "STRING") return v.is_string();
  if (type == "BOOLEAN") return v.is_boolean();
  if (type == "ENUM") return v.is_string();
  if (!v.is_number()) return false;
  const std::string ct = def.value("componentType", "");
  if (ct == "FLOAT32" || ct == "FLOAT64") return true;
  if (!v.is_number_integer()) return false;
  const std::size_t size = kComponentSize.count(ct) ? kComponentSize.at(ct) : 0;
  if (!size || size == 8) return size == 8;
  const double x = v.get<double>();
  const double bits = 8.0 * static_cast<double>(size);
  return ct[0] == 'U' ? x >= 0 && x < std::pow(2.0, bits) : x >= -std::pow(2.0, bits - 1) && x < std::pow(2.0, bits - 1);
}

class Checker {
 public:
  Checker(const json& gltf, Bin bin) : gltf_(gltf), bin_(bin) {}
  std::vector<std::string> errors;

  // The bytes of buffer view `index`, aligned to `align`; false (error noted) otherwise.
  bool view(const json& index, std::size_t align, const std::string& what, Span& out) {
    if (!index.is_number_integer()) return fail(what + ": buffer view index missing");
    const auto& views = gltf_.value("bufferViews", json::array());
    const long i = index.get<long>();
    if (i < 0 || i >= static_cast<long>(views.size())) return fail(what + ": buffer view " + std::to_string(i) + " does not exist");
    const json& v = views[i];
    if (v.value("buffer", -1) != 0) return fail(what + ": buffer view " + std::to_string(i) + " is not in the GLB's BIN buffer");
    out.offset = v.value("byteOffset", 0ul);
    out.length = v.value("byteLength", 0ul);
    if (out.length < 1) return fail(what + ": buffer view " + std::to_string(i) + " has byteLength 0 (glTF requires >= 1)");
    if (out.offset + out.length > bin_.size)
      return fail(what + ": buffer view " + std::to_string(i) + " [" + std::to_string(out.offset) + ", +" +
                  std::to_string(out.length) + ") runs past the " + std::to_string(bin_.size) + "-byte BIN chunk");
    if (out.offset % align)
      return fail(what + ": buffer view " + std::to_string(i) + " byteOffset " + std::to_string(out.offset) +
                  " is not a multiple of its component size " + std::to_string(align));
    if (out.offset % 8)
      return fail(what + ": buffer view " + std::to_string(i) + " byteOffset " + std::to_string(out.offset) +
                  " is not 8-byte aligned (merian aligns every property view to 8)");
    out.data = bin_.data + out.offset;
    return true;
  }

  // n + 1 ascending offsets from 0 of the given type, in a view of exact length.
  bool offsets(const json& prop, const char* view_key, const char* type_key, std::size_t n,
               const std::string& what, std::vector<uint64_t>& out) {
    const std::string type = prop.value(type_key, "UINT32");
    if (type != "UINT8" && type != "UINT16" && type != "UINT32" && type != "UINT64")
      return fail(what + ": " + type_key + " " + type + " is not UINT8, UINT16, UINT32 or UINT64");
    const std::size_t size = kComponentSize.at(type);
    Span s;
    if (!view(prop.contains(view_key) ? prop[view_key] : json(), size, what + " " + view_key, s)) return false;
    if (s.length != (n + 1) * size)
      return fail(what + " " + view_key + ": byteLength " + std::to_string(s.length) + ", expected (" + std::to_string(n) +
                  " + 1) × " + std::to_string(size) + " = " + std::to_string((n + 1) * size));
    out.resize(n + 1);
    for (std::size_t i = 0; i <= n; ++i) {
      out[i] = read_uint(s.data + i * size, size);
      if (i == 0 && out[0] != 0) return fail(what + " " + view_key + ": first offset " + std::to_string(out[0]) + ", expected 0");
      if (i > 0 && out[i] < out[i - 1])
        return fail(what + " " + view_key + ": offsets decrease at " + std::to_string(i) + " (" + std::to_string(out[i - 1]) +
                    " → " + std::to_string(out[i]) + ")");
    }
    // merian writes the smallest offset type that holds the last offset
    // (docs/tile-format.md): a wider one costs bytes on every row
    const std::size_t smallest = out[n] <= 0xFF ? 1 : out[n] <= 0xFFFF ? 2 : out[n] <= 0xFFFFFFFFull ? 4 : 8;
    if (size != smallest)
      return fail(what + " " + view_key + ": " + type_key + " " + type + " but the last offset " + std::to_string(out[n]) +
                  " fits in " + std::to_string(smallest) + " byte(s) (merian writes the smallest type)");
    return true;
  }

  void property(const json& def, const json& prop, std::size_t count, const json& schema, const std::string& what) {
    const std::string type = def.value("type", "");
    // Elements per row: fixed arrays hold `count`, variable arrays come from arrayOffsets.
    std::size_t elements = count;
    const bool array = def.value("array", false);
    if (array && def.contains("count")) {
      elements = count * def["count"].get<std::size_t>();
    } else if (array) {
      std::vector<uint64_t> a;
      if (!offsets(prop, "arrayOffsets", "arrayOffsetType", count, what, a)) return;
      elements = a.back();
    }
    if (type == "STRING") {
      std::vector<uint64_t> o;
      if (!offsets(prop, "stringOffsets", "stringOffsetType", elements, what, o)) return;
      Span v;
      if (!view(prop.contains("values") ? prop["values"] : json(), 1, what + " values", v)) return;
      if (v.length != o.back())
        fail(what + " values: byteLength " + std::to_string(v.length) + " but the last string offset is " + std::to_string(o.back()) +
             " (the lengths must agree exactly)");
      else if (!valid_utf8(v.data, v.length))
        fail(what + " values: not UTF-8");
      return;
    }
    std::size_t size = 0, comps = 1;
    if (type == "BOOLEAN") {
      size = 1;
    } else if (type == "ENUM") {
      const json& en = schema.value("enums", json::object()).value(def.value("enumType", ""), json());
      if (en.is_null()) {
        fail(what + ": enumType " + def.value("enumType", "") + " is not in the schema");
        return;
      }
      size = kComponentSize.count(en.value("valueType", "UINT16")) ? kComponentSize.at(en.value("valueType", "UINT16")) : 0;
    } else if (kTypeComponents.count(type)) {
      comps = kTypeComponents.at(type);
      size = kComponentSize.count(def.value("componentType", "")) ? kComponentSize.at(def.value("componentType", "")) : 0;
    }
    if (!size) {
      fail(what + ": type " + type + " / componentType " + def.value("componentType", "") + " is not a metadata type");
      return;
    }
    Span v;
    if (!view(prop.contains("values") ? prop["values"] : json(), size, what + " values", v)) return;
    const std::size_t expected = type == "BOOLEAN" ? (elements + 7) / 8 : elements * comps * size;
    if (v.length != expected)
      fail(what + " values: byteLength " + std::to_string(v.length) + ", expected " + std::to_string(expected) + " for " +
           std::to_string(elements) + " values");
  }

  void table(const json& t, std::size_t ti, const json& schema) {
    const std::string what = "propertyTables[" + std::to_string(ti) + "]";
    const std::string cls = t.value("class", "");
    const json& classes = schema.value("classes", json::object());
    if (!classes.contains(cls)) {
      fail(what + ": class '" + cls + "' is not in the schema");
      return;
    }
    if (!t.contains("count") || !t["count"].is_number_unsigned() || t["count"].get<std::size_t>() < 1) {
      fail(what + ": count must be an integer >= 1");
      return;
    }
    const std::size_t count = t["count"];
    const json& defs = classes[cls].value("properties", json::object());
    const json& props = t.value("properties", json::object());
    for (const auto& [name, def] : defs.items()) {
      const std::string pwhat = what + " property '" + name + "'";
      const bool required = def.value("required", false);
      if (required && (def.contains("noData") || def.contains("default")))
        fail(pwhat + ": a required property may have neither noData nor default");
      if (!required && (!def.contains("noData") || !def.contains("default")))
        fail(pwhat + ": optional, so it needs both a noData and a default (merian: every client then reads a missing value alike)");
      for (const char* key : {"noData", "default"})
        if (def.contains(key) && !value_fits(def[key], def)) fail(pwhat + ": " + key + " " + def[key].dump() + " does not fit the property's type");
      if (!props.contains(name)) {
        if (required) fail(pwhat + ": required but not in the table");
        continue;
      }
      property(def, props[name], count, schema, pwhat);
    }
    for (const auto& [name, prop] : props.items())
      if (!defs.contains(name)) fail(what + " property '" + name + "': not defined in class '" + cls + "'");
  }

  // EXT_mesh_features sets that name a property table: it exists and has a row per feature.
  void feature_ids(const json& tables) {
    const auto& meshes = gltf_.value("meshes", json::array());
    for (std::size_t mi = 0; mi < meshes.size(); ++mi)
      for (const json& prim : meshes[mi].value("primitives", json::array())) {
        const json& sets = prim.value("extensions", json::object()).value("EXT_mesh_features", json::object()).value("featureIds", json::array());
        for (const json& set : sets) {
          if (!set.contains("propertyTable")) continue;
          const long t = set["propertyTable"].get<long>();
          if (t < 0 || t >= static_cast<long>(tables.size()))
            fail("mesh " + std::to_string(mi) + " EXT_mesh_features: propertyTable " + std::to_string(t) + " does not exist");
          else if (set.value("featureCount", 0ul) > tables[t].value("count", 0ul))
            fail("mesh " + std::to_string(mi) + " EXT_mesh_features: featureCount " + std::to_string(set.value("featureCount", 0ul)) +
                 " exceeds the table's " + std::to_string(tables[t].value("count", 0ul)) + " rows");
        }
      }
  }

  void run() {
    const json& ext = gltf_.value("extensions", json::object()).value("EXT_structural_metadata", json());
    if (ext.is_null()) return;
    if (!ext.contains("schema")) {
      fail("EXT_structural_metadata: no inline schema");
      return;
    }
    const auto& buffers = gltf_.value("buffers", json::array());
    if (buffers.empty() || buffers[0].contains("uri") || buffers[0].value("byteLength", 0ul) > bin_.size)
      fail("buffers[0] is not the GLB's BIN chunk (or is longer than it)");
    const json& tables = ext.value("propertyTables", json::array());
    for (std::size_t i = 0; i < tables.size(); ++i) table(tables[i], i, ext["schema"]);
    feature_ids(tables);
  }

 private:
  bool fail(const std::string& message) {
    errors.push_back(message);
    return false;
  }
  const json& gltf_;
  Bin bin_;
};

}  // namespace

std::vector<std::string> check_structural_metadata(const std::vector<uint8_t>& glb) {
  auto u32 = [&](std::size_t at) { return static_cast<uint32_t>(read_uint(glb.data() + at, 4)); };
  if (glb.size() < 20 || u32(0) != 0x46546C67 || u32(16) != 0x4E4F534A) return {"not a glb"};
  const std::size_t json_len = u32(12);
  if (20 + json_len > glb.size()) return {"glb JSON chunk runs past the end"};
  const json gltf = json::parse(glb.begin() + 20, glb.begin() + 20 + static_cast<long>(json_len), nullptr, false);
  if (gltf.is_discarded()) return {"glb JSON chunk does not parse"};
  Bin bin;
  const std::size_t bin_at = 20 + json_len;
  if (bin_at + 8 <= glb.size() && u32(bin_at + 4) == 0x004E4942) {
    bin.size = u32(bin_at);
    bin.data = glb.data() + bin_at + 8;
    if (bin_at + 8 + bin.size > glb.size()) return {"glb BIN chunk runs past the end"};
  }
  Checker c(gltf, bin);
  c.run();
  return c.errors;
}

}  // namespace merian::test
