#include "pass_runner.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>

#include <glm/gtc/type_ptr.hpp>

#include "facade_lod.h"

namespace merian::render {
namespace {

using nlohmann::json;

struct Format {
  GLenum internal, format, type;
  bool integer, depth;
};

Format format_of(const std::string& f) {
  if (f == "RGBA8") return {GL_RGBA8, GL_RGBA, GL_UNSIGNED_BYTE, false, false};
  if (f == "RGBA16F") return {GL_RGBA16F, GL_RGBA, GL_HALF_FLOAT, false, false};
  if (f == "RGBA32F") return {GL_RGBA32F, GL_RGBA, GL_FLOAT, false, false};
  if (f == "R32F") return {GL_R32F, GL_RED, GL_FLOAT, false, false};
  if (f == "R16F") return {GL_R16F, GL_RED, GL_HALF_FLOAT, false, false};
  if (f == "RG32UI") return {GL_RG32UI, GL_RG_INTEGER, GL_UNSIGNED_INT, true, false};
  if (f == "R32UI") return {GL_R32UI, GL_RED_INTEGER, GL_UNSIGNED_INT, true, false};
  return {GL_DEPTH24_STENCIL8, GL_DEPTH_STENCIL, GL_UNSIGNED_INT_24_8, false, true};
}

std::string hex(unsigned v) {
  char buf[16];
  std::snprintf(buf, sizeof buf, "0x%04x", v);
  return buf;
}

std::string shader_log(GLuint s, bool program) {
  GLint n = 0;
  program ? glGetProgramiv(s, GL_INFO_LOG_LENGTH, &n) : glGetShaderiv(s, GL_INFO_LOG_LENGTH, &n);
  std::string log(std::max(n, 1), '\0');
  program ? glGetProgramInfoLog(s, n, nullptr, log.data()) : glGetShaderInfoLog(s, n, nullptr, log.data());
  return log.c_str();
}

Result<GLuint> compile(GLenum stage, const std::string& name, const std::string& source) {
  GLuint s = glCreateShader(stage);
  const char* src = source.c_str();  // passed as is: the #version 300 es line stays first
  glShaderSource(s, 1, &src, nullptr);
  glCompileShader(s);
  GLint ok = 0;
  glGetShaderiv(s, GL_COMPILE_STATUS, &ok);
  if (!ok) {
    std::string log = shader_log(s, false);
    glDeleteShader(s);
    return Result<GLuint>::failure("shader " + name + ": " + log);
  }
  return Result<GLuint>::success(s);
}

std::vector<float> numbers(const json& v) {
  std::vector<float> out;
  if (v.is_number()) out.push_back(v.get<float>());
  if (v.is_array())
    for (const auto& x : v) {
      auto inner = numbers(x);
      out.insert(out.end(), inner.begin(), inner.end());
    }
  return out;
}

int components(const std::string& type) {
  if (type == "vec2") return 2;
  if (type == "vec3" || type == "vec3[]") return 3;
  if (type == "vec4" || type == "vec4[]") return 4;
  if (type == "mat4") return 16;
  return 1;
}

std::vector<float> to_floats(const glm::dmat4& m) {
  glm::mat4 f(m);
  return std::vector<float>(glm::value_ptr(f), glm::value_ptr(f) + 16);
}

}  // namespace

void GpuMesh::release() {
  if (vao) glDeleteVertexArrays(1, &vao);
  glDeleteBuffers(8, buffers);
  if (edge_texture) glDeleteTextures(1, &edge_texture);
  vao = edge_texture = 0;
  edge_count = 0;
  std::fill(std::begin(buffers), std::end(buffers), 0);
}

GpuMesh upload_mesh(const MeshData& m) {
  GpuMesh g;
  glGenVertexArrays(1, &g.vao);
  glBindVertexArray(g.vao);
  glGenBuffers(8, g.buffers);
  const std::vector<float>* attrs[3] = {&m.positions, &m.normals, &m.feature_ids};
  const int sizes[3] = {3, 3, 1};
  for (int i = 0; i < 3; ++i) {
    glBindBuffer(GL_ARRAY_BUFFER, g.buffers[i]);
    glBufferData(GL_ARRAY_BUFFER, GLsizeiptr(attrs[i]->size() * sizeof(float)), attrs[i]->data(), GL_STATIC_DRAW);
    glEnableVertexAttribArray(GLuint(i));
    glVertexAttribPointer(GLuint(i), sizes[i], GL_FLOAT, GL_FALSE, 0, nullptr);
    g.bytes += attrs[i]->size() * sizeof(float);
  }
  const size_t n = m.positions.size() / 3;
  if (m.style_colours.size() == 4 * n && m.style_flags.size() == 4 * n) {
    const std::vector<uint8_t>* style[2] = {&m.style_colours, &m.style_flags};
    for (int k = 0; k < 2; ++k) {
      glBindBuffer(GL_ARRAY_BUFFER, g.buffers[4 + k]);
      glBufferData(GL_ARRAY_BUFFER, GLsizeiptr(style[k]->size()), style[k]->data(), GL_STATIC_DRAW);
      glEnableVertexAttribArray(GLuint(3 + k));
      glVertexAttribPointer(GLuint(3 + k), 4, GL_UNSIGNED_BYTE, GL_TRUE, 0, nullptr);
      g.bytes += style[k]->size();
    }
  }
  {
    const size_t n = m.positions.size() / 3;
    const std::vector<float> zeros(m.surfaces.size() == n ? 0 : n, 0.0f);
    const std::vector<float>& s = zeros.empty() ? m.surfaces : zeros;
    // location 5: the surface tag (docs/rendering.md "Ground features"), zeros without tags
    glBindBuffer(GL_ARRAY_BUFFER, g.buffers[6]);
    glBufferData(GL_ARRAY_BUFFER, GLsizeiptr(s.size() * sizeof(float)), s.data(), GL_STATIC_DRAW);
    glEnableVertexAttribArray(5);
    glVertexAttribPointer(5, 1, GL_FLOAT, GL_FALSE, 0, nullptr);
    g.bytes += s.size() * sizeof(float);
  }
  if (m.facade.size() == 8 * n) {
    // locations 6, 7: the façade parameters, one buffer (client/src/gl/upload.js)
    glBindBuffer(GL_ARRAY_BUFFER, g.buffers[7]);
    glBufferData(GL_ARRAY_BUFFER, GLsizeiptr(m.facade.size() * sizeof(float)), m.facade.data(), GL_STATIC_DRAW);
    for (int k = 0; k < 2; ++k) {
      glEnableVertexAttribArray(GLuint(6 + k));
      glVertexAttribPointer(GLuint(6 + k), 4, GL_FLOAT, GL_FALSE, 32, reinterpret_cast<const void*>(uintptr_t(16 * k)));
    }
    g.bytes += m.facade.size() * sizeof(float);
  }
  g.facade_features = m.facade_features;
  glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, g.buffers[3]);
  glBufferData(GL_ELEMENT_ARRAY_BUFFER, GLsizeiptr(m.indices.size() * 4), m.indices.data(), GL_STATIC_DRAW);
  g.bytes += m.indices.size() * 4;
  g.count = GLsizei(m.indices.size());
  glBindVertexArray(0);
  if (m.edges.size() >= 13) {
    int w = 0, h = 0;
    const std::vector<float> texels = edge_records(m.edges, w, h);
    glGenTextures(1, &g.edge_texture);
    glBindTexture(GL_TEXTURE_2D, g.edge_texture);
    glTexStorage2D(GL_TEXTURE_2D, 1, GL_RGBA32F, w, h);
    glPixelStorei(GL_UNPACK_ALIGNMENT, 4);
    glTexSubImage2D(GL_TEXTURE_2D, 0, 0, 0, w, h, GL_RGBA, GL_FLOAT, texels.data());
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
    glBindTexture(GL_TEXTURE_2D, 0);
    g.edge_count = GLsizei(m.edges.size() / 13);
    g.bytes += texels.size() * sizeof(float);
  }
  glBindBuffer(GL_ARRAY_BUFFER, 0);
  return g;
}

