#include "pass_graph.h"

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

const std::set<std::string> kFormats = {"RGBA8", "RGBA16F", "RGBA32F", "R32F", "R16F", "RG32UI", "R32UI",
                                        "DEPTH24_STENCIL8"};
const std::set<std::string> kTypes = {"float", "int", "uint", "vec2", "vec3", "vec4", "mat4", "float[]", "vec3[]"};
const std::set<std::string> kSources = {"style", "style_length", "camera", "drawable", "constant"};
const std::set<std::string> kCamera = {"view", "projection", "inverse_projection", "eye", "near", "far", "viewport"};
const std::set<std::string> kDrawable = {"model_view", "id"};

bool read_text(const std::string& path, std::string& out) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return false;
  std::ostringstream ss;
  ss << in.rdbuf();
  out = ss.str();
  return true;
}

}  // namespace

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
  PassGraph g;
  if (!doc.is_object() || !doc.contains("targets") || !doc["targets"].is_object() || !doc.contains("passes") ||
      !doc["passes"].is_array())
    return R::failure("passes.json: expected {targets: {...}, passes: [...]}");
  std::set<std::string> names;
  for (const auto& [name, t] : doc["targets"].items()) {
    if (!t.is_object() || !t.contains("format") || !kFormats.count(t["format"].get<std::string>()))
      return R::failure("passes.json: targets." + name + ": missing or unsupported format");
    if (t.value("size", "viewport") != "viewport")
      return R::failure("passes.json: targets." + name + ": only size \"viewport\" is supported");
    g.targets.push_back({name, t["format"].get<std::string>()});
    names.insert(name);
  }
  std::set<std::string> files, images;
  for (size_t i = 0; i < doc["passes"].size(); ++i) {
    const json& p = doc["passes"][i];
    const std::string where = "passes.json: passes[" + std::to_string(i) + "]";
    try {
      PassDesc d;
      d.name = p.at("name").get<std::string>();
      d.type = p.at("type").get<std::string>();
      if (d.type != "scene" && d.type != "fullscreen" && d.type != "edges")
        return R::failure(where + ".type: scene, fullscreen or edges");
      d.vertices_per_instance = p.value("vertices_per_instance", 0);
      if (d.type == "edges" && d.vertices_per_instance <= 0)
        return R::failure(where + ".vertices_per_instance: a positive integer for an edges pass");
      d.skip_unless = p.value("skip_unless", "");
      const json textures = p.value("textures", json::object());
      for (const auto& [u, file] : textures.items()) d.textures.emplace_back(u, file.get<std::string>());
      d.vertex = p.at("vertex").get<std::string>();
      d.fragment = p.at("fragment").get<std::string>();
      // Keep value() copies alive while iterating over them.
      const json inputs = p.value("inputs", json::object()), uniforms = p.value("uniforms", json::object());
      for (const auto& [u, target] : inputs.items()) {
        if (!names.count(target.get<std::string>()))
          return R::failure(where + ".inputs." + u + ": unknown target '" + target.get<std::string>() + "'");
        d.inputs.emplace_back(u, target.get<std::string>());
      }
      for (const auto& o : p.at("outputs")) {
        std::string out = o.get<std::string>();
        if (out != "screen" && !names.count(out)) return R::failure(where + ".outputs: unknown target '" + out + "'");
        d.outputs.push_back(out);
      }
      if (d.outputs.empty()) return R::failure(where + ".outputs: empty");
      d.depth_stencil = p.value("depth_stencil", "");
      if (!d.depth_stencil.empty() && !names.count(d.depth_stencil))
        return R::failure(where + ".depth_stencil: unknown target '" + d.depth_stencil + "'");
      d.clear = p.value("clear", json());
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
        const std::set<std::string> funcs = {"always", "equal", "notequal"}, ops = {"keep", "incr_wrap", "decr_wrap"};
        if (!funcs.count(d.stencil.func)) return R::failure(where + ".state.stencil.func: always, equal or notequal");
        if (!ops.count(d.stencil.back_zfail) || !ops.count(d.stencil.front_zfail))
          return R::failure(where + ".state.stencil: zfail ops keep, incr_wrap or decr_wrap");
      }
      d.geometry = p.value("geometry", "mesh");
      if (d.geometry != "mesh" && d.geometry != "shadow_volume")
        return R::failure(where + ".geometry: mesh or shadow_volume");
      if (d.cull != "none" && d.cull != "back" && d.cull != "front")
        return R::failure(where + ".state.cull: none, back or front");
      for (const auto& [u, spec] : uniforms.items()) {
        UniformDesc ud;
        ud.name = u;
        ud.type = spec.at("type").get<std::string>();
        if (!kTypes.count(ud.type)) return R::failure(where + ".uniforms." + u + ": unknown type " + ud.type);
        const json& src = spec.at("source");
        if (!src.is_object() || src.size() != 1 || !kSources.count(src.begin().key()))
          return R::failure(where + ".uniforms." + u + ".source: one of style, style_length, camera, drawable, constant");
        ud.source = src.begin().key();
        ud.key = src.begin().value();
        ud.fallback = spec.value("default", json());
        if (ud.source == "camera" && !kCamera.count(ud.key.get<std::string>()))
          return R::failure(where + ".uniforms." + u + ": unknown camera field " + ud.key.dump());
        if (ud.source == "drawable" && !kDrawable.count(ud.key.get<std::string>()))
          return R::failure(where + ".uniforms." + u + ": unknown drawable field " + ud.key.dump());
        d.uniforms.push_back(std::move(ud));
      }
      for (const auto& t : d.textures) images.insert(t.second);
      files.insert(d.vertex);
      files.insert(d.fragment);
      g.passes.push_back(std::move(d));
    } catch (const json::exception& e) {
      return R::failure(where + ": " + e.what());
    }
  }
  for (const auto& f : files) {
    std::string text;
    if (!read_text(shader_dir + "/" + f, text)) return R::failure("shader " + shader_dir + "/" + f + ": cannot read");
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
