#include "http/options.h"

#include <cctype>
#include <charconv>
#include <cmath>
#include <fstream>
#include <functional>
#include <set>
#include <sstream>

#include <nlohmann/json.hpp>

namespace fs = std::filesystem;

namespace merian::server {
namespace {

// A setter returns an error message, empty on success. `base` anchors relative
// paths: the working directory for the command line, the root for the config file.
using Setter = std::function<std::string(ServerOptions&, const std::string&, const fs::path& base)>;
using Shower = std::function<std::string(const ServerOptions&)>;

struct Spec {
  const char* name;   // --name; the config key is the same with '-' → '_'
  const char* meta;   // nullptr: a flag without a value
  const char* group;  // --help section
  const char* help;
  bool repeatable;
  bool in_config;
  Setter set;
  Shower show;  // the default, for --help; nullptr: none shown
};

std::string parse_int(const std::string& v, long long lo, long long hi, long long& out) {
  long long x = 0;
  auto [p, ec] = std::from_chars(v.data(), v.data() + v.size(), x);
  if (ec != std::errc() || p != v.data() + v.size() || v.empty())
    return "expects an integer, got '" + v + "'";
  if (x < lo || x > hi)
    return "must be in [" + std::to_string(lo) + ", " + std::to_string(hi) + "], got " + v;
  out = x;
  return {};
}

std::string parse_double(const std::string& v, double lo, double hi, double& out) {
  double x = 0;
  auto [p, ec] = std::from_chars(v.data(), v.data() + v.size(), x);
  if (ec != std::errc() || p != v.data() + v.size() || v.empty() || !std::isfinite(x))
    return "expects a finite number, got '" + v + "'";
  if (x < lo || x > hi) {
    std::ostringstream s;
    s << "must be in [" << lo << ", " << hi << "], got " << v;
    return s.str();
  }
  out = x;
  return {};
}

Setter int_setter(int ServerOptions::*field, long long lo, long long hi) {
  return [=](ServerOptions& o, const std::string& v, const fs::path&) {
    long long x = 0;
    auto err = parse_int(v, lo, hi, x);
    if (err.empty()) o.*field = static_cast<int>(x);
    return err;
  };
}

Shower int_show(int ServerOptions::*field) {
  return [=](const ServerOptions& o) { return std::to_string(o.*field); };
}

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

Setter flag_setter(bool ServerOptions::*field) {
  return [=](ServerOptions& o, const std::string& v, const fs::path&) -> std::string {
    if (v == "true") o.*field = true;
    else if (v == "false") o.*field = false;
    else return "expects true or false, got '" + v + "'";
    return {};
  };
}

const std::vector<Spec>& table() {
  static const std::vector<Spec> specs = {
      {"host", "ADDR", "Listening", "address to bind", false, true,
       [](ServerOptions& o, const std::string& v, const fs::path&) -> std::string {
         if (v.empty()) return "expects an address";
         o.host = v;
         return {};
       },
       [](const ServerOptions& o) { return o.host; }},
      {"port", "N", "Listening", "TCP port; 0 picks a free one (see the listening line)", false, true,
       int_setter(&ServerOptions::port, 0, 65535), int_show(&ServerOptions::port)},
      {"threads", "N", "Listening", "HTTP worker threads; 0 = automatic (max(16, 2 x cores))", false, true,
       int_setter(&ServerOptions::threads, 0, 256), int_show(&ServerOptions::threads)},
      {"access-log", nullptr, "Listening", "log one line per request to stderr", false, true,
       flag_setter(&ServerOptions::access_log), nullptr},

      {"tileset", "NAME=DIR", "Content", "serve the tileset in DIR at /tilesets/NAME/ (repeatable)", true, true,
       pair_setter(false), nullptr},
      {"mount", "/PREFIX=DIR", "Content", "serve DIR as static files at /PREFIX/ (repeatable)", true, true,
       pair_setter(true), nullptr},
      {"client-dir", "DIR", "Content", "web client, served at /", false, true,
       path_setter(&ServerOptions::client_dir), path_show(&ServerOptions::client_dir)},
      {"shaders-dir", "DIR", "Content", "GLSL passes and passes.json, served at /shaders/ and used for thumbnails",
       false, true, path_setter(&ServerOptions::shaders_dir), path_show(&ServerOptions::shaders_dir)},
      {"styles-dir", "DIR", "Content", "NPR styles *.json, served at /styles/", false, true,
       path_setter(&ServerOptions::styles_dir), path_show(&ServerOptions::styles_dir)},
      {"draco-dir", "DIR", "Content", "draco3d decoder files, served at /vendor/draco3d/", false, true,
       path_setter(&ServerOptions::draco_dir), path_show(&ServerOptions::draco_dir)},

      {"default-style", "NAME", "Thumbnails", "style when none is asked for (empty: 'default', else the first)",
       false, true,
       [](ServerOptions& o, const std::string& v, const fs::path&) -> std::string {
         o.default_style = v;
         return {};
       },
       nullptr},
      {"thumbnail-default-size", "PX", "Thumbnails", "width and height when not given", false, true,
       int_setter(&ServerOptions::thumbnail_default_size, 1, 16384),
       int_show(&ServerOptions::thumbnail_default_size)},
      {"thumbnail-min-size", "PX", "Thumbnails", "smallest accepted width or height", false, true,
       int_setter(&ServerOptions::thumbnail_min_size, 1, 16384), int_show(&ServerOptions::thumbnail_min_size)},
      {"thumbnail-max-size", "PX", "Thumbnails", "largest accepted width or height", false, true,
       int_setter(&ServerOptions::thumbnail_max_size, 1, 16384), int_show(&ServerOptions::thumbnail_max_size)},
      {"thumbnail-max-pixels", "N", "Thumbnails", "largest accepted width x height", false, true,
       [](ServerOptions& o, const std::string& v, const fs::path&) {
         long long x = 0;
         auto err = parse_int(v, 1, 16384LL * 16384, x);
         if (err.empty()) o.thumbnail_max_pixels = x;
         return err;
       },
       [](const ServerOptions& o) { return std::to_string(o.thumbnail_max_pixels); }},
      {"thumbnail-max-sse", "PX", "Thumbnails", "screen-space error threshold for tile selection, when the style sets none", false, true,
       [](ServerOptions& o, const std::string& v, const fs::path&) {
         return parse_double(v, 0.5, 1024, o.thumbnail_max_sse);
       },
       [](const ServerOptions& o) {
         std::ostringstream s;
         s << o.thumbnail_max_sse;
         return s.str();
       }},

      {"thumbnail-concurrency", "N", "Thumbnails",
       "renders at once; 0 = one per core (the rest wait, keeping HTTP threads for tiles)", false, true,
       int_setter(&ServerOptions::thumbnail_concurrency, 0, 64), int_show(&ServerOptions::thumbnail_concurrency)},
      {"thumbnail-queue", "N", "Thumbnails", "thumbnail requests allowed to wait; more get 503 + Retry-After",
       false, true, int_setter(&ServerOptions::thumbnail_queue, 0, 4096), int_show(&ServerOptions::thumbnail_queue)},

      {"tiles-max-age", "S", "Caching", "Cache-Control max-age of tile content (.glb)", false, true,
       int_setter(&ServerOptions::tiles_max_age, 0, 31536000), int_show(&ServerOptions::tiles_max_age)},
      {"thumbnail-max-age", "S", "Caching", "Cache-Control max-age of thumbnails", false, true,
       int_setter(&ServerOptions::thumbnail_max_age, 0, 31536000), int_show(&ServerOptions::thumbnail_max_age)},

      {"root", "DIR", "General", "repository root (default: found from the executable's location)", false, false,
       path_setter(&ServerOptions::root), nullptr},
      {"config", "FILE", "General", "config file (default: ROOT/config/server.json, if present)", false, false,
       path_setter(&ServerOptions::config), nullptr},
      {"help", nullptr, "General", "print this help and exit", false, false, flag_setter(&ServerOptions::help),
       nullptr},
      {"version", nullptr, "General", "print the version and exit", false, false,
       flag_setter(&ServerOptions::version), nullptr},
  };
  return specs;
}

const Spec* find_spec(const std::string& name) {
  for (auto& s : table())
    if (name == s.name) return &s;
  return nullptr;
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
  ServerOptions defaults;
  std::ostringstream s;
  s << "usage: merian-server [options]\n"
       "Serves merian 3D Tiles tilesets, the web client, styles and OSMesa thumbnails.\n"
       "Every option but --root, --config, --help and --version can also be set in the\n"
       "config file, under the option's name with '-' written '_'.\n";
  std::string group;
  for (auto& spec : table()) {
    if (group != spec.group) {
      group = spec.group;
      s << "\n" << group << ":\n";
    }
    std::string left = std::string("  --") + spec.name + (spec.meta ? std::string(" ") + spec.meta : "");
    s << left;
    if (left.size() < 32) s << std::string(32 - left.size(), ' ');
    else s << "\n" << std::string(32, ' ');
    s << spec.help;
    if (spec.show) s << " [" << spec.show(defaults) << "]";
    s << "\n";
  }
  s << "\nExit codes: 0 ok, " << kExitArgs << " bad arguments, " << kExitConfig << " bad config file, "
    << kExitPaths << " missing directory, " << kExitListen << " cannot listen.\n";
  return s.str();
}

Result<ServerOptions> parse_options(const std::vector<std::string>& args, const fs::path& exe,
                                    const fs::path& cwd, ExitCode* failure_code) {
  auto fail = [&](ExitCode code, std::string why) {
    if (failure_code) *failure_code = code;
    return Result<ServerOptions>::failure(std::move(why));
  };

  // 1. Split the command line into (option, value) pairs before applying any, so
  //    that --root and --config can be honoured first.
  std::vector<std::pair<const Spec*, std::string>> given;
  for (size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    if (a.rfind("--", 0) != 0 || a.size() == 2)
      return fail(kExitArgs, "unexpected argument '" + a + "' (see --help)");
    std::string name = a.substr(2), value;
    bool inline_value = false;
    if (auto eq = name.find('='); eq != std::string::npos) {
      value = name.substr(eq + 1);
      name = name.substr(0, eq);
      inline_value = true;
    }
    const Spec* spec = find_spec(name);
    if (!spec) return fail(kExitArgs, "unknown option --" + name + " (see --help)");
    if (!spec->meta) {
      if (inline_value) return fail(kExitArgs, "option --" + name + " takes no value");
      value = "true";
    } else if (!inline_value) {
      if (i + 1 >= args.size()) return fail(kExitArgs, "option --" + name + " needs a value " + spec->meta);
      value = args[++i];
    }
    if (!spec->repeatable)
      for (auto& [s, v] : given)
        if (s == spec) return fail(kExitArgs, "option --" + name + " given twice");
    given.emplace_back(spec, value);
  }

  ServerOptions o;
  for (auto& [spec, value] : given) {
    if (spec->name == std::string("help") || spec->name == std::string("version") ||
        spec->name == std::string("root") || spec->name == std::string("config")) {
      if (auto err = spec->set(o, value, cwd); !err.empty())
        return fail(kExitArgs, "--" + std::string(spec->name) + ": " + err);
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
    if (auto err = spec->set(o, value, cwd); !err.empty()) return fail(kExitArgs, "--" + n + ": " + err);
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
