#include "http/server.h"

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <system_error>
#include <thread>

#include <sys/stat.h>

#include "http/access_log.h"
#include "http/http_util.h"
#include "http/paths.h"
#include "render/style.h"
#include "render/thumbnail.h"

namespace fs = std::filesystem;

namespace merian::server {
namespace {

bool starts_with(std::string_view s, std::string_view prefix) { return s.substr(0, prefix.size()) == prefix; }

std::string join(const std::vector<std::string>& v) {
  std::string out;
  for (auto& s : v) out += (out.empty() ? "" : ", ") + s;
  return out.empty() ? "none" : out;
}

// Exact text of a double, for cache keys.
std::string exact(double x) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", x);
  return buf;
}

Response with_route(Response r, Route route) {
  r.route = route;
  return r;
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
    app->tilesets_.push_back(StaticRoot{name, real, false, "no-cache", tiles_cc, nullptr});
  }
  for (auto& [prefix, dir] : options.mounts) {
    fs::path real;
    if (!canonical_dir(dir, real)) return fail("mount '" + prefix + "': " + dir.string() + " is not a directory");
    app->mounts_.emplace_back(prefix, StaticRoot{prefix, real, true, "no-cache", "", nullptr});
  }
  std::sort(app->mounts_.begin(), app->mounts_.end(),
            [](auto& a, auto& b) { return a.first.size() > b.first.size(); });

