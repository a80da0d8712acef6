#include "pass_graph.h"

#include "pass_schema.h"

#include <fstream>

// Static: the tinygltf TU of merian_tiles_io may carry its own stb_image.
#define STB_IMAGE_STATIC
#define STB_IMAGE_IMPLEMENTATION
#define STBI_ONLY_PNG
#if defined(__GNUC__)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wsign-conversion"
#pragma GCC diagnostic ignored "-Wconversion"
#pragma GCC diagnostic ignored "-Wunused-function"
#pragma GCC diagnostic ignored "-Wdouble-promotion"
#pragma GCC diagnostic ignored "-Wcast-qual"
#pragma GCC diagnostic ignored "-Wold-style-cast"
#pragma GCC diagnostic ignored "-Wshadow"
#pragma GCC diagnostic ignored "-Wuseless-cast"
#endif
#include <stb_image.h>
#if defined(__GNUC__)
#pragma GCC diagnostic pop
#endif
#include <set>
#include <sstream>

namespace merian::render {
namespace {

using nlohmann::json;

bool read_text(const std::string& path, std::string& out) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return false;
  std::ostringstream ss;
  ss << in.rdbuf();
  out = ss.str();
  return true;
}

// The include rule of shaders/README.md "Includes": a line `#include "NAME.glsl"`
// (a plain file of the shader folder) is replaced by that file's text; snippets
// include nothing themselves. Returns "" or the reason, naming the line.
std::string expand_includes(const std::string& shader_dir, const std::string& name, std::string& text) {
  static const std::string kDirective = "#include \"";
  std::string out;
  std::istringstream lines(text);
  std::string line;
  for (int n = 1; std::getline(lines, line); ++n) {
    if (line.rfind(kDirective, 0) != 0) {
      out += line + "\n";
      continue;
    }
    const std::string where = name + ":" + std::to_string(n) + ": ";
    const std::size_t end = line.find('"', kDirective.size());
    const std::string file = end == std::string::npos ? "" : line.substr(kDirective.size(), end - kDirective.size());
    const bool plain = file.size() > 5 && file.compare(file.size() - 5, 5, ".glsl") == 0 &&
                       file.find_first_of("/\\") == std::string::npos && file[0] != '.';
    if (!plain || line.find_first_not_of(" \t\r", end + 1) != std::string::npos)
      return where + "#include takes one plain .glsl file name in quotes";
    std::string snippet;
    if (!read_text(shader_dir + "/" + file, snippet)) return where + "cannot read " + shader_dir + "/" + file;
    if (snippet.find("\n" + kDirective) != std::string::npos || snippet.rfind(kDirective, 0) == 0)
      return where + file + " includes another file (snippets include nothing)";
    out += snippet;
    if (!snippet.empty() && snippet.back() != '\n') out += "\n";
  }
  text = std::move(out);
  return "";
}

}  // namespace

double scene_scale(double radius, double reference) {
  return reference > 0 && radius > reference ? radius / reference : 1.0;
}

const json* style_lookup(const json& style, const std::string& path) {
  const json* cur = &style;
  size_t start = 0;
  while (start <= path.size()) {
    size_t dot = path.find('.', start);
    std::string key = path.substr(start, dot == std::string::npos ? std::string::npos : dot - start);
    if (!cur->is_object() || !cur->contains(key)) return nullptr;
    cur = &(*cur)[key];
    if (dot == std::string::npos) break;
    start = dot + 1;
  }
  return cur;
}

