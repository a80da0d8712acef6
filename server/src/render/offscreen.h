// One OSMesa context (llvmpipe, 4.5 core) with its pass runner and its own LRU
// cache of tiles uploaded to GL. Used by one thread at a time: the Renderer keeps
// a pool of these behind a mutex (thumbnail.cpp).
#pragma once
#include <cstdint>
#include <functional>
#include <list>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "pass_runner.h"

namespace merian::render {

class Offscreen {
 public:
  static Result<std::unique_ptr<Offscreen>> create(const PassGraph& graph);
  ~Offscreen();

  // Makes the context current in the calling thread with a width×height buffer.
  Result<bool> bind(int width, int height);
  void unbind();

  // A mesh from the cache, or load() + upload when absent; key names the source
  // (path + mtime + size), so a rewritten tile is loaded again.
  Result<const GpuMesh*> mesh(const std::string& key, const std::function<Result<MeshData>()>& load);

  // Evicts least recently used meshes above cache_capacity, keeping at least the
  // `keep` most recent (those of the frame just drawn). Call after render().
  void trim(size_t keep);

  // Renders and returns RGBA8, rows top-down (OSMESA_Y_UP = 0). Needs bind().
  Result<std::vector<uint8_t>> render(const std::vector<Drawable>& drawables, const FrameCamera& camera,
                                      const nlohmann::json& style);

  PassRunner& runner() { return *runner_; }
  size_t cached_bytes() const { return cached_bytes_; }
  size_t cache_capacity = size_t(256) << 20;

 private:
  Offscreen() = default;
  void* ctx_ = nullptr;  // OSMesaContext
  std::vector<uint8_t> buffer_;
  int width_ = 0, height_ = 0;
  std::unique_ptr<PassRunner> runner_;
  // LRU: most recently used at the front.
  std::list<std::pair<std::string, GpuMesh>> lru_;
  std::map<std::string, std::list<std::pair<std::string, GpuMesh>>::iterator> index_;
  size_t cached_bytes_ = 0;
};

}  // namespace merian::render