  auto optional_root = [&](const char* what, const fs::path& dir, bool index, const std::string& cc,
                           std::optional<StaticRoot>& slot) {
    fs::path real;
    if (canonical_dir(dir, real)) slot = StaticRoot{what, real, index, cc, "", nullptr};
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
      // The renderer's own rules (config/styles/README.md): a style it would refuse
      // is refused here, once, rather than on every thumbnail request.
      if (auto problems = render::validate_style(j); !problems.empty()) {
        out.warnings.push_back("style " + f.string() + " left out: " + join(problems));
        continue;
      }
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

  for (auto& t : app->tilesets_) open_root(t);
  for (auto& [p, r] : app->mounts_) open_root(r);
  for (auto* r : {&app->client_, &app->shaders_, &app->styles_root_, &app->draco_})
    if (*r) open_root(**r);
  app->limits_ = ThumbnailLimits{options.thumbnail_default_size, options.thumbnail_min_size,
                                 options.thumbnail_max_size, options.thumbnail_max_pixels};
  auto renderer = render::create_renderer(options.shaders_dir.string());
  if (renderer.ok()) {
    app->renderer_ = std::move(*renderer.value);
  } else {
    app->renderer_error_ = "renderer unavailable: " + join(renderer.errors);
    out.warnings.push_back(app->renderer_error_);
  }
  for (auto& w : renderer.warnings) out.warnings.push_back("renderer: " + w);

  if (app->renderer_) {
    int workers = options.thumbnail_concurrency > 0
                      ? options.thumbnail_concurrency
                      : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
    app->renders_ = std::make_unique<RenderQueue>(workers, options.thumbnail_queue);
  }
  app->thumbnails_ = std::make_unique<ByteLru>(static_cast<size_t>(options.thumbnail_cache_mb) << 20);

  CoreOptions core;
  core.host = options.host;
  core.port = options.port;
  core.io_threads = options.threads;
  core.header_timeout_ms = options.header_timeout_ms;
  core.idle_timeout_ms = options.keep_alive_timeout_ms;
  core.send_timeout_ms = options.send_timeout_ms;
  core.max_connections = options.max_connections;
  core.default_headers = {{"Access-Control-Allow-Origin", "*"},
                          {"Access-Control-Expose-Headers", "ETag, Content-Length, Content-Encoding, Content-Range"}};
  App* raw = app.get();
  app->http_ = std::make_unique<HttpServer>(
      core, [raw](Request& req, Reply reply) { raw->handle(req, std::move(reply)); },
      [raw](const Exchange& x) { raw->observe(x); });
  out.value = std::move(app);
  return out;
}

void App::observe(const Exchange& x) {
  metrics_.record(x.route, x.status, x.seconds);
  if (options_.access_log) write_access_log(x);
}

void App::handle(Request& req, Reply reply) {
  if (req.method == "GET" || req.method == "HEAD") {
    if (req.path == "/thumbnail.png" && check_raw_target(req.raw_path).empty())
      return handle_thumbnail(req, std::move(reply));
    return reply.send(handle_get(req));
  }
  if (req.method == "OPTIONS") {
    // CORS preflight (Fetch standard): GET/HEAD only, any requested header.
    Response res;
    res.status = 204;
    res.set_header("Access-Control-Allow-Methods", "GET, HEAD, OPTIONS");
    const std::string* asked = req.header("access-control-request-headers");
    res.set_header("Access-Control-Allow-Headers", asked && !asked->empty() ? *asked : "*");
    res.set_header("Access-Control-Max-Age", "86400");
    res.set_header("Allow", "GET, HEAD, OPTIONS");
    return reply.send(std::move(res));
  }
  // Any other method, known or not: 405 with Allow, at once (RFC 9110 §15.5.6).
  Response res = error_response(405, escape_invalid_utf8(req.method) + " is not supported; use GET");
  res.set_header("Allow", "GET, HEAD, OPTIONS");
  reply.send(std::move(res));
}

Response App::handle_get(const Request& req) {
  std::string_view raw(req.raw_path);
  if (raw.empty() || raw[0] != '/') return error_response(400, "request target must be an absolute path");
  if (auto why = check_raw_target(raw); !why.empty()) return error_response(400, why);
  const std::string& path = req.path;  // decoded, valid UTF-8, no control characters

  if (path == "/healthz") return with_route(handle_healthz(), Route::kHealthz);
  if (path == "/metrics") return with_route(handle_metrics(), Route::kMetrics);

  if (path == "/tilesets" || path == "/tilesets/") {
    nlohmann::json names = nlohmann::json::array();
    for (auto& t : tilesets_) names.push_back(t.name);
    Response res = json_response(200, {{"tilesets", names}});
    res.set_header("Cache-Control", "no-cache");
    return with_route(std::move(res), Route::kTilesetList);
  }
  if (starts_with(path, "/tilesets/")) {
    std::string_view rest = std::string_view(path).substr(10);
    auto slash = rest.find('/');
    std::string name(rest.substr(0, slash));
    auto it = std::find_if(tilesets_.begin(), tilesets_.end(), [&](auto& t) { return t.name == name; });
    if (it == tilesets_.end()) return with_route(error_response(404, "unknown tileset '" + name + "'"), Route::kTileset);
    if (slash == std::string_view::npos) return with_route(error_response(404, "no file named in " + path), Route::kTileset);
    return with_route(files_.serve(req, *it, rest.substr(slash + 1)), Route::kTileset);
  }
  if (path == "/styles" || path == "/styles/") {
    nlohmann::json names = nlohmann::json::array();
    for (auto& [n, s] : styles_) names.push_back(n);
    Response res = json_response(200, {{"styles", names}, {"default", default_style_}});
    res.set_header("Cache-Control", "no-cache");
    return with_route(std::move(res), Route::kStyles);
  }
  struct Fixed {
    const char* prefix;
    std::optional<StaticRoot>* root;
    Route route;
  };
  for (auto [prefix, root, route] : {Fixed{"/shaders/", &shaders_, Route::kShaders},
                                     Fixed{"/styles/", &styles_root_, Route::kStyles},
                                     Fixed{"/vendor/draco3d/", &draco_, Route::kVendor}}) {
    if (!starts_with(path, prefix)) continue;
    if (!*root) return with_route(error_response(404, std::string(prefix) + " is not served (directory missing)"), route);
    return with_route(files_.serve(req, **root, std::string_view(path).substr(std::string_view(prefix).size())), route);
  }
  for (auto& [prefix, root] : mounts_) {
    if (path == prefix || (starts_with(path, prefix) && path[prefix.size()] == '/'))
      return with_route(files_.serve(req, root, std::string_view(path).substr(prefix.size())), Route::kMount);
  }
  if (!client_) return with_route(error_response(404, "the client is not served (directory missing)"), Route::kClient);
  return with_route(files_.serve(req, *client_, std::string_view(path).substr(1)), Route::kClient);
}

Response App::handle_healthz() {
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
  Response res = json_response(200, body);
  res.set_header("Cache-Control", "no-store");
  return res;
}

Response App::handle_metrics() {
  auto uptime = std::chrono::duration<double>(std::chrono::steady_clock::now() - started_).count();
  auto d = [](uint64_t v) { return static_cast<double>(v); };
  std::vector<Metrics::Sample> extra = {
      {"merian_uptime_seconds", "Seconds since the server started.", "gauge", uptime},
      {"merian_http_connections", "Open client connections.", "gauge", static_cast<double>(http_->connections())},
      {"merian_http_requests_in_flight", "Requests being handled or written.", "gauge",
       static_cast<double>(http_->in_flight())},
      {"merian_render_queue_depth", "Thumbnail renders waiting for a render thread.", "gauge",
       renders_ ? static_cast<double>(renders_->waiting()) : 0.0},
      {"merian_render_running", "Thumbnail renders running.", "gauge",
       renders_ ? static_cast<double>(renders_->running()) : 0.0},
      {"merian_render_queue_capacity", "Renders allowed to wait before 503.", "gauge",
       renders_ ? static_cast<double>(renders_->capacity()) : 0.0},
      {"merian_render_rejected_total", "Thumbnails answered 503 because the queue was full.", "counter",
       d(thumb_rejected_.load())},
      {"merian_thumbnail_cache_hits_total", "Thumbnails served from the render cache.", "counter",
       d(thumb_hits_.load())},
      {"merian_thumbnail_cache_misses_total", "Thumbnails that had to be rendered.", "counter",
       d(thumb_misses_.load())},
      {"merian_thumbnail_not_modified_total", "Thumbnail 304s (answered without rendering).", "counter",
       d(thumb_not_modified_.load())},
      {"merian_thumbnail_cache_bytes", "Bytes of PNG in the render cache.", "gauge", d(thumbnails_->bytes())},
      {"merian_gzip_cache_hits_total", "gzip responses served from the compressed-copy cache.", "counter",
       d(files_.gzip_hits())},
      {"merian_gzip_cache_misses_total", "gzip responses compressed on the spot.", "counter",
       d(files_.gzip_misses())},
  };
  auto body = std::make_shared<const std::string>(metrics_.render(extra));
  Response res = bytes_response(200, body, "text/plain; version=0.0.4; charset=utf-8");
  res.set_header("Cache-Control", "no-store");
  return res;
}

void App::handle_thumbnail(const Request& req, Reply reply) {
  auto fail = [&](int status, const std::string& why) {
    reply.send(with_route(error_response(status, why), Route::kThumbnail));
  };
  auto parsed = parse_thumbnail_params(req.params, limits_);
  if (auto* e = std::get_if<ParamError>(&parsed)) return fail(400, e->reason);
  auto& q = std::get<ThumbnailQuery>(parsed);

  auto ts = std::find_if(tilesets_.begin(), tilesets_.end(), [&](auto& t) { return t.name == q.tileset; });
  if (ts == tilesets_.end()) {
    std::vector<std::string> names;
    for (auto& t : tilesets_) names.push_back(t.name);
    return fail(404, "unknown tileset '" + q.tileset + "' (served: " + join(names) + ")");
  }
  std::string style = q.style.empty() ? default_style_ : q.style;
  auto st = styles_.find(style);
  if (st == styles_.end()) {
    std::vector<std::string> names;
    for (auto& [n, s] : styles_) names.push_back(n);
    return fail(400, (style.empty() ? std::string("no style configured") : "unknown style '" + style + "'") +
                         " (available: " + join(names) + ")");
  }
  if (!renderer_) return fail(503, renderer_error_);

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
      return fail(400, "the sun is below the horizon at that time and place (elevation " +
                           std::to_string(sun.elevation) + "°)");
    auto d = sun_direction_enu(sun.azimuth, sun.elevation);
    rq.style["light"]["direction"] = {d[0], d[1], d[2]};
  }