std::vector<float> edge_records(const std::vector<float>& edges, int& width, int& height) {
  const size_t n = edges.size() / 13;
  width = 4 * int(std::min<size_t>(n, kEdgesPerRow));
  height = int((n + kEdgesPerRow - 1) / kEdgesPerRow);
  std::vector<float> t(size_t(width) * size_t(height) * 4, 0.0f);
  for (size_t i = 0; i < n; ++i) {
    const float* e = &edges[13 * i];
    float* o = &t[16 * i];  // rows are full but the last: edge i starts at texel 4 i
    for (int k = 0; k < 4; ++k)
      for (int c = 0; c < 3; ++c) o[4 * k + c] = e[3 * k + c];  // p0, p1, normal A, normal B
    o[3] = e[12];                                               // info
  }
  return t;
}

Result<std::unique_ptr<PassRunner>> PassRunner::create(const PassGraph& graph) {
  using R = Result<std::unique_ptr<PassRunner>>;
  std::unique_ptr<PassRunner> r(new PassRunner());
  for (const auto& t : graph.targets) r->targets_[t.name] = Target{t, 0};
  for (const auto& d : graph.passes) {
    Pass p;
    p.desc = d;
    auto vs = compile(GL_VERTEX_SHADER, d.vertex, graph.sources.at(d.vertex));
    if (!vs.ok()) return R::failure("pass " + d.name + ": " + vs.errors[0]);
    auto fs = compile(GL_FRAGMENT_SHADER, d.fragment, graph.sources.at(d.fragment));
    if (!fs.ok()) {
      glDeleteShader(*vs.value);
      return R::failure("pass " + d.name + ": " + fs.errors[0]);
    }
    p.program = glCreateProgram();
    glAttachShader(p.program, *vs.value);
    glAttachShader(p.program, *fs.value);
    glLinkProgram(p.program);
    glDeleteShader(*vs.value);
    glDeleteShader(*fs.value);
    GLint ok = 0;
    glGetProgramiv(p.program, GL_LINK_STATUS, &ok);
    if (!ok) return R::failure("pass " + d.name + ": link: " + shader_log(p.program, true));
    // Declared array sizes, so a style array longer than the shader's is clamped.
    std::map<std::string, GLint> sizes;
    GLint count = 0;
    glGetProgramiv(p.program, GL_ACTIVE_UNIFORMS, &count);
    for (GLint i = 0; i < count; ++i) {
      char name[256];
      GLint size = 0;
      GLenum type = 0;
      glGetActiveUniform(p.program, GLuint(i), sizeof name, nullptr, &size, &type, name);
      std::string n = name;
      if (n.size() > 3 && n.compare(n.size() - 3, 3, "[0]") == 0) n.resize(n.size() - 3);
      sizes[n] = size;
    }
    for (const auto& u : d.uniforms) {
      Uniform uu{u, glGetUniformLocation(p.program, u.name.c_str()), sizes.count(u.name) ? sizes[u.name] : 1};
      p.uniforms.push_back(uu);
    }
    for (const auto& [name, target] : d.inputs) p.samplers.emplace_back(glGetUniformLocation(p.program, name.c_str()), target);
    if (d.type == "edges") p.edge_records = glGetUniformLocation(p.program, "u_edge_records");
    for (const auto& [name, file] : d.textures) {
      const Image& img = graph.images.at(file);
      GLuint tex = 0;
      glGenTextures(1, &tex);
      glBindTexture(GL_TEXTURE_2D, tex);
      glTexStorage2D(GL_TEXTURE_2D, 1, GL_RGBA8, img.width, img.height);
      glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
      glTexSubImage2D(GL_TEXTURE_2D, 0, 0, 0, img.width, img.height, GL_RGBA, GL_UNSIGNED_BYTE, img.rgba.data());
      glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
      glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
      glBindTexture(GL_TEXTURE_2D, 0);
      p.textures.emplace_back(glGetUniformLocation(p.program, name.c_str()), tex);
    }
    if (std::find(d.outputs.begin(), d.outputs.end(), "screen") == d.outputs.end()) glGenFramebuffers(1, &p.fbo);
    r->passes_.push_back(std::move(p));
  }
  glGenVertexArrays(1, &r->empty_vao_);
  // A mesh without style arrays reads these constants: the palette's colour (the GL
  // default, (0, 0, 0, 1), would paint it black) and shown.
  glVertexAttrib4f(3, 0.f, 0.f, 0.f, 0.f);
  glVertexAttrib4f(4, 1.f, 0.f, 0.f, 0.f);
  // no façade parameters: no floors (locations 6, 7)
  glVertexAttrib4f(6, 0.f, 0.f, 0.f, 0.f);
  glVertexAttrib4f(7, 0.f, 0.f, 0.f, 0.f);
  glGenFramebuffers(1, &r->read_fbo_);
  return R::success(std::move(r));
}

