// create_renderer(): a pool of OSMesa contexts (one per core, each used by one
// thread at a time) over a shared, cached tileset tree.
#include "thumbnail.h"

#include <condition_variable>
#include <filesystem>
#include <mutex>
#include <thread>

#include "offscreen.h"
#include "png.h"
#include "style.h"
#include "tileset.h"
#ifdef MERIAN_HAVE_TILES_IO
#include "merian/tile_reader.h"
#endif

namespace merian::render {
namespace {

namespace fs = std::filesystem;

std::string file_key(const std::string& path) {
  std::error_code ec;
  auto size = fs::file_size(path, ec);
  auto time = fs::last_write_time(path, ec);
  return path + "|" + std::to_string(ec ? 0 : size) + "|" +
         std::to_string(ec ? 0 : time.time_since_epoch().count());
}

#ifdef MERIAN_HAVE_TILES_IO
// MERIAN_npr_edges → the "edges" pass instance layout of MeshData::edges.
void append_edges(const DecodedPrimitive& p, std::vector<float>& out) {
  const size_t n = p.edge_info.size();
  out.reserve(out.size() + 13 * n);
  for (size_t e = 0; e < n; ++e) {
    const float* a = &p.positions[3 * p.edge_lines[2 * e]];
    const float* b = &p.positions[3 * p.edge_lines[2 * e + 1]];
    out.insert(out.end(), a, a + 3);
    out.insert(out.end(), b, b + 3);
    out.insert(out.end(), &p.edge_normals[6 * e], &p.edge_normals[6 * e] + 6);
    out.push_back(float(p.edge_info[e]));
  }
}
#endif

// The tile's drawn primitives, or (shadow) its MERIAN_shadow_volume primitive.
Result<MeshData> load_tile_mesh(const std::string& path, bool shadow = false) {
#ifdef MERIAN_HAVE_TILES_IO
  auto tile = read_glb_file(path);
  if (!tile.ok()) {
    Result<MeshData> r;
    r.errors = tile.errors;
    if (r.errors.empty()) r.errors.push_back(path + ": cannot decode");
    return r;
  }
  MeshData m;
  std::vector<DecodedPrimitive> prims = tile.value->primitives;
  if (shadow) prims = {tile.value->shadow_volume};
  for (const auto& p : prims) {
    const uint32_t base = uint32_t(m.positions.size() / 3);
    const size_t n = p.positions.size() / 3;
    if (p.normals.size() != n * 3 || (!p.feature_ids.empty() && p.feature_ids.size() != n))
      return Result<MeshData>::failure(path + ": primitive attributes of different lengths");
    m.positions.insert(m.positions.end(), p.positions.begin(), p.positions.end());
    m.normals.insert(m.normals.end(), p.normals.begin(), p.normals.end());
    for (uint32_t f : p.feature_ids) m.feature_ids.push_back(float(f));
    if (p.feature_ids.empty()) m.feature_ids.resize(m.positions.size() / 3, 0.0f);
    for (uint32_t i : p.indices) {
      if (i >= n) return Result<MeshData>::failure(path + ": index " + std::to_string(i) + " out of range");
      m.indices.push_back(base + i);
    }
    append_edges(p, m.edges);
  }
  return Result<MeshData>::success(std::move(m));
#else
  return Result<MeshData>::failure(path + ": built without merian_tiles_io, cannot decode tiles");
#endif
}

class OsmesaRenderer final : public Renderer {
 public:
  explicit OsmesaRenderer(PassGraph graph, size_t max_contexts) : graph_(std::move(graph)), max_(max_contexts) {}

  Result<std::vector<uint8_t>> render_png(const ThumbnailRequest& req) override {
    auto rgba = render_rgba(req);
    if (!rgba.ok()) return rgba;
    return Result<std::vector<uint8_t>>::success(encode_png(*rgba.value, req.width, req.height));
  }