  // The canonical request: everything the picture depends on, including which
  // tileset.json is on disk (a retiled set changes it). Its hash is the ETag, so
  // a 304 never renders, and it keys the render cache.
  struct stat tj {};
  ::stat((ts->dir / "tileset.json").c_str(), &tj);
  std::ostringstream key;
  key << MERIAN_VERSION << '\n' << rq.tileset_dir << '\n' << tj.st_size << ':' << tj.st_mtim.tv_sec << '.'
      << tj.st_mtim.tv_nsec << '\n' << rq.width << 'x' << rq.height << ' ' << exact(rq.max_sse) << '\n';
  if (rq.use_bbox) {
    key << "bbox";
    for (double v : rq.bbox) key << ' ' << exact(v);
  } else {
    auto& c = rq.camera;
    key << "camera " << exact(c.lon) << ' ' << exact(c.lat) << ' ' << exact(c.height) << ' ' << exact(c.heading)
        << ' ' << exact(c.pitch) << ' ' << exact(c.fov);
  }
  key << '\n' << style << '\n' << dump_json(rq.style);
  std::string canonical = key.str();
  std::string etag = "\"t-" + hex64(fnv1a64(canonical)) + "\"";
  const std::string cache_control = "public, max-age=" + std::to_string(options_.thumbnail_max_age);