PassRunner::~PassRunner() {
  // Only GL objects; the context may already be gone when the whole pool shuts
  // down, and destroying the context frees them anyway.
}

Result<bool> PassRunner::resize(int width, int height) {
  if (width == width_ && height == height_) return Result<bool>::success(true);
  for (auto& [name, t] : targets_) {
    if (t.texture) glDeleteTextures(1, &t.texture);
    const Format f = format_of(t.desc.format);
    glGenTextures(1, &t.texture);
    glBindTexture(GL_TEXTURE_2D, t.texture);
    glTexStorage2D(GL_TEXTURE_2D, 1, f.internal, width, height);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
  }
  glBindTexture(GL_TEXTURE_2D, 0);
  for (auto& p : passes_) {
    if (!p.fbo) continue;
    glBindFramebuffer(GL_FRAMEBUFFER, p.fbo);
    std::vector<GLenum> bufs;
    for (size_t i = 0; i < p.desc.outputs.size(); ++i) {
      glFramebufferTexture2D(GL_FRAMEBUFFER, GLenum(GL_COLOR_ATTACHMENT0 + i), GL_TEXTURE_2D,
                             targets_[p.desc.outputs[i]].texture, 0);
      bufs.push_back(GLenum(GL_COLOR_ATTACHMENT0 + i));
    }
    if (!p.desc.depth_stencil.empty())
      glFramebufferTexture2D(GL_FRAMEBUFFER, GL_DEPTH_STENCIL_ATTACHMENT, GL_TEXTURE_2D,
                             targets_[p.desc.depth_stencil].texture, 0);
    glDrawBuffers(GLsizei(bufs.size()), bufs.data());
    GLenum status = glCheckFramebufferStatus(GL_FRAMEBUFFER);
    if (status != GL_FRAMEBUFFER_COMPLETE) {
      glBindFramebuffer(GL_FRAMEBUFFER, 0);
      return Result<bool>::failure("pass " + p.desc.name + ": framebuffer incomplete (" + hex(status) + ")");
    }
  }
  glBindFramebuffer(GL_FRAMEBUFFER, 0);
  width_ = width;
  height_ = height;
  return Result<bool>::success(true);
}

