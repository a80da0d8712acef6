// manifest.json: hashes of what a run read and wrote (manifest.h).
#include "manifest.h"

#include <fcntl.h>
#include <openssl/evp.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "merian/tiler.h"

namespace merian {
namespace {

namespace fs = std::filesystem;
using json = nlohmann::json;

constexpr int kManifestVersion = 1;
// A huge object (a country's coastline) is hashed by every share rather than
// testing each of the cells it spans.
constexpr long kMaxCellsTested = 4096;

std::string to_hex(const unsigned char* d, unsigned n) {
  static const char* digits = "0123456789abcdef";
  std::string s(2 * n, '0');
  for (unsigned i = 0; i < n; ++i) s[2 * i] = digits[d[i] >> 4], s[2 * i + 1] = digits[d[i] & 15];
  return s;
}

struct LonLatBox {
  double lon0 = 1e300, lat0 = 1e300, lon1 = -1e300, lat1 = -1e300;
  void add(const LonLat& p) {
    lon0 = std::min(lon0, p.lon), lat0 = std::min(lat0, p.lat);
    lon1 = std::max(lon1, p.lon), lat1 = std::max(lat1, p.lat);
  }
  void add(const LonLatRing& r) {
    for (const auto& p : r) add(p);
  }
  bool empty() const { return lon0 > lon1; }
};

// Whether the box, grown by `margin` metres, touches a cell of the share.
bool near_share(const LonLatBox& b, double margin, const ShardOptions& shard) {
  if (b.empty()) return shard.index == 0;  // an object without coordinates: reported by share 0
  const double mid = std::clamp((b.lat0 + b.lat1) / 2, -85.0, 85.0);
  const double dlat = margin / 111320.0, dlon = margin / (111320.0 * std::cos(mid * M_PI / 180));
  const ShardCell sw = shard_cell(b.lon0 - dlon, std::max(b.lat0 - dlat, -85.0));
  const ShardCell ne = shard_cell(b.lon1 + dlon, std::min(b.lat1 + dlat, 85.0));
  // tile y grows south: the north-east corner has the smaller y
  const long cells = static_cast<long>(ne.x - sw.x + 1) * (sw.y - ne.y + 1);
  if (cells > kMaxCellsTested) return true;
  for (int x = sw.x; x <= ne.x; ++x)
    for (int y = ne.y; y <= sw.y; ++y)
      if (shard_of({x, y}, shard.count) == shard.index) return true;
  return false;
}

void add_ring(Sha256& h, const LonLatRing& r) {
  h.add(static_cast<double>(r.size()));
  for (const auto& p : r) h.add(p.lon), h.add(p.lat);
}

void add_rings(Sha256& h, const std::vector<LonLatRing>& rs) {
  h.add(static_cast<double>(rs.size()));
  for (const auto& r : rs) add_ring(h, r);
}

}  // namespace

Sha256::Sha256() : ctx_(EVP_MD_CTX_new()) { EVP_DigestInit_ex(static_cast<EVP_MD_CTX*>(ctx_), EVP_sha256(), nullptr); }
Sha256::~Sha256() { EVP_MD_CTX_free(static_cast<EVP_MD_CTX*>(ctx_)); }
void Sha256::add(const void* data, std::size_t n) { EVP_DigestUpdate(static_cast<EVP_MD_CTX*>(ctx_), data, n); }
void Sha256::add(const std::string& s) {
  const uint64_t n = s.size();
  add(&n, sizeof n);
  add(s.data(), s.size());
}
void Sha256::add(double v) { add(&v, sizeof v); }
std::string Sha256::hex() {
  unsigned char d[EVP_MAX_MD_SIZE];
  unsigned n = 0;
  EVP_DigestFinal_ex(static_cast<EVP_MD_CTX*>(ctx_), d, &n);
  return to_hex(d, n);
}

std::string sha256_hex(const void* data, std::size_t n) {
  Sha256 h;
  h.add(data, n);
  return h.hex();
}

Result<std::string> sha256_file(const std::string& path) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) return Result<std::string>::failure(path + ": cannot open it: " + std::strerror(errno));
  Sha256 h;
  std::vector<char> buf(1 << 20);
  for (;;) {
    const ssize_t k = ::read(fd, buf.data(), buf.size());
    if (k < 0 && errno == EINTR) continue;
    if (k < 0) {
      const std::string err = path + ": cannot read it: " + std::strerror(errno);
      ::close(fd);
      return Result<std::string>::failure(err);
    }
    if (k == 0) break;
    h.add(buf.data(), static_cast<std::size_t>(k));
  }
  ::close(fd);
  return Result<std::string>::success(h.hex());
}