  auto png_response = [etag, cache_control](std::shared_ptr<const std::string> png) {
    Response res = bytes_response(200, std::move(png), "image/png");
    res.set_header("ETag", etag);
    res.set_header("Cache-Control", cache_control);
    res.route = Route::kThumbnail;
    return res;
  };
  if (auto inm = req.header("if-none-match"); inm && etag_matches(*inm, etag)) {
    thumb_not_modified_.fetch_add(1, std::memory_order_relaxed);
    Response res;
    res.status = 304;
    res.set_header("ETag", etag);
    res.set_header("Cache-Control", cache_control);
    res.route = Route::kThumbnail;
    return reply.send(std::move(res));
  }
  if (auto cached = thumbnails_->get(canonical)) {
    thumb_hits_.fetch_add(1, std::memory_order_relaxed);
    return reply.send(png_response(std::move(cached)));
  }

  // Render on a render thread; the I/O thread goes on serving.
  auto shared_reply = std::make_shared<Reply>(std::move(reply));
  auto job = [this, rq = std::move(rq), canonical, png_response, shared_reply]() mutable {
    thumb_misses_.fetch_add(1, std::memory_order_relaxed);
    auto png = renderer_->render_png(rq);
    if (!png.ok())
      return shared_reply->send(with_route(error_response(500, "render failed: " + join(png.errors)), Route::kThumbnail));
    // A feature style that fails on some feature's data (docs/styling.md): the feature
    // keeps the defaults and the failure is logged, never dropped silently.
    for (const auto& w : png.warnings) std::fprintf(stderr, "merian-server: thumbnail: %s\n", w.c_str());
    auto body = std::make_shared<const std::string>(png.value->begin(), png.value->end());
    thumbnails_->put(canonical, body);
    shared_reply->send(png_response(std::move(body)));
  };
  if (!renders_->submit(job)) {
    thumb_rejected_.fetch_add(1, std::memory_order_relaxed);
    Response res = with_route(error_response(503, "thumbnail queue full (" + std::to_string(renders_->waiting()) +
                                                      " waiting, " + std::to_string(renders_->running()) + " rendering)"),
                              Route::kThumbnail);
    res.set_header("Retry-After", "1");
    shared_reply->send(std::move(res));
  }
}

int App::bind() { return http_->bind(); }

bool App::listen() { return http_->run(); }

void App::stop() { http_->stop(); }

}  // namespace merian::server