void PassRunner::clear(const Pass& pass) {
  const json& c = pass.desc.clear;
  if (!c.is_object()) return;
  glDepthMask(GL_TRUE);
  glColorMask(GL_TRUE, GL_TRUE, GL_TRUE, GL_TRUE);
  for (size_t i = 0; i < pass.desc.outputs.size(); ++i) {
    const std::string& out = pass.desc.outputs[i];
    if (!c.contains(out)) continue;
    std::vector<double> v(4, 0.0);
    for (size_t k = 0; k < 4 && k < c[out].size(); ++k) v[k] = c[out][k].get<double>();
    bool integer = out != "screen" && format_of(targets_[out].desc.format).integer;
    if (integer) {
      GLuint u[4] = {GLuint(v[0]), GLuint(v[1]), GLuint(v[2]), GLuint(v[3])};
      glClearBufferuiv(GL_COLOR, GLint(i), u);
    } else {
      GLfloat f[4] = {float(v[0]), float(v[1]), float(v[2]), float(v[3])};
      glClearBufferfv(GL_COLOR, GLint(i), f);
    }
  }
  // Depth/stencil only when the pass clears them: a later pass may test against
  // the G-buffer's depth (the strokes pass does).
  if (!pass.desc.depth_stencil.empty() && (c.contains("depth") || c.contains("stencil")))
    glClearBufferfi(GL_DEPTH_STENCIL, 0, float(c.value("depth", 1.0)), c.value("stencil", 0));
}