  Result<std::vector<uint8_t>> render_rgba(const ThumbnailRequest& req) override {
    using R = Result<std::vector<uint8_t>>;
    auto errors = validate_style(req.style);
    if (!errors.empty()) {
      R r;
      r.errors = errors;
      return r;
    }
    auto ts = tileset(req.tileset_dir);
    if (!ts.ok()) { R r; r.errors = ts.errors; return r; }
    const Tileset& tiles = **ts.value;
    FrameCamera cam = req.use_bbox ? make_bbox_camera(req.bbox, req.camera.fov, tiles.root_transform, req.width, req.height)
                                   : make_camera(req.camera, tiles.root_transform, req.width, req.height);
    // The style's max_sse when it has one (the viewer's rule), else the request's.
    const double max_sse = req.style.contains("max_sse") ? req.style["max_sse"].get<double>() : req.max_sse;
    const std::vector<int> selected = select_tiles(tiles, cam, max_sse);

    Lease lease(*this);
    if (!lease.ctx) return R::failure(lease.error);
    Offscreen& o = *lease.ctx;
    auto bound = o.bind(req.width, req.height);
    if (!bound.ok()) return R::failure(bound.errors[0]);
    std::vector<Drawable> drawables;
    R result;
    for (int i : selected) {
      const TileNode& n = tiles.nodes[size_t(i)];
      auto mesh = o.mesh(file_key(n.content), [&] { return load_tile_mesh(n.content); });
      if (!mesh.ok()) {
        result.errors = mesh.errors;
        break;
      }
      auto shadow = o.mesh(file_key(n.content) + "|shadow", [&] { return load_tile_mesh(n.content, true); });
      if (!shadow.ok()) {
        result.errors = shadow.errors;
        break;
      }
      drawables.push_back({*mesh.value, n.transform * y_up_to_z_up(), *shadow.value});
    }
    if (result.errors.empty()) {
      result = o.render(drawables, cam, req.style);
      o.trim(2 * drawables.size());  // each drawable: its mesh and its shadow volume
    }
    o.unbind();
    return result;
  }

  // Creates the first context (compiling every shader) and puts it in the pool.
  Result<bool> warm() {
    auto made = Offscreen::create(graph_);
    if (!made.ok()) return Result<bool>::failure(made.errors[0]);
    std::lock_guard lock(mutex_);
    all_.push_back(std::move(*made.value));
    free_.push_back(all_.back().get());
    return Result<bool>::success(true);
  }

 private:
  // Holds one context of the pool for the duration of a request.
  struct Lease {
    OsmesaRenderer& r;
    Offscreen* ctx = nullptr;
    std::string error;
    explicit Lease(OsmesaRenderer& owner) : r(owner) {
      std::unique_lock lock(r.mutex_);
      r.cv_.wait(lock, [&] { return !r.free_.empty() || r.all_.size() < r.max_; });
      if (!r.free_.empty()) {
        ctx = r.free_.back();
        r.free_.pop_back();
        return;
      }
      auto made = Offscreen::create(r.graph_);
      if (!made.ok()) {
        error = made.errors[0];
        return;
      }
      r.all_.push_back(std::move(*made.value));
      ctx = r.all_.back().get();
    }
    ~Lease() {
      if (!ctx) return;
      std::lock_guard lock(r.mutex_);
      r.free_.push_back(ctx);
      r.cv_.notify_one();
    }
  };

  Result<std::shared_ptr<const Tileset>> tileset(const std::string& dir) {
    using R = Result<std::shared_ptr<const Tileset>>;
    const std::string key = file_key(dir + "/tileset.json");
    {
      std::lock_guard lock(mutex_);
      auto it = tilesets_.find(dir);
      if (it != tilesets_.end() && it->second.first == key) return R::success(it->second.second);
    }
    auto loaded = load_tileset(dir);
    if (!loaded.ok()) { R r; r.errors = loaded.errors; return r; }
    auto shared = std::make_shared<const Tileset>(std::move(*loaded.value));
    std::lock_guard lock(mutex_);
    tilesets_[dir] = {key, shared};
    return R::success(shared);
  }

  PassGraph graph_;
  size_t max_;
  std::mutex mutex_;
  std::condition_variable cv_;
  std::vector<std::unique_ptr<Offscreen>> all_;
  std::vector<Offscreen*> free_;
  std::map<std::string, std::pair<std::string, std::shared_ptr<const Tileset>>> tilesets_;
};

}  // namespace

Result<std::unique_ptr<Renderer>> create_renderer(const std::string& shader_dir) {
  using R = Result<std::unique_ptr<Renderer>>;
  auto graph = load_pass_graph(shader_dir);
  if (!graph.ok()) return R::failure(graph.errors[0]);
  const size_t contexts = std::max(1u, std::min(4u, std::thread::hardware_concurrency()));
  auto r = std::make_unique<OsmesaRenderer>(std::move(*graph.value), contexts);
  // Compile the shaders now, so that a broken shader fails at start-up, not on
  // the first request.
  auto warm = r->warm();
  if (!warm.ok()) return R::failure(warm.errors[0]);
  return R::success(std::move(r));
}

}  // namespace merian::render