json manifest_json(const Manifest& m) {
  json inputs = json::array();
  for (const auto& i : m.inputs)
    inputs.push_back({{"path", i.path},
                      {"bytes", i.bytes < 0 ? json(nullptr) : json(i.bytes)},
                      {"sha256", i.sha256.empty() ? json(nullptr) : json(i.sha256)}});
  json files = json::object();
  for (const auto& [k, v] : m.files) files[k] = v;
  json j = {{"manifest", kManifestVersion}, {"tiler", m.tiler}, {"inputs", inputs}, {"options", m.options}, {"files", files}};
  if (!m.share_sha256.empty()) j["share_sha256"] = m.share_sha256;
  return j;
}

Result<Manifest> read_manifest(const std::string& dir) {
  using R = Result<Manifest>;
  const fs::path p = fs::path(dir) / "manifest.json";
  std::ifstream in(p, std::ios::binary);
  if (!in) return R::failure(p.string() + ": missing");
  const json j = json::parse(in, nullptr, /*allow_exceptions=*/false);
  if (j.is_discarded() || !j.is_object()) return R::failure(p.string() + ": not a JSON object");
  if (j.value("manifest", 0) != kManifestVersion)
    return R::failure(p.string() + ": manifest version " + j.value("manifest", json(nullptr)).dump() + ", not " +
                      std::to_string(kManifestVersion));
  Manifest m;
  try {
    m.tiler = j.at("tiler").get<std::string>();
    for (const auto& i : j.at("inputs"))
      m.inputs.push_back({i.at("path").get<std::string>(), i.at("bytes").is_null() ? -1 : i.at("bytes").get<long long>(),
                          i.at("sha256").is_null() ? "" : i.at("sha256").get<std::string>()});
    m.options = j.at("options");
    m.share_sha256 = j.value("share_sha256", "");
    for (auto it = j.at("files").begin(); it != j.at("files").end(); ++it) m.files[it.key()] = it.value().get<std::string>();
  } catch (const json::exception& e) {
    return R::failure(p.string() + ": " + e.what());
  }
  return R::success(std::move(m));
}

Result<std::vector<ManifestInput>> hash_inputs(const TilerOptions& opt) {
  using R = Result<std::vector<ManifestInput>>;
  std::vector<ManifestInput> out;
  std::vector<std::string> paths = opt.inputs;
  paths.insert(paths.end(), opt.landmarks.begin(), opt.landmarks.end());
  paths.insert(paths.end(), opt.dem.files.begin(), opt.dem.files.end());
  for (const auto& path : paths) {
    // a GDAL path into an archive (/vsizip/...) hashes the archive
    std::string file = path;
    if (file.rfind("/vsizip/", 0) == 0) file = file.substr(7);
    std::error_code ec;
    if (!fs::is_regular_file(file, ec)) {
      out.push_back({shown_source(path), -1, ""});  // PG:... (without its password), or a path the readers will refuse
      continue;
    }
    auto h = sha256_file(file);
    if (!h.ok()) return R::failure(h.errors.front());
    out.push_back({path, static_cast<long long>(fs::file_size(file, ec)), *h.value});
  }
  return R::success(std::move(out));
}

json manifest_options(const TilerOptions& opt) {
  json o = options_record(opt);
  if (opt.shard.enabled()) o["share"] = {{"index", opt.shard.index}, {"count", opt.shard.count}};
  return o;
}

bool same_run(const Manifest& m, const TilerOptions& opt) {
  return m.tiler == "merian-tiler " MERIAN_VERSION && m.options == manifest_options(opt);
}

bool same_inputs(const std::vector<ManifestInput>& a, const std::vector<ManifestInput>& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i)
    if (a[i].sha256.empty() || a[i].path != b[i].path || a[i].bytes != b[i].bytes || a[i].sha256 != b[i].sha256) return false;
  return true;
}

std::string report_sha256(const std::string& report_text) {
  json j = json::parse(report_text, nullptr, /*allow_exceptions=*/false);
  if (j.is_discarded() || !j.is_object()) return sha256_hex(report_text.data(), report_text.size());
  j.erase("timings_ms");
  const std::string text = canonical_json(j);
  return sha256_hex(text.data(), text.size());
}