Result<bool> PassRunner::set_uniform(const Uniform& u, const FrameCamera& cam, const json& style,
                                     const Drawable* drawable, uint32_t drawable_id) {
  if (u.location < 0) return Result<bool>::success(true);  // not used by the shader
  const std::string& src = u.desc.source;
  std::vector<float> v;
  if (src == "style" || src == "style_length") {
    const std::string path = u.desc.key.get<std::string>();
    const json* j = style_lookup(style, path);
    if (!j && !u.desc.fallback.is_null()) j = &u.desc.fallback;
    if (!j) return Result<bool>::failure("uniform " + u.desc.name + ": style has no '" + path + "'");
    if (src == "style_length") v = {float(j->is_array() ? j->size() : 0)};
    else if (j->is_string() && !u.desc.names.empty()) {
      const auto it = std::find(u.desc.names.begin(), u.desc.names.end(), j->get<std::string>());
      if (it == u.desc.names.end()) return Result<bool>::failure("uniform " + u.desc.name + ": '" + j->get<std::string>() + "' is none of its names");
      v = {float(it - u.desc.names.begin())};
    } else v = numbers(*j);
    if (u.desc.scene_reference > 0)
      for (float& x : v) x = float(x * scene_scale(cam.scene_radius, u.desc.scene_reference));
  } else if (src == "constant") {
    v = numbers(u.desc.key);
  } else if (src == "camera") {
    const std::string k = u.desc.key.get<std::string>();
    if (k == "view") v = to_floats(cam.view);
    else if (k == "projection") v = to_floats(cam.projection);
    else if (k == "inverse_projection") v = to_floats(glm::inverse(cam.projection));
    else if (k == "eye") v = {float(cam.eye.x), float(cam.eye.y), float(cam.eye.z)};
    else if (k == "near") v = {float(cam.near)};
    else if (k == "far") v = {float(cam.far)};
    else if (k == "viewport") v = {float(cam.width), float(cam.height)};
  } else if (src == "drawable") {
    const std::string k = u.desc.key.get<std::string>();
    if (k == "model_view") v = to_floats(cam.view * (drawable ? drawable->model : glm::dmat4(1.0)));
    else if (k == "id") v = {float(drawable_id)};
    else if (k == "fade") v = {drawable ? drawable->fade : 1.0f};
    else if (k == "facade_lod") {
      // single frames: no previous level, the thresholds decide (facade_lod.h)
      const glm::dmat4 model = drawable ? drawable->model : glm::dmat4(1.0);
      const glm::dvec3 eye = glm::dvec3(glm::inverse(model) * glm::dvec4(cam.eye, 1.0));
      const std::vector<float> none;
      v = facade_lod_uniform(drawable && drawable->mesh ? drawable->mesh->facade_features : none, eye,
                             cam.projection[1][1] * cam.height / 2.0, facade_lod_settings(style));
    }
  }
  const std::string& t = u.desc.type;
  const int n = components(t);
  const bool array = t.back() == ']';
  const GLsizei count = array ? GLsizei(std::min<size_t>(v.size() / size_t(n), size_t(u.size))) : 1;
  if (v.size() < size_t(n) * size_t(count) || (!array && v.size() != size_t(n)))
    return Result<bool>::failure("uniform " + u.desc.name + ": expected " + t + ", got " + std::to_string(v.size()) +
                                 " numbers");
  if (t == "int") glUniform1i(u.location, GLint(v[0]));
  else if (t == "uint") glUniform1ui(u.location, GLuint(v[0]));
  else if (t == "float" || t == "float[]") glUniform1fv(u.location, count, v.data());
  else if (t == "vec2") glUniform2fv(u.location, 1, v.data());
  else if (t == "vec3" || t == "vec3[]") glUniform3fv(u.location, count, v.data());
  else if (t == "vec4" || t == "vec4[]") glUniform4fv(u.location, count, v.data());
  else if (t == "mat4") glUniformMatrix4fv(u.location, 1, GL_FALSE, v.data());
  return Result<bool>::success(true);
}

