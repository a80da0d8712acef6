// create_renderer(): a pool of OSMesa contexts (one per core, each used by one
// thread at a time) over a shared, cached tileset tree.
#include "thumbnail.h"

#include <condition_variable>
#include <filesystem>
#include <mutex>
#include <optional>
#include <thread>

#include "offscreen.h"
#include "png.h"
#include "style.h"
#include "tile_mesh.h"
#include "tileset.h"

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

class OsmesaRenderer final : public Renderer {
 public:
  explicit OsmesaRenderer(PassGraph graph, size_t max_contexts) : graph_(std::move(graph)), max_(max_contexts) {}

  Result<std::vector<uint8_t>> render_png(const ThumbnailRequest& req) override {
    auto rgba = render_rgba(req);
    if (!rgba.ok()) return rgba;
    auto png = Result<std::vector<uint8_t>>::success(encode_png(*rgba.value, req.width, req.height));
    png.warnings = std::move(rgba.warnings);
    return png;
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
    FrameCamera cam = req.use_bbox ? make_bbox_camera(req.bbox, req.camera.fov, tiles.root_transform, req.width, req.height, &tiles.ground)
                                   : make_camera(req.camera, tiles.root_transform, req.width, req.height);
    cam.scene_radius = tiles.nodes.empty() ? 0 : box_radius(tiles.nodes[0]);
    // The style's max_sse when it has one (the viewer's rule), else the request's.
    const double max_sse = req.style.contains("max_sse") ? req.style["max_sse"].get<double>() : req.max_sse;
    const std::vector<int> selected = select_tiles(tiles, cam, max_sse).selected;

    Lease lease(*this);
    if (!lease.ctx) return R::failure(lease.error);
    Offscreen& o = *lease.ctx;
    auto bound = o.bind(req.width, req.height);
    if (!bound.ok()) return R::failure(bound.errors[0]);
    std::vector<Drawable> drawables;
    R result;
    // The feature style (docs/styling.md; validate_style refused a malformed one): its
    // attributes are part of a mesh, so a mesh is cached per tile file and feature style.
    std::optional<style::FeatureStyle> features;
    std::string features_key;
    if (req.style.contains("features")) {
      features = style::compile_feature_style(req.style["features"], req.style.value("name", "")).style;
      features_key = "|features " + std::to_string(std::hash<std::string>{}(req.style["features"].dump()));
    }
    for (int i : selected) {
      const TileNode& n = tiles.nodes[size_t(i)];
      // Mesh and shadow volume are cached apart but come from one decode of the
      // file, done only if either is missing.
      const std::string key = file_key(n.content);
      std::optional<Result<TileMeshes>> decoded;
      auto part = [&](MeshData TileMeshes::*which) {
        if (!decoded) {
          decoded = load_tile_meshes(n.content, features ? &*features : nullptr);
          for (auto& w : decoded->warnings) result.warnings.push_back(w);
        }
        if (!decoded->ok()) return Result<MeshData>::failure(decoded->errors[0]);
        return Result<MeshData>::success(std::move((*decoded->value).*which));
      };
      auto mesh = o.mesh(key + features_key, [&] { return part(&TileMeshes::mesh); });
      if (!mesh.ok()) {
        result.errors = mesh.errors;
        break;
      }
      auto shadow = o.mesh(key + "|shadow", [&] { return part(&TileMeshes::shadow); });
      if (!shadow.ok()) {
        result.errors = shadow.errors;
        break;
      }
      drawables.push_back({*mesh.value, n.transform * y_up_to_z_up(), *shadow.value});
    }
    if (result.errors.empty()) {
      auto warnings = std::move(result.warnings);
      result = o.render(drawables, cam, req.style);
      result.warnings.insert(result.warnings.begin(), warnings.begin(), warnings.end());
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
