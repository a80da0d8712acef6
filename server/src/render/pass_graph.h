// shaders/passes.json as plain data (the pass graph both runners read) plus the
// shader sources it names, read from the shader directory at runtime.
#pragma once
#include <map>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "merian/result.h"

namespace merian::render {

struct TargetDesc {
  std::string name;
  std::string format;  // RGBA8, RGBA16F, R32F, RG32UI, DEPTH24_STENCIL8 ...
};

struct UniformDesc {
  std::string name;
  std::string type;    // float, int, uint, vec2, vec3, vec4, mat4, float[], vec3[]
  std::string source;  // style, style_length, camera, drawable, constant
  nlohmann::json key;  // style path "a.b", camera/drawable field, or the constant value
  nlohmann::json fallback;  // "default": used when a style field is absent (null: required)
  // "scale": "scene": the value times scene_scale(radius, this); 0 when unscaled
  double scene_reference = 0;
  // "names": a style string's index in this list is the value (facades.style → 0, 1, 2)
  std::vector<std::string> names;
};

// docs/rendering.md "Scene scale": style distances (fog, edge and stroke fades)
// are tuned for a scene of radius `reference` (passes.json scene_scale); a larger
// tileset (root box half-diagonal `radius`) stretches them by radius / reference.
// client/src/gl/program.js has the same rule; both run tests/data/passes/scene_scale.json.
double scene_scale(double radius, double reference);

// Stencil state of a pass (passes.json state.stencil): test func against ref,
// and the ops when the depth test fails for back / front faces (z-fail).
struct StencilDesc {
  bool enabled = false;
  std::string func = "always";  // always | equal | notequal
  int ref = 0;
  std::string back_zfail = "keep", front_zfail = "keep";  // keep | incr_wrap | decr_wrap
};

struct PassDesc {
  std::string name;
  std::string type;    // scene | fullscreen | edges
  std::string vertex, fragment;
  std::vector<std::pair<std::string, std::string>> inputs;  // sampler uniform → target
  std::vector<std::string> outputs;                         // targets, or "screen"
  std::string depth_stencil;                                // target or empty
  nlohmann::json clear;                                     // may be null
  bool depth_test = false, depth_write = false, blend = false, color_write = true;
  StencilDesc stencil;
  std::string geometry = "mesh";                            // scene passes: mesh | shadow_volume
  std::string cull = "none";                                // none | back | front
  std::vector<UniformDesc> uniforms;
  // edges passes (passes.json "strokes"): vertices per stroke; strokes per edge
  // ceil(style value at stroke_count), at most stroke_max
  int stroke_vertices = 0, stroke_max = 0;
  std::string stroke_count;
  std::vector<std::pair<std::string, std::string>> textures;  // sampler uniform → image file (shader dir)
  std::string skip_unless;                                    // style path: 0 → the pass only clears
};

// An RGBA8 image a pass samples (passes.json "textures"), rows top-down.
struct Image {
  int width = 0, height = 0;
  std::vector<unsigned char> rgba;
};

struct PassGraph {
  std::vector<TargetDesc> targets;
  std::vector<PassDesc> passes;
  std::map<std::string, std::string> sources;  // file name → GLSL text
  std::map<std::string, Image> images;          // file name → pixels
  double reference_radius = 0;                  // scene_scale.reference_radius (m)
};

// Parses and checks passes.json (every referenced target and shader exists).
Result<PassGraph> parse_pass_graph(const nlohmann::json& doc, const std::string& shader_dir);
Result<PassGraph> load_pass_graph(const std::string& shader_dir);

// Looks up "a.b.c" in a style; null if absent.
const nlohmann::json* style_lookup(const nlohmann::json& style, const std::string& path);

}  // namespace merian::render
