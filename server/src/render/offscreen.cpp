#include "offscreen.h"

#include <functional>

namespace merian::render {

Result<std::unique_ptr<Offscreen>> Offscreen::create(const PassGraph& graph) {
  using R = Result<std::unique_ptr<Offscreen>>;
  const int attribs[] = {OSMESA_FORMAT, OSMESA_RGBA,  OSMESA_DEPTH_BITS, 0, OSMESA_STENCIL_BITS, 0,
                         OSMESA_ACCUM_BITS, 0, OSMESA_PROFILE, OSMESA_CORE_PROFILE,
                         OSMESA_CONTEXT_MAJOR_VERSION, 4, OSMESA_CONTEXT_MINOR_VERSION, 5, 0};
  std::unique_ptr<Offscreen> o(new Offscreen());
  OSMesaContext ctx = OSMesaCreateContextAttribs(attribs, nullptr);
  if (!ctx) return R::failure("OSMesa: cannot create a 4.5 core context");
  o->ctx_ = ctx;
  auto bound = o->bind(16, 16);
  if (!bound.ok()) return R::failure(bound.errors[0]);
  auto runner = PassRunner::create(graph);
  o->unbind();
  if (!runner.ok()) return R::failure(runner.errors[0]);
  o->runner_ = std::move(*runner.value);
  return R::success(std::move(o));
}

Offscreen::~Offscreen() {
  runner_.reset();
  if (ctx_) OSMesaDestroyContext(static_cast<OSMesaContext>(ctx_));  // frees every GL object of the context
}

Result<bool> Offscreen::bind(int width, int height) {
  if (width < 1 || height < 1 || width > 8192 || height > 8192)
    return Result<bool>::failure("image size " + std::to_string(width) + "x" + std::to_string(height) +
                                 " outside 1..8192");
  buffer_.resize(size_t(width) * size_t(height) * 4);
  width_ = width;
  height_ = height;
  if (!OSMesaMakeCurrent(static_cast<OSMesaContext>(ctx_), buffer_.data(), GL_UNSIGNED_BYTE, width, height))
    return Result<bool>::failure("OSMesa: cannot make the context current");
  OSMesaPixelStore(OSMESA_Y_UP, 0);  // row 0 of buffer_ is the top of the picture
  return Result<bool>::success(true);
}

void Offscreen::unbind() { OSMesaMakeCurrent(nullptr, nullptr, 0, 0, 0); }

Result<const GpuMesh*> Offscreen::mesh(const std::string& key, const std::function<Result<MeshData>()>& load) {
  using R = Result<const GpuMesh*>;
  auto it = index_.find(key);
  if (it != index_.end()) {
    lru_.splice(lru_.begin(), lru_, it->second);
    return R::success(&it->second->second);
  }
  auto data = load();
  if (!data.ok()) {
    R r;
    r.errors = data.errors;
    return r;
  }
  GpuMesh g = upload_mesh(*data.value);
  lru_.emplace_front(key, g);
  index_[key] = lru_.begin();
  cached_bytes_ += g.bytes;
  return R::success(&lru_.front().second);
}

void Offscreen::trim(size_t keep) {
  while (cached_bytes_ > cache_capacity && lru_.size() > keep) {
    auto& last = lru_.back();
    cached_bytes_ -= last.second.bytes;
    last.second.release();
    index_.erase(last.first);
    lru_.pop_back();
  }
}

Result<std::vector<uint8_t>> Offscreen::render(const std::vector<Drawable>& drawables, const FrameCamera& camera,
                                               const nlohmann::json& style) {
  using R = Result<std::vector<uint8_t>>;
  if (camera.width != width_ || camera.height != height_) return R::failure("render: camera size differs from bind()");
  auto r = runner_->render(drawables, camera, style);
  if (!r.ok()) return R::failure(r.errors[0]);
  glFinish();
  return R::success(buffer_);
}

}  // namespace merian::render