Result<bool> PassRunner::render(const std::vector<Drawable>& drawables, const FrameCamera& cam, const json& style) {
  auto sized = resize(cam.width, cam.height);
  if (!sized.ok()) return sized;
  glViewport(0, 0, cam.width, cam.height);
  glDisable(GL_SCISSOR_TEST);
  for (const auto& p : passes_) {
    glBindFramebuffer(GL_DRAW_FRAMEBUFFER, p.fbo);
    clear(p);
    if (!p.desc.skip_unless.empty()) {
      // 0 or absent (a style without a `shadows` block draws no shadows): switched
      // off, its outputs stay cleared
      const json* on = style_lookup(style, p.desc.skip_unless);
      if (on && !on->is_number())
        return Result<bool>::failure("pass " + p.desc.name + ": style field '" + p.desc.skip_unless + "' is not a number");
      if (!on || on->get<double>() == 0) continue;
    }
    p.desc.depth_test ? glEnable(GL_DEPTH_TEST) : glDisable(GL_DEPTH_TEST);
    glDepthFunc(GL_LESS);
    glDepthMask(p.desc.depth_write ? GL_TRUE : GL_FALSE);
    p.desc.blend ? glEnable(GL_BLEND) : glDisable(GL_BLEND);
    glBlendFunc(GL_ONE, GL_ONE_MINUS_SRC_ALPHA);  // "blend": premultiplied-alpha over
    const GLboolean cw = p.desc.color_write ? GL_TRUE : GL_FALSE;
    glColorMask(cw, cw, cw, cw);
    if (p.desc.stencil.enabled) {
      const auto& s = p.desc.stencil;
      auto op = [](const std::string& o) { return o == "incr_wrap" ? GL_INCR_WRAP : o == "decr_wrap" ? GL_DECR_WRAP : GL_KEEP; };
      glEnable(GL_STENCIL_TEST);
      glStencilFunc(s.func == "equal" ? GL_EQUAL : s.func == "notequal" ? GL_NOTEQUAL : GL_ALWAYS, s.ref, 0xff);
      glStencilMask(0xff);
      glStencilOpSeparate(GL_BACK, GL_KEEP, op(s.back_zfail), GL_KEEP);
      glStencilOpSeparate(GL_FRONT, GL_KEEP, op(s.front_zfail), GL_KEEP);
    } else {
      glDisable(GL_STENCIL_TEST);
    }
    if (p.desc.cull == "none") {
      glDisable(GL_CULL_FACE);
    } else {
      glEnable(GL_CULL_FACE);
      glCullFace(p.desc.cull == "back" ? GL_BACK : GL_FRONT);
    }
    glUseProgram(p.program);
    for (size_t i = 0; i < p.samplers.size(); ++i) {
      glActiveTexture(GLenum(GL_TEXTURE0 + i));
      glBindTexture(GL_TEXTURE_2D, targets_[p.samplers[i].second].texture);
      glUniform1i(p.samplers[i].first, GLint(i));
    }
    for (size_t i = 0; i < p.textures.size(); ++i) {
      const size_t unit = p.samplers.size() + i;
      glActiveTexture(GLenum(GL_TEXTURE0 + unit));
      glBindTexture(GL_TEXTURE_2D, p.textures[i].second);
      glUniform1i(p.textures[i].first, GLint(unit));
    }
    for (const auto& u : p.uniforms) {
      if (u.desc.source == "drawable") continue;
      auto r = set_uniform(u, cam, style, nullptr, 0);
      if (!r.ok()) return Result<bool>::failure("pass " + p.desc.name + ": " + r.errors[0]);
    }
    GLsizei per_edge = 0;  // edges passes: vertices per edge (passes.json "strokes")
    if (p.desc.type == "edges") {
      const json* c = style_lookup(style, p.desc.stroke_count);
      if (c && !c->is_number())
        return Result<bool>::failure("pass " + p.desc.name + ": style field '" + p.desc.stroke_count + "' is not a number");
      const double strokes = std::min<double>(p.desc.stroke_max, std::max(0.0, std::ceil(c ? c->get<double>() : 0.0)));
      per_edge = GLsizei(p.desc.stroke_vertices * int(strokes));
      const GLint unit = GLint(p.samplers.size() + p.textures.size());
      glActiveTexture(GLenum(GL_TEXTURE0 + unit));
      glUniform1i(p.edge_records, unit);
      if (per_edge == 0) continue;
    }
    if (p.desc.type == "scene" || p.desc.type == "edges") {
      const bool edges = p.desc.type == "edges";
      for (size_t i = 0; i < drawables.size(); ++i) {
        const Drawable& d = drawables[i];
        const GpuMesh* mesh = p.desc.geometry == "shadow_volume" ? d.shadow : d.mesh;
        if (!mesh || (edges ? mesh->edge_count : mesh->count) == 0) continue;
        for (const auto& u : p.uniforms) {
          if (u.desc.source != "drawable") continue;
          auto r = set_uniform(u, cam, style, &d, uint32_t(i + 1));
          if (!r.ok()) return Result<bool>::failure("pass " + p.desc.name + ": " + r.errors[0]);
        }
        if (edges) {
          // no instancing: the vertex stage reads the edge's record by gl_VertexID
          glBindVertexArray(empty_vao_);
          glBindTexture(GL_TEXTURE_2D, mesh->edge_texture);
          glDrawArrays(GL_TRIANGLES, 0, per_edge * mesh->edge_count);
          continue;
        }
        glBindVertexArray(mesh->vao);
        glDrawElements(GL_TRIANGLES, mesh->count, GL_UNSIGNED_INT, nullptr);
      }
    } else {
      glBindVertexArray(empty_vao_);
      glDrawArrays(GL_TRIANGLES, 0, 3);
    }
  }
  glBindVertexArray(0);
  glDisable(GL_STENCIL_TEST);
  glColorMask(GL_TRUE, GL_TRUE, GL_TRUE, GL_TRUE);
  for (size_t i = 0; i < 8; ++i) {
    glActiveTexture(GLenum(GL_TEXTURE0 + i));
    glBindTexture(GL_TEXTURE_2D, 0);
  }
  glActiveTexture(GL_TEXTURE0);
  glBindFramebuffer(GL_FRAMEBUFFER, 0);
  GLenum err = glGetError();
  if (err != GL_NO_ERROR) return Result<bool>::failure("GL error " + hex(err) + " while rendering");
  return Result<bool>::success(true);
}

