// Runs the pass graph (shaders/passes.json) in the current GL context: creates
// the targets and programs it declares and draws the passes in order. Nothing
// about individual passes is written here; client/src/gl is the WebGL2 twin.
#pragma once
#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include <glm/glm.hpp>
#include <nlohmann/json.hpp>

#include "camera.h"
#include "gl.h"
#include "merian/result.h"
#include "pass_graph.h"

namespace merian::render {

// Triangle mesh in the drawable format of client/src/gl/README.md.
struct MeshData {
  std::vector<float> positions;    // xyz
  std::vector<float> normals;      // xyz
  std::vector<float> feature_ids;  // one per vertex
  std::vector<uint32_t> indices;   // triangles
  // The feature style's colour and flags per vertex, RGBA8 each (feature_attributes.h;
  // docs/styling.md): locations 3 and 4; empty: none (the constants: palette, shown).
  std::vector<uint8_t> style_colours, style_flags;
  // Surface tag per vertex (docs/tile-format.md "Surface tags"); empty: none (zeros, location 5).
  std::vector<float> surfaces;
  // MERIAN_npr_edges for "edges" passes: 13 floats per edge, p0 xyz, p1 xyz,
  // face A normal, face B normal, info (class | smooth << 3 | seed << 4).
  std::vector<float> edges;
  // Façade parameters (docs/tile-format.md "Façades"): 8 floats per vertex, locations 6
  // and 7 (empty: none, no floors), and 7 per feature (box, floor height) for the level
  // of detail (facade_lod.h).
  std::vector<float> facade, facade_features;
};

// GL buffers of one mesh; release() needs the owning context current.
struct GpuMesh {
  GLuint vao = 0, buffers[8] = {0, 0, 0, 0, 0, 0, 0, 0};  // position, normal, feature id, indices, style colour, flags, surface, façade
  GLsizei count = 0;
  GLuint edge_texture = 0;  // edge records, RGBA32F (edge_records(); shaders/strokes.vert)
  GLsizei edge_count = 0;
  size_t bytes = 0;
  std::vector<float> facade_features;  // MeshData::facade_features, for the façade level of detail
  void release();
};
GpuMesh upload_mesh(const MeshData& mesh);

// The texels of MeshData::edges as "edges" passes read them by gl_VertexID
// (shaders/strokes.vert): 4 RGBA texels per edge, kEdgesPerRow edges per row,
// (p0, info) (p1, 0) (normal A, 0) (normal B, 0); rows padded with zeros.
// client/src/gl/upload.js uploadEdges is the twin.
constexpr int kEdgesPerRow = 1024;
std::vector<float> edge_records(const std::vector<float>& edges, int& width, int& height);

struct Drawable {
  const GpuMesh* mesh = nullptr;
  glm::dmat4 model{1.0};  // mesh frame → root frame
  const GpuMesh* shadow = nullptr;  // MERIAN_shadow_volume mesh (same frame), or none
  // Cross-fade factor (docs/rendering.md "Level transitions"): 1 drawn whole; a
  // still camera's frame, the only kind OSMesa draws, has every tile at 1.
  float fade = 1.0f;
};

class PassRunner {
 public:
  static Result<std::unique_ptr<PassRunner>> create(const PassGraph& graph);
  ~PassRunner();
  PassRunner(const PassRunner&) = delete;
  PassRunner& operator=(const PassRunner&) = delete;

  // Draws every pass; the last one writes the default framebuffer ("screen").
  Result<bool> render(const std::vector<Drawable>& drawables, const FrameCamera& camera, const nlohmann::json& style);

  // Reads a colour target after render(), rows top-down, for tests: floats per
  // channel (normalized formats as 0..1), integer targets as uints.
  std::vector<float> read_float(const std::string& target, int channels);
  std::vector<uint32_t> read_uint(const std::string& target, int channels);

 private:
  PassRunner() = default;
  struct Target {
    TargetDesc desc;
    GLuint texture = 0;
  };
  struct Uniform {
    UniformDesc desc;
    GLint location = -1;
    GLint size = 1;  // array length declared in the shader
  };
  struct Pass {
    PassDesc desc;
    GLuint program = 0, fbo = 0;
    std::vector<std::pair<GLint, std::string>> samplers;  // location, target
    std::vector<std::pair<GLint, GLuint>> textures;       // location, texture (passes.json "textures")
    std::vector<Uniform> uniforms;
    GLint edge_records = -1;  // edges passes: the u_edge_records sampler
  };

  Result<bool> resize(int width, int height);
  Result<bool> set_uniform(const Uniform& u, const FrameCamera& cam, const nlohmann::json& style,
                           const Drawable* drawable, uint32_t drawable_id);
  void clear(const Pass& pass);
  GLuint read_fbo(const std::string& target);

  std::map<std::string, Target> targets_;
  std::vector<Pass> passes_;
  GLuint empty_vao_ = 0, read_fbo_ = 0;
  int width_ = 0, height_ = 0;
};

}  // namespace merian::render