std::string verify_files(const std::string& dir, const Manifest& m) {
  for (const auto& [rel, want] : m.files) {
    const fs::path p = fs::path(dir) / rel;
    Result<std::string> got = Result<std::string>::failure("");
    if (rel == "report.json") {
      std::ifstream in(p, std::ios::binary);
      std::stringstream text;
      text << in.rdbuf();
      if (in) got = Result<std::string>::success(report_sha256(text.str()));
    } else {
      got = sha256_file(p.string());
    }
    if (!got.ok()) return p.string() + ": listed in manifest.json but cannot be read";
    if (*got.value != want) return p.string() + ": its SHA-256 differs from manifest.json's (the file changed after the run)";
  }
  return "";
}

double share_margin(const TilerOptions& opt) {
  return 2 * std::max(opt.ground.tile_size, std::sqrt(opt.generalize.cells.max_cell_area));
}

std::string share_objects_digest(const SourceData& src, const TilerOptions& opt) {
  const double margin = share_margin(opt);
  // share 0 reports the whole input's ground features (report.json ground): every line, area and tree is its input
  const bool whole = opt.shard.index == 0;
  Sha256 h;
  LonLatBox all;
  for (const auto& b : src.buildings) {
    LonLatBox box;
    for (const auto& r : b.outers) box.add(r);
    if (!near_share(box, margin, opt.shard)) continue;
    h.add(std::string("building")), h.add(b.source_id), h.add(b.is_part ? 1.0 : 0.0);
    add_rings(h, b.outers), add_rings(h, b.inners);
    h.add(static_cast<double>(b.tags.items.size()));
    for (const auto& [k, v] : b.tags.items) h.add(k), h.add(v);
  }
  for (const auto& l : src.lines) {
    LonLatBox box;
    box.add(l.points);
    all.add(l.points);
    if (!whole && l.kind != "natural=coastline" && !near_share(box, margin, opt.shard)) continue;
    h.add(std::string("line")), h.add(l.source_id), h.add(l.kind), h.add(l.width), h.add(l.cell_border ? 1.0 : 0.0);
    add_ring(h, l.points);
  }
  for (const auto& a : src.areas) {
    LonLatBox box;
    for (const auto& r : a.outers) box.add(r);
    for (const auto& r : a.outers) all.add(r);
    if (!whole && !near_share(box, margin, opt.shard)) continue;
    h.add(std::string("area")), h.add(a.source_id), h.add(a.cls), h.add(a.kind), h.add(a.leaf_type);
    add_rings(h, a.outers), add_rings(h, a.inners);
  }
  for (const auto& t : src.trees) {
    LonLatBox box;
    box.add(t.at);
    if (!whole && !near_share(box, margin, opt.shard)) continue;
    h.add(std::string("tree")), h.add(t.source_id), h.add(t.at.lon), h.add(t.at.lat), h.add(t.height);
    h.add(t.leaf_type), h.add(t.genus), h.add(t.row ? 1.0 : 0.0);
    h.add(t.leaf_type), h.add(t.genus), h.add(t.row ? 1.0 : 0.0);
  }
  for (const auto* list : {&src.incomplete, &src.ground_incomplete, &src.tree_incomplete}) {
    h.add(std::string("refused"));
    for (const auto& i : *list) h.add(i.id), h.add(i.reason);
  }
  h.add(std::string("bounds")), h.add(all.lon0), h.add(all.lat0), h.add(all.lon1), h.add(all.lat1);
  return h.hex();
}

std::string share_digest(const std::string& objects, const TilerOptions& opt, const Prepared& p) {
  Sha256 h;
  h.add(std::string("merian-tiler " MERIAN_VERSION));
  h.add(canonical_json(manifest_options(opt)));
  h.add(objects);
  h.add(p.frame.lon0), h.add(p.frame.lat0), h.add(p.frame.h0);
  h.add(p.extent.empty() ? 0.0 : 1.0);
  if (!p.extent.empty()) h.add(p.extent.lo.x), h.add(p.extent.lo.y), h.add(p.extent.hi.x), h.add(p.extent.hi.y);
  return h.hex();
}

Result<bool> rewrite_manifest(const std::string& dir, const Manifest& m) {
  const fs::path p = fs::path(dir) / "manifest.json", tmp = fs::path(dir) / ".manifest.json.tmp";
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    out << canonical_json(manifest_json(m));
    out.flush();
    if (!out) return Result<bool>::failure(tmp.string() + ": cannot write it");
  }
  std::error_code ec;
  fs::rename(tmp, p, ec);
  if (ec) return Result<bool>::failure(p.string() + ": cannot replace it: " + ec.message());
  return Result<bool>::success(true);
}

}  // namespace merian
