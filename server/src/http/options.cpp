// merian-server's option table (merian/option_table.h, shared with
// merian-tiler): the command line, config/server.json and --help read it.
#include "http/options.h"

#include <cctype>
#include <fstream>
#include <functional>
#include <set>
#include <sstream>

#include "merian/option_table.h"

#include <nlohmann/json.hpp>

namespace fs = std::filesystem;

namespace merian::server {
namespace {

using Spec = cli::Option<ServerOptions>;
using Setter = cli::Setter<ServerOptions>;
using Shower = std::function<std::string(const ServerOptions&)>;

Setter path_setter(fs::path ServerOptions::*field) {
  return [=](ServerOptions& o, const std::string& v, const fs::path& base) -> std::string {
    if (v.empty()) return "expects a directory";
    o.*field = fs::path(v).is_absolute() ? fs::path(v) : base / v;
    return {};
  };
}

Shower path_show(fs::path ServerOptions::*field) {
  return [=](const ServerOptions& o) { return (o.*field).string() + " (under the root)"; };
}

// NAME=DIR or /PREFIX=DIR
Setter pair_setter(bool mount) {
  return [=](ServerOptions& o, const std::string& v, const fs::path& base) -> std::string {
    auto eq = v.find('=');
    if (eq == std::string::npos || eq == 0 || eq + 1 == v.size())
      return mount ? "expects /PREFIX=DIR, got '" + v + "'" : "expects NAME=DIR, got '" + v + "'";
    std::string key = v.substr(0, eq);
    fs::path dir = v.substr(eq + 1);
    if (!dir.is_absolute()) dir = base / dir;
    if (mount) {
      if (!valid_mount_prefix(key))
        return "mount prefix '" + key +
               "' must look like /name[/name...] (letters, digits, . _ -) and not shadow a built-in route";
      for (auto& [p, d] : o.mounts)
        if (p == key) return "mount prefix '" + key + "' given twice";
      o.mounts.emplace_back(key, dir);
    } else {
      if (!valid_tileset_name(key))
        return "tileset name '" + key + "' must be letters, digits, '_', '-' or '.' (not starting with '.')";
      for (auto& [n, d] : o.tilesets)
        if (n == key) return "tileset '" + key + "' given twice";
      o.tilesets.emplace_back(key, dir);
    }
    return {};
  };
}

const std::vector<Spec>& table() {
  using O = ServerOptions;
  auto num = [](double lo, double hi, auto field) { return cli::number<O>(lo, hi, field); };
  auto show = [](auto field) { return cli::shown<O>(field); };
  // {group, name, short, placeholder, help, setter, default shown, repeatable, in the config file}
  static const std::vector<Spec> specs = {
      {"Listening", "host", 0, "ADDR", "address to bind",
       [](O& o, const std::string& v, const fs::path&) -> std::string {
         if (v.empty()) return "expects an address";
         o.host = v;
         return {};
       },
       show(&O::host), false, true},
      {"Listening", "port", 0, "N", "TCP port; 0 picks a free one (see the listening line)", num(0, 65535, &O::port),
       show(&O::port), false, true},
      {"Listening", "threads", 0, "N", "I/O threads, each an event loop serving any number of connections; 0 = one per core",
       num(0, 256, &O::threads), show(&O::threads), false, true},
      {"Listening", "header-timeout-ms", 0, "MS",
       "a request head (line and fields) must arrive within this; else 408 and close",
       num(10, 600000, &O::header_timeout_ms), show(&O::header_timeout_ms), false, true},
      {"Listening", "keep-alive-timeout-ms", 0, "MS", "an idle keep-alive connection is closed after this",
       num(10, 3600000, &O::keep_alive_timeout_ms), show(&O::keep_alive_timeout_ms), false, true},
      {"Listening", "send-timeout-ms", 0, "MS", "a response the client reads nothing of for this long is dropped",
       num(10, 3600000, &O::send_timeout_ms), show(&O::send_timeout_ms), false, true},
      {"Listening", "max-connections", 0, "N", "open connections at most; more are closed at once",
       num(1, 1000000, &O::max_connections), show(&O::max_connections), false, true},
      {"Listening", "access-log", 0, nullptr, "one JSON line per request on stderr", cli::flag<O>(&O::access_log), {}, false,
       true},

      {"Content", "tileset", 0, "NAME=DIR", "serve the tileset in DIR at /tilesets/NAME/ (repeatable)", pair_setter(false),
       {}, true, true},
      {"Content", "mount", 0, "/PREFIX=DIR", "serve DIR as static files at /PREFIX/ (repeatable)", pair_setter(true), {},
       true, true},
      {"Content", "client-dir", 0, "DIR", "web client, served at /", path_setter(&O::client_dir), path_show(&O::client_dir),
       false, true},
      {"Content", "shaders-dir", 0, "DIR", "GLSL passes and passes.json, served at /shaders/ and used for thumbnails",
       path_setter(&O::shaders_dir), path_show(&O::shaders_dir), false, true},
      {"Content", "styles-dir", 0, "DIR", "NPR styles *.json, served at /styles/", path_setter(&O::styles_dir),
       path_show(&O::styles_dir), false, true},
      {"Content", "draco-dir", 0, "DIR", "draco3d decoder files, served at /vendor/draco3d/", path_setter(&O::draco_dir),
       path_show(&O::draco_dir), false, true},

      {"Thumbnails", "default-style", 0, "NAME", "style when none is asked for (empty: 'default', else the first)",
       [](O& o, const std::string& v, const fs::path&) -> std::string {
         o.default_style = v;
         return {};
       },
       {}, false, true},
      {"Thumbnails", "thumbnail-default-size", 0, "PX", "width and height when not given",
       num(1, 16384, &O::thumbnail_default_size), show(&O::thumbnail_default_size), false, true},
      {"Thumbnails", "thumbnail-min-size", 0, "PX", "smallest accepted width or height",
       num(1, 16384, &O::thumbnail_min_size), show(&O::thumbnail_min_size), false, true},
      {"Thumbnails", "thumbnail-max-size", 0, "PX", "largest accepted width or height",
       num(1, 16384, &O::thumbnail_max_size), show(&O::thumbnail_max_size), false, true},
      {"Thumbnails", "thumbnail-max-pixels", 0, "N", "largest accepted width x height",
       num(1, 16384.0 * 16384, &O::thumbnail_max_pixels), show(&O::thumbnail_max_pixels), false, true},
      {"Thumbnails", "thumbnail-max-sse", 0, "PX", "screen-space error threshold for tile selection, when the style sets none",
       num(0.5, 1024, &O::thumbnail_max_sse), show(&O::thumbnail_max_sse), false, true},

      {"Thumbnails", "thumbnail-concurrency", 0, "N",
       "render threads; 0 = one per core (thumbnails never wait in an I/O thread)",
       num(0, 64, &O::thumbnail_concurrency), show(&O::thumbnail_concurrency), false, true},
      {"Thumbnails", "thumbnail-queue", 0, "N",
       "thumbnail renders allowed to wait for a render thread; more get 503 + Retry-After",
       num(0, 4096, &O::thumbnail_queue), show(&O::thumbnail_queue), false, true},
      {"Thumbnails", "thumbnail-cache-mb", 0, "MB", "rendered thumbnails kept in memory by canonical request; 0 = none",
       num(0, 65536, &O::thumbnail_cache_mb), show(&O::thumbnail_cache_mb), false, true},

      {"Caching", "tiles-max-age", 0, "S", "Cache-Control max-age of tile content (.glb)", num(0, 31536000, &O::tiles_max_age),
       show(&O::tiles_max_age), false, true},
      {"Caching", "thumbnail-max-age", 0, "S", "Cache-Control max-age of thumbnails", num(0, 31536000, &O::thumbnail_max_age),
       show(&O::thumbnail_max_age), false, true},

      {"General", "root", 0, "DIR", "repository root (default: found from the executable's location)", path_setter(&O::root)},
      {"General", "config", 0, "FILE", "config file (default: ROOT/config/server.json, if present)", path_setter(&O::config)},
      {"General", "help", 0, nullptr, "print this help and exit", cli::flag<O>(&O::help)},
      {"General", "version", 0, nullptr, "print the version and exit", cli::flag<O>(&O::version)},
  };
  return specs;
}

std::string config_key(const char* name) {
  std::string k = name;
  for (auto& c : k)
    if (c == '-') c = '_';
  return k;
}

// JSON scalars become the same strings the command line would carry.
bool json_to_string(const nlohmann::json& j, std::string& out) {
  if (j.is_string()) out = j.get<std::string>();
  else if (j.is_boolean()) out = j.get<bool>() ? "true" : "false";
  else if (j.is_number_integer() || j.is_number_unsigned()) out = j.dump();
  else if (j.is_number_float()) {
    std::ostringstream s;
    s.precision(17);
    s << j.get<double>();
    out = s.str();
  } else return false;
  return true;
}

}  // namespace

bool valid_tileset_name(const std::string& name) {
  if (name.empty() || name.size() > 64 || name[0] == '.') return false;
  for (char c : name)
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-' || c == '.')) return false;
  return true;
}

bool valid_mount_prefix(const std::string& prefix) {
  if (prefix.size() < 2 || prefix[0] != '/' || prefix.back() == '/') return false;
  std::string seg;
  std::vector<std::string> segs;
  for (size_t i = 1; i <= prefix.size(); ++i) {
    if (i == prefix.size() || prefix[i] == '/') {
      if (seg.empty() || seg == "." || seg == "..") return false;
      segs.push_back(seg);
      seg.clear();
    } else {
      char c = prefix[i];
      if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-' || c == '.')) return false;
      seg += c;
    }
  }
  static const std::set<std::string> reserved = {"tilesets", "shaders", "styles", "vendor", "thumbnail.png",
                                                 "healthz"};
  return !reserved.count(segs.front());
}

fs::path find_repo_root(const fs::path& start) {
  std::error_code ec;
  for (fs::path d = start; !d.empty(); d = d.parent_path()) {
    if (fs::is_directory(d / "client", ec) && fs::is_directory(d / "shaders", ec) &&
        fs::is_directory(d / "config", ec))
      return d;
    if (d == d.root_path()) break;
  }
  return {};
}

std::string usage_text() {
  return "usage: merian-server [options]\n"
         "Serves merian 3D Tiles tilesets, the web client, styles and OSMesa thumbnails.\n"
         "Every option but --root, --config, --help and --version can also be set in the\n"
         "config file, under the option's name with '-' written '_'. Defaults in [brackets].\n" +
         cli::help_text(table(), ServerOptions{}) + "\n" +
         cli::exit_codes_text({kExitOk, kExitArgs, kExitConfig, kExitPaths, kExitListen});
}

Result<ServerOptions> parse_options(const std::vector<std::string>& args, const fs::path& exe,
                                    const fs::path& cwd, ExitCode* failure_code) {
  auto fail = [&](ExitCode code, std::string why) {
    if (failure_code) *failure_code = code;
    return Result<ServerOptions>::failure(std::move(why));
  };

  // 1. Split the command line into (option, value) pairs before applying any, so
  //    that --root and --config can be honoured first.
  auto split = cli::split_command_line(table(), args);
  if (!split.ok()) return fail(kExitArgs, split.errors.front());
  if (!split.value->positional.empty())
    return fail(kExitArgs, "unexpected argument '" + split.value->positional.front() + "' (see --help)");
  const auto& given = split.value->given;

  ServerOptions o;
  for (auto& [spec, value] : given) {
    if (spec->name == std::string("help") || spec->name == std::string("version") ||
        spec->name == std::string("root") || spec->name == std::string("config")) {
      if (auto err = cli::apply(*spec, o, value, cwd); !err.empty()) return fail(kExitArgs, err);
    }
  }
  if (o.help || o.version) return Result<ServerOptions>::success(o);

  // 2. The root: given, else found above the executable, else above the cwd.
  if (o.root.empty()) o.root = find_repo_root(exe.parent_path());
  if (o.root.empty()) o.root = find_repo_root(cwd);
  if (o.root.empty())
    return fail(kExitArgs, "cannot find the merian repository root above " + exe.string() + " or " +
                               cwd.string() + "; pass --root DIR");
  std::error_code ec;
  if (!fs::is_directory(o.root, ec)) return fail(kExitArgs, "--root " + o.root.string() + ": not a directory");
  o.root = fs::weakly_canonical(o.root, ec);

  // 3. The config file: named ones must exist, the default one may be absent.
  bool explicit_config = !o.config.empty();
  if (!explicit_config) o.config = o.root / "config" / "server.json";
  if (explicit_config || fs::exists(o.config, ec)) {
    std::ifstream in(o.config);
    if (!in) return fail(kExitConfig, "config " + o.config.string() + ": cannot be read");
    nlohmann::json j = nlohmann::json::parse(in, nullptr, false);
    if (j.is_discarded() || !j.is_object())
      return fail(kExitConfig, "config " + o.config.string() + ": not a JSON object");
    for (auto& [key, val] : j.items()) {
      if (!key.empty() && key[0] == '$') continue;  // "$comment" and the like
      const Spec* spec = nullptr;
      for (auto& s : table())
        if (s.in_config && config_key(s.name) == key) spec = &s;
      if (!spec) return fail(kExitConfig, "config " + o.config.string() + ": unknown key '" + key + "'");
      // The command line replaces a repeatable list rather than adding to it.
      bool on_cli = false;
      for (auto& [s, v] : given) on_cli = on_cli || s == spec;
      if (on_cli) continue;
      std::vector<nlohmann::json> values;
      if (spec->repeatable && val.is_array()) values.assign(val.begin(), val.end());
      else values.push_back(val);
      for (auto& item : values) {
        std::string sv;
        if (!json_to_string(item, sv))
          return fail(kExitConfig, "config " + o.config.string() + ": '" + key + "' has an unsupported value " +
                                       item.dump());
        if (auto err = spec->set(o, sv, o.root); !err.empty())
          return fail(kExitConfig, "config " + o.config.string() + ": '" + key + "' " + err);
      }
    }
  }

  // 4. The command line over the config.
  for (auto& [spec, value] : given) {
    std::string n = spec->name;
    if (n == "help" || n == "version" || n == "root" || n == "config") continue;
    if (auto err = cli::apply(*spec, o, value, cwd); !err.empty()) return fail(kExitArgs, err);
  }

  // 5. Defaults still relative resolve against the root.
  for (fs::path* p : {&o.client_dir, &o.shaders_dir, &o.styles_dir, &o.draco_dir})
    if (p->is_relative()) *p = o.root / *p;
  if (o.thumbnail_min_size > o.thumbnail_max_size)
    return fail(kExitArgs, "thumbnail-min-size exceeds thumbnail-max-size");
  if (o.thumbnail_default_size < o.thumbnail_min_size || o.thumbnail_default_size > o.thumbnail_max_size)
    return fail(kExitArgs, "thumbnail-default-size must be within [thumbnail-min-size, thumbnail-max-size]");
  return Result<ServerOptions>::success(o);
}

}  // namespace merian::server
