// The merian-server application: routes (URL layout in docs/server.md), served
// roots, styles, the render queue in front of the one shared thumbnail renderer,
// and /metrics. The HTTP/1.1 core underneath is http_server.h.
#pragma once
#include <atomic>
#include <chrono>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "http/byte_lru.h"
#include "http/http_server.h"
#include "http/metrics.h"
#include "merian/exit_codes.h"
#include "http/options.h"
#include "http/render_queue.h"
#include "http/static_files.h"
#include "http/thumbnail_params.h"
#include "merian/result.h"

namespace merian::render {
class Renderer;
}

namespace merian::server {

class App {
 public:
  // Checks the served directories, loads the styles, creates the renderer. A
  // renderer that cannot be created is a warning: tiles are still served and
  // /thumbnail.png answers 503 with the reason.
  static Result<std::unique_ptr<App>> create(const ServerOptions& options, ExitCode* failure_code = nullptr);
  ~App();

  // Binds host:port (port 0: an ephemeral one); returns the port, -1 on failure.
  int bind();
  // Serves until stop(); returns false if the server could not run.
  bool listen();
  void stop();
  // Requests being handled right now (idle keep-alive connections don't count).
  int in_flight() const { return http_->in_flight(); }

 private:
  App() = default;
  void handle(Request& req, Reply reply);
  Response handle_get(const Request& req);
  void handle_thumbnail(const Request& req, Reply reply);
  Response handle_healthz();
  Response handle_metrics();
  void observe(const Exchange& x);

  ServerOptions options_;
  std::unique_ptr<HttpServer> http_;
  StaticFiles files_;
  std::vector<StaticRoot> tilesets_;                        // name = tileset name
  std::vector<std::pair<std::string, StaticRoot>> mounts_;  // URL prefix, root; longest first
  std::optional<StaticRoot> client_, shaders_, styles_root_, draco_;
  std::map<std::string, nlohmann::json> styles_;  // parsed config/styles/*.json by name
  std::string default_style_;
  std::unique_ptr<render::Renderer> renderer_;
  std::string renderer_error_;
  ThumbnailLimits limits_;
  std::unique_ptr<ByteLru> thumbnails_;  // rendered PNGs by canonical request
  std::atomic<uint64_t> thumb_hits_{0}, thumb_misses_{0}, thumb_not_modified_{0}, thumb_rejected_{0};
  Metrics metrics_;
  std::chrono::steady_clock::time_point started_ = std::chrono::steady_clock::now();
  // Last: destroyed first, so a running render job never outlives what it uses.
  std::unique_ptr<RenderQueue> renders_;
};

}  // namespace merian::server
