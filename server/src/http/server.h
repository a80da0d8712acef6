// The merian-server application: routes (URL layout in docs/server.md), served
// roots, styles, and the one shared thumbnail renderer.
#pragma once
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <mutex>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include <httplib.h>
#include <nlohmann/json.hpp>

#include "merian/exit_codes.h"
#include "http/options.h"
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
  int in_flight() const { return in_flight_.load(); }

 private:
  App() = default;
  void install_routes();
  void handle_get(const httplib::Request& req, httplib::Response& res);
  void handle_thumbnail(const httplib::Request& req, httplib::Response& res);
  void handle_healthz(httplib::Response& res);

  ServerOptions options_;
  httplib::Server http_;
  StaticFiles files_;
  std::vector<StaticRoot> tilesets_;                     // name = tileset name
  std::vector<std::pair<std::string, StaticRoot>> mounts_;  // URL prefix, root; longest first
  std::optional<StaticRoot> client_, shaders_, styles_root_, draco_;
  std::map<std::string, nlohmann::json> styles_;  // parsed config/styles/*.json by name
  std::string default_style_;
  std::unique_ptr<render::Renderer> renderer_;
  std::string renderer_error_;
  ThumbnailLimits limits_;
  std::atomic<int> in_flight_{0};
  // Render slots: a counting gate with a bounded queue (see --thumbnail-concurrency).
  std::mutex render_mutex_;
  std::condition_variable render_cv_;
  int render_free_ = 1;
  int render_waiting_ = 0;
  std::chrono::steady_clock::time_point started_ = std::chrono::steady_clock::now();
};

}  // namespace merian::server
