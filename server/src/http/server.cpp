#include "http/server.h"

#include <algorithm>
#include <fstream>
#include <iostream>
#include <system_error>
#include <thread>

#include <netinet/in.h>
#include <netinet/tcp.h>
#include <sys/socket.h>

#include "http/http_util.h"
#include "http/paths.h"
#include "render/thumbnail.h"
#ifdef MERIAN_HAVE_RENDER
#include "render/style.h"
#endif

namespace fs = std::filesystem;

namespace merian::server {
namespace {

bool starts_with(std::string_view s, std::string_view prefix) { return s.substr(0, prefix.size()) == prefix; }

std::string join(const std::vector<std::string>& v) {
  std::string out;
  for (auto& s : v) out += (out.empty() ? "" : ", ") + s;
  return out.empty() ? "none" : out;
}

}  // namespace

App::~App() = default;

Result<std::unique_ptr<App>> App::create(const ServerOptions& options, ExitCode* failure_code) {
  auto fail = [&](std::string why) {
    if (failure_code) *failure_code = kExitPaths;
    return Result<std::unique_ptr<App>>::failure(std::move(why));
  };
  std::unique_ptr<App> app(new App());
  app->options_ = options;
  Result<std::unique_ptr<App>> out;
  std::error_code ec;

  auto canonical_dir = [&](const fs::path& p, fs::path& real) {
    if (!fs::is_directory(p, ec)) return false;
    real = fs::canonical(p, ec);
    return !ec;
  };

  const std::string tiles_cc = "public, max-age=" + std::to_string(options.tiles_max_age);
  for (auto& [name, dir] : options.tilesets) {
    fs::path real;
    if (!canonical_dir(dir, real)) return fail("tileset '" + name + "': " + dir.string() + " is not a directory");
    if (!fs::exists(real / "tileset.json", ec))
      out.warnings.push_back("tileset '" + name + "': no tileset.json in " + real.string());
    // tileset.json and report.json change when the tiler reruns: revalidate them;
    // tile content is named by position and long-cached.
    app->tilesets_.push_back(StaticRoot{name, real, false, "no-cache", tiles_cc});
  }
  for (auto& [prefix, dir] : options.mounts) {
    fs::path real;
    if (!canonical_dir(dir, real)) return fail("mount '" + prefix + "': " + dir.string() + " is not a directory");
    app->mounts_.emplace_back(prefix, StaticRoot{prefix, real, true, "no-cache", ""});
  }
  std::sort(app->mounts_.begin(), app->mounts_.end(),
            [](auto& a, auto& b) { return a.first.size() > b.first.size(); });

  auto optional_root = [&](const char* what, const fs::path& dir, bool index, const std::string& cc,
                           std::optional<StaticRoot>& slot) {
    fs::path real;
    if (canonical_dir(dir, real)) slot = StaticRoot{what, real, index, cc, ""};
    else out.warnings.push_back(std::string(what) + " directory " + dir.string() + " missing: not served");
  };
  optional_root("client", options.client_dir, true, "no-cache", app->client_);
  optional_root("shaders", options.shaders_dir, false, "no-cache", app->shaders_);
  optional_root("styles", options.styles_dir, false, "no-cache", app->styles_root_);
  optional_root("draco3d", options.draco_dir, false, "public, max-age=86400", app->draco_);

  // Styles for thumbnails: parsed once; an unparsable one is reported and left out.
  if (app->styles_root_) {
    std::vector<fs::path> files;
    for (auto& e : fs::directory_iterator(app->styles_root_->dir, ec))
      if (e.path().extension() == ".json") files.push_back(e.path());
    std::sort(files.begin(), files.end());
    for (auto& f : files) {
      std::ifstream in(f);
      auto j = nlohmann::json::parse(in, nullptr, false);
      if (j.is_discarded() || !j.is_object()) {
        out.warnings.push_back("style " + f.string() + ": not a JSON object, left out");
        continue;
      }
#ifdef MERIAN_HAVE_RENDER
      // The renderer's own rules (config/styles/README.md): a style it would refuse
      // is refused here, once, rather than on every thumbnail request.
      if (auto problems = render::validate_style(j); !problems.empty()) {
        out.warnings.push_back("style " + f.string() + " left out: " + join(problems));
        continue;
      }
#endif
      app->styles_[f.stem().string()] = std::move(j);
    }
  }
  if (!options.default_style.empty()) {
    if (!app->styles_.count(options.default_style))
      out.warnings.push_back("default style '" + options.default_style + "' not found");
    app->default_style_ = options.default_style;
  } else if (app->styles_.count("default")) {
    app->default_style_ = "default";
  } else if (!app->styles_.empty()) {
    app->default_style_ = app->styles_.begin()->first;
  }

  app->render_free_ = options.thumbnail_concurrency > 0
                          ? options.thumbnail_concurrency
                          : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  app->limits_ = ThumbnailLimits{options.thumbnail_default_size, options.thumbnail_min_size,
                                 options.thumbnail_max_size, options.thumbnail_max_pixels};
#ifdef MERIAN_HAVE_RENDER
  auto renderer = render::create_renderer(options.shaders_dir.string());
  if (renderer.ok()) {
    app->renderer_ = std::move(*renderer.value);
  } else {
    app->renderer_error_ = "renderer unavailable: " + join(renderer.errors);
    out.warnings.push_back(app->renderer_error_);
  }
  for (auto& w : renderer.warnings) out.warnings.push_back("renderer: " + w);
#else
  app->renderer_error_ = "this merian-server was built without the thumbnail renderer";
#endif

  app->install_routes();
  out.value = std::move(app);
  return out;
}

void App::install_routes() {
  int threads = options_.threads > 0 ? options_.threads
                                     : static_cast<int>(std::max(16u, 2 * std::thread::hardware_concurrency()));
  http_.new_task_queue = [threads] { return new httplib::ThreadPool(static_cast<size_t>(threads)); };
  // Keep-alive for many requests per connection (the library's default is 5).
  http_.set_keep_alive_max_count(100000);
  http_.set_keep_alive_timeout(5);
  http_.set_payload_max_length(1 << 20);  // nothing here takes a body
  // The library's default adds SO_REUSEPORT, which lets a second server bind a port
  // that is in use and silently share its connections: keep SO_REUSEADDR only.
  // TCP_NODELAY (inherited by accepted sockets): headers and body go out in two
  // writes, and Nagle plus the peer's delayed ACK would add ~40 ms to each response.
  http_.set_tcp_nodelay(true);
  http_.set_socket_options([](socket_t sock) {
    int yes = 1;
    setsockopt(sock, SOL_SOCKET, SO_REUSEADDR, reinterpret_cast<const void*>(&yes), sizeof(yes));
    setsockopt(sock, IPPROTO_TCP, TCP_NODELAY, reinterpret_cast<const void*>(&yes), sizeof(yes));
  });
  http_.set_default_headers({{"Access-Control-Allow-Origin", "*"},
                             {"Access-Control-Expose-Headers", "ETag, Content-Length, Content-Encoding"}});

  http_.Get("/.*", [this](const httplib::Request& req, httplib::Response& res) { handle_get(req, res); });
  http_.Options(".*", [](const httplib::Request& req, httplib::Response& res) {
    // CORS preflight (Fetch standard): GET/HEAD only, any requested header.
    res.status = 204;
    res.set_header("Access-Control-Allow-Methods", "GET, HEAD, OPTIONS");
    std::string asked = req.get_header_value("Access-Control-Request-Headers");
    res.set_header("Access-Control-Allow-Headers", asked.empty() ? "*" : asked);
    res.set_header("Access-Control-Max-Age", "86400");
    res.set_header("Allow", "GET, HEAD, OPTIONS");
  });
  auto not_allowed = [](const httplib::Request& req, httplib::Response& res) {
    res.set_header("Allow", "GET, HEAD, OPTIONS");
    send_error(res, 405, req.method + " is not supported; use GET");
  };
  http_.Post(".*", not_allowed);
  http_.Put(".*", not_allowed);
  http_.Patch(".*", not_allowed);
  http_.Delete(".*", not_allowed);

  // Errors the library itself produces (no route, bad request line) get JSON too.
  http_.set_error_handler([](const httplib::Request& req, httplib::Response& res) {
    if (res.body.empty() && !res.content_provider_)
      send_error(res, res.status, res.status == 404 ? "no route for " + req.path : "request rejected");
  });
  http_.set_exception_handler([](const httplib::Request&, httplib::Response& res, std::exception_ptr ep) {
    std::string what = "unknown exception";
    try {
      if (ep) std::rethrow_exception(ep);
    } catch (const std::exception& e) {
      what = e.what();
    } catch (...) {
    }
    send_error(res, 500, what);
  });
  // In-flight count: routing starts a request, the logger (called once the response
  // is written) ends it. Requests the library rejects before routing reach only the
  // logger; a per-thread flag (one thread serves a request start to end) keeps the
  // count balanced.
  static thread_local bool counted = false;
  http_.set_pre_routing_handler([this](const httplib::Request&, httplib::Response&) {
    if (!counted) {
      counted = true;
      ++in_flight_;
    }
    return httplib::Server::HandlerResponse::Unhandled;
  });
  http_.set_logger([this](const httplib::Request& req, const httplib::Response& res) {
    if (counted) {
      counted = false;
      --in_flight_;
    }
    if (options_.access_log)
      std::cerr << req.remote_addr << " " << req.method << " " << req.target << " " << res.status << "\n";
  });
}

void App::handle_get(const httplib::Request& req, httplib::Response& res) {
  std::string_view raw(req.target);
  raw = raw.substr(0, raw.find('?'));
  if (raw.empty() || raw[0] != '/') {
    send_error(res, 400, "request target must be an absolute path");
    return;
  }
  if (auto why = check_raw_target(raw); !why.empty()) {
    send_error(res, 400, why);
    return;
  }
  const std::string& path = req.path;  // percent-decoded by the library
  if (path.find('\0') != std::string::npos) {
    send_error(res, 400, "NUL in path");
    return;
  }

  if (path == "/healthz") return handle_healthz(res);
  if (path == "/thumbnail.png") return handle_thumbnail(req, res);

  if (path == "/tilesets" || path == "/tilesets/") {
    nlohmann::json names = nlohmann::json::array();
    for (auto& t : tilesets_) names.push_back(t.name);
    res.set_header("Cache-Control", "no-cache");
    return send_json(res, 200, {{"tilesets", names}});
  }
  if (starts_with(path, "/tilesets/")) {
    std::string_view rest = std::string_view(path).substr(10);
    auto slash = rest.find('/');
    std::string name(rest.substr(0, slash));
    auto it = std::find_if(tilesets_.begin(), tilesets_.end(), [&](auto& t) { return t.name == name; });
    if (it == tilesets_.end()) return send_error(res, 404, "unknown tileset '" + name + "'");
    if (slash == std::string_view::npos) return send_error(res, 404, "no file named in " + path);
    return files_.serve(req, res, *it, rest.substr(slash + 1));
  }
  if (path == "/styles" || path == "/styles/") {
    nlohmann::json names = nlohmann::json::array();
    for (auto& [n, s] : styles_) names.push_back(n);
    res.set_header("Cache-Control", "no-cache");
    return send_json(res, 200, {{"styles", names}, {"default", default_style_}});
  }
  struct Fixed {
    const char* prefix;
    std::optional<StaticRoot>* root;
  };
  for (auto [prefix, root] : {Fixed{"/shaders/", &shaders_}, Fixed{"/styles/", &styles_root_},
                              Fixed{"/vendor/draco3d/", &draco_}}) {
    if (!starts_with(path, prefix)) continue;
    if (!*root) return send_error(res, 404, std::string(prefix) + " is not served (directory missing)");
    return files_.serve(req, res, **root, std::string_view(path).substr(std::string_view(prefix).size()));
  }
  for (auto& [prefix, root] : mounts_) {
    if (path == prefix || (starts_with(path, prefix) && path[prefix.size()] == '/'))
      return files_.serve(req, res, root, std::string_view(path).substr(prefix.size()));
  }
  if (!client_) return send_error(res, 404, "the client is not served (directory missing)");
  files_.serve(req, res, *client_, std::string_view(path).substr(1));
}

void App::handle_healthz(httplib::Response& res) {
  nlohmann::json names = nlohmann::json::array();
  for (auto& t : tilesets_) names.push_back(t.name);
  nlohmann::json styles = nlohmann::json::array();
  for (auto& [n, s] : styles_) styles.push_back(n);
  auto uptime = std::chrono::duration<double>(std::chrono::steady_clock::now() - started_).count();
  nlohmann::json body = {{"status", "ok"},
                         {"version", MERIAN_VERSION},
                         {"tilesets", names},
                         {"styles", styles},
                         {"thumbnails", renderer_ != nullptr},
                         {"uptime_s", uptime}};
  if (!renderer_) body["thumbnails_reason"] = renderer_error_;
  res.set_header("Cache-Control", "no-store");
  send_json(res, 200, body);
}

void App::handle_thumbnail(const httplib::Request& req, httplib::Response& res) {
  auto parsed = parse_thumbnail_params(req.params, limits_);
  if (auto* e = std::get_if<ParamError>(&parsed)) return send_error(res, 400, e->reason);
  auto& q = std::get<ThumbnailQuery>(parsed);

  auto ts = std::find_if(tilesets_.begin(), tilesets_.end(), [&](auto& t) { return t.name == q.tileset; });
  if (ts == tilesets_.end()) {
    std::vector<std::string> names;
    for (auto& t : tilesets_) names.push_back(t.name);
    return send_error(res, 404, "unknown tileset '" + q.tileset + "' (served: " + join(names) + ")");
  }
  std::string style = q.style.empty() ? default_style_ : q.style;
  auto st = styles_.find(style);
  if (st == styles_.end()) {
    std::vector<std::string> names;
    for (auto& [n, s] : styles_) names.push_back(n);
    return send_error(res, 400, (style.empty() ? std::string("no style configured") : "unknown style '" + style + "'") +
                                    " (available: " + join(names) + ")");
  }
  if (!renderer_) return send_error(res, 503, renderer_error_);

  render::ThumbnailRequest rq;
  rq.tileset_dir = ts->dir.string();
  rq.use_bbox = q.use_bbox;
  std::copy(std::begin(q.bbox), std::end(q.bbox), std::begin(rq.bbox));
  rq.camera = q.camera;
  rq.width = q.width;
  rq.height = q.height;
  rq.style = st->second;
  rq.max_sse = options_.thumbnail_max_sse;
  if (q.sun_time) {
    // The sun over the middle of the view; the root frame's axes are the local
    // ENU's to well under 0.1° over a city (docs/rendering.md).
    SunPlace place;
    place.lon = q.use_bbox ? (q.bbox[0] + q.bbox[2]) / 2 : q.camera.lon;
    place.lat = q.use_bbox ? (q.bbox[1] + q.bbox[3]) / 2 : q.camera.lat;
    SunPosition sun = sun_position(*q.sun_time, place);
    if (sun.elevation <= 0)
      return send_error(res, 400, "the sun is below the horizon at that time and place (elevation " +
                                      std::to_string(sun.elevation) + "°)");
    auto d = sun_direction_enu(sun.azimuth, sun.elevation);
    rq.style["light"]["direction"] = {d[0], d[1], d[2]};
  }
  {
    std::unique_lock lock(render_mutex_);
    if (render_free_ == 0 && render_waiting_ >= options_.thumbnail_queue) {
      res.set_header("Retry-After", "1");
      return send_error(res, 503, "thumbnail queue full (" + std::to_string(render_waiting_) + " waiting)");
    }
    ++render_waiting_;
    render_cv_.wait(lock, [this] { return render_free_ > 0; });
    --render_waiting_;
    --render_free_;
  }
  struct Release {
    App* app;
    ~Release() {
      {
        std::lock_guard lock(app->render_mutex_);
        ++app->render_free_;
      }
      app->render_cv_.notify_one();
    }
  } release{this};
  auto png = renderer_->render_png(rq);
  if (!png.ok()) return send_error(res, 500, "render failed: " + join(png.errors));

  auto body = std::make_shared<const std::string>(png.value->begin(), png.value->end());
  std::string etag = "\"" + hex64(fnv1a64(*body)) + "\"";
  res.set_header("ETag", etag);
  res.set_header("Cache-Control", "public, max-age=" + std::to_string(options_.thumbnail_max_age));
  if (req.has_header("If-None-Match") && etag_matches(req.get_header_value("If-None-Match"), etag)) {
    res.status = 304;
    return;
  }
  send_bytes(res, 200, body, "image/png");
}

int App::bind() {
  if (options_.port == 0) return http_.bind_to_any_port(options_.host);
  return http_.bind_to_port(options_.host, options_.port) ? options_.port : -1;
}

bool App::listen() { return http_.listen_after_bind(); }

void App::stop() { http_.stop(); }

}  // namespace merian::server