Result<PassGraph> parse_pass_graph(const json& doc, const std::string& shader_dir) {
  using R = Result<PassGraph>;
  // The shape (keys, types, enums, required fields) is passes.schema.json's; what
  // follows reads a conforming document and checks what a schema cannot say: that
  // named targets exist and that shaders and textures load.
  std::string schema_text;
  const std::string schema_path = shader_dir + "/passes.schema.json";
  if (!read_text(schema_path, schema_text)) return R::failure(schema_path + ": cannot read");
  const json schema = json::parse(schema_text, nullptr, false);
  if (schema.is_discarded()) return R::failure(schema_path + ": not valid JSON");
  if (auto failure = schema_failure(schema, doc)) return R::failure("passes.json: " + *failure);

  PassGraph g;
  g.reference_radius = doc.contains("scene_scale") ? doc["scene_scale"]["reference_radius"].get<double>() : 0;
  std::set<std::string> names;
  for (const auto& [name, t] : doc["targets"].items()) {
    g.targets.push_back({name, t["format"].get<std::string>()});
    names.insert(name);
  }
  if (doc.contains("picking") && !names.count(doc["picking"].get<std::string>()))
    return R::failure("passes.json: /picking: unknown target '" + doc["picking"].get<std::string>() + "'");
  std::set<std::string> files, images;
  for (size_t i = 0; i < doc["passes"].size(); ++i) {
    const json& p = doc["passes"][i];
    const std::string where = "passes.json: /passes/" + std::to_string(i);
    auto unknown = [&](const std::string& field, const std::string& target) {
      return R::failure(where + "/" + field + ": unknown target '" + target + "'");
    };
    PassDesc d;
    d.name = p["name"].get<std::string>();
    d.type = p["type"].get<std::string>();
    if (p.contains("strokes")) {
      d.stroke_vertices = p["strokes"]["vertices"].get<int>();
      d.stroke_count = p["strokes"]["count"].get<std::string>();
      d.stroke_max = p["strokes"]["max"].get<int>();
    }
    d.skip_unless = p.value("skip_unless", "");
    // Keep value() copies alive while iterating over them.
    const json textures = p.value("textures", json::object()), inputs = p.value("inputs", json::object()),
               uniforms = p.value("uniforms", json::object());
    for (const auto& [u, file] : textures.items()) d.textures.emplace_back(u, file.get<std::string>());
    d.vertex = p["vertex"].get<std::string>();
    d.fragment = p["fragment"].get<std::string>();
    for (const auto& [u, target] : inputs.items()) {
      if (!names.count(target.get<std::string>())) return unknown("inputs/" + u, target.get<std::string>());
      d.inputs.emplace_back(u, target.get<std::string>());
    }
    for (size_t k = 0; k < p["outputs"].size(); ++k) {
      std::string out = p["outputs"][k].get<std::string>();
      if (out != "screen" && !names.count(out)) return unknown("outputs/" + std::to_string(k), out);
      d.outputs.push_back(out);
    }
    d.depth_stencil = p.value("depth_stencil", "");
    if (!d.depth_stencil.empty() && !names.count(d.depth_stencil)) return unknown("depth_stencil", d.depth_stencil);
    d.clear = p.value("clear", json());
    if (d.clear.is_object())
      for (const auto& [k, v] : d.clear.items())
        if (k != "depth" && k != "stencil" && !names.count(k)) return unknown("clear/" + k, k);
    const json st = p.value("state", json::object());
    d.depth_test = st.value("depth_test", false);
    d.depth_write = st.value("depth_write", false);
    d.blend = st.value("blend", false);
    d.cull = st.value("cull", "none");
    d.color_write = st.value("color_write", true);
    if (st.contains("stencil")) {
      const json& sj = st["stencil"];
      d.stencil.enabled = true;
      d.stencil.func = sj.value("func", "always");
      d.stencil.ref = sj.value("ref", 0);
      d.stencil.back_zfail = sj.value("back_zfail", "keep");
      d.stencil.front_zfail = sj.value("front_zfail", "keep");
    }
    d.geometry = p.value("geometry", "mesh");
    for (const auto& [u, spec] : uniforms.items()) {
      UniformDesc ud;
      ud.name = u;
      ud.type = spec["type"].get<std::string>();
      const json& src = spec["source"];
      ud.source = src.begin().key();
      ud.key = src.begin().value();
      ud.fallback = spec.value("default", json());
      for (const auto& n : spec.value("names", json::array())) ud.names.push_back(n.get<std::string>());
      if (spec.value("scale", "") == "scene") {
        if (g.reference_radius <= 0) return R::failure(where + "/uniforms/" + u + "/scale: no scene_scale to scale by");
        ud.scene_reference = g.reference_radius;
      }
      d.uniforms.push_back(std::move(ud));
    }
    for (const auto& t : d.textures) images.insert(t.second);
    files.insert(d.vertex);
    files.insert(d.fragment);
    g.passes.push_back(std::move(d));
  }
  for (const auto& f : files) {
    std::string text;
    if (!read_text(shader_dir + "/" + f, text)) return R::failure("shader " + shader_dir + "/" + f + ": cannot read");
    if (const std::string why = expand_includes(shader_dir, f, text); !why.empty()) return R::failure("shader " + why);
    g.sources[f] = std::move(text);
  }
  for (const auto& f : images) {
    Image img;
    int n = 0;
    const std::string path = shader_dir + "/" + f;
    unsigned char* px = stbi_load(path.c_str(), &img.width, &img.height, &n, 4);
    if (!px) return R::failure("texture " + path + ": cannot read PNG (" + stbi_failure_reason() + ")");
    img.rgba.assign(px, px + size_t(img.width) * size_t(img.height) * 4);
    stbi_image_free(px);
    g.images[f] = std::move(img);
  }
  return R::success(std::move(g));
}

Result<PassGraph> load_pass_graph(const std::string& shader_dir) {
  std::string text;
  const std::string path = shader_dir + "/passes.json";
  if (!read_text(path, text)) return Result<PassGraph>::failure(path + ": cannot read");
  json doc = json::parse(text, nullptr, false);
  if (doc.is_discarded()) return Result<PassGraph>::failure(path + ": not valid JSON");
  return parse_pass_graph(doc, shader_dir);
}

}  // namespace merian::render