GLuint PassRunner::read_fbo(const std::string& target) {
  glBindFramebuffer(GL_READ_FRAMEBUFFER, read_fbo_);
  glFramebufferTexture2D(GL_READ_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_TEXTURE_2D, targets_.at(target).texture, 0);
  glReadBuffer(GL_COLOR_ATTACHMENT0);
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  return read_fbo_;
}

template <class T>
static void flip_rows(std::vector<T>& v, int width, int height, int channels) {
  const size_t row = size_t(width) * size_t(channels);
  for (int y = 0; y < height / 2; ++y)
    std::swap_ranges(v.begin() + long(y * row), v.begin() + long((y + 1) * row), v.begin() + long((height - 1 - y) * row));
}

std::vector<float> PassRunner::read_float(const std::string& target, int channels) {
  if (!targets_.count(target)) return {};
  read_fbo(target);
  std::vector<float> v(size_t(width_) * size_t(height_) * size_t(channels));
  const GLenum fmt = channels == 1 ? GL_RED : channels == 2 ? GL_RG : channels == 3 ? GL_RGB : GL_RGBA;
  glReadPixels(0, 0, width_, height_, fmt, GL_FLOAT, v.data());
  glBindFramebuffer(GL_READ_FRAMEBUFFER, 0);
  flip_rows(v, width_, height_, channels);
  return v;
}

std::vector<uint32_t> PassRunner::read_uint(const std::string& target, int channels) {
  if (!targets_.count(target)) return {};
  read_fbo(target);
  std::vector<uint32_t> v(size_t(width_) * size_t(height_) * 4);
  glReadPixels(0, 0, width_, height_, GL_RGBA_INTEGER, GL_UNSIGNED_INT, v.data());
  glBindFramebuffer(GL_READ_FRAMEBUFFER, 0);
  flip_rows(v, width_, height_, 4);
  if (channels == 4) return v;
  std::vector<uint32_t> out(size_t(width_) * size_t(height_) * size_t(channels));
  for (size_t i = 0; i < size_t(width_) * size_t(height_); ++i)
    for (int c = 0; c < channels; ++c) out[i * size_t(channels) + size_t(c)] = v[i * 4 + size_t(c)];
  return out;
}

}  // namespace merian::render
