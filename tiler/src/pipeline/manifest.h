// manifest.json (docs/tile-format.md "manifest.json"): what a finished run read
// and wrote — every input file's SHA-256, the options that shape the tiles,
// with --shard the digest of the share's input objects, and the SHA-256 of
// every file it wrote. It lets `--resume` keep an output that is already up to
// date (a killed Slurm array resumes where it stopped; a changed input re-tiles
// only the shares it touches) and `merge` tell a damaged shard from a whole one.
#pragma once
#include <map>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "merian/result.h"

namespace merian {

struct Prepared;
struct SourceData;
struct TilerOptions;

// SHA-256 (FIPS 180-4) of bytes, as 64 lowercase hex digits.
std::string sha256_hex(const void* data, std::size_t n);
// SHA-256 of a file's bytes, read in blocks; the error names the file.
Result<std::string> sha256_file(const std::string& path);

// One input of a run: a file with its size and hash, or a source that is no
// file (a PostGIS connection), which has no hash and so is never up to date.
struct ManifestInput {
  std::string path;
  long long bytes = -1;
  std::string sha256;  // "" for a source that is no file
  bool operator==(const ManifestInput& o) const { return path == o.path && bytes == o.bytes && sha256 == o.sha256; }
};

struct Manifest {
  std::string tiler;                   // "merian-tiler <version>"
  std::vector<ManifestInput> inputs;   // buildings, --landmarks, --dem, in option order
  nlohmann::json options;              // options_record + the share
  std::string share_sha256;            // --shard: share_digest(); "" otherwise
  std::map<std::string, std::string> files;  // path under the output → SHA-256
};

nlohmann::json manifest_json(const Manifest& m);
// DIR/manifest.json; a missing file and a malformed one are errors naming it.
Result<Manifest> read_manifest(const std::string& dir);

// The inputs of `opt` hashed now (every file read once).
Result<std::vector<ManifestInput>> hash_inputs(const TilerOptions& opt);
// The options record of a manifest: options_record(opt) and the share.
nlohmann::json manifest_options(const TilerOptions& opt);

// The manifest was made by this tiler with these options (and share).
bool same_run(const Manifest& m, const TilerOptions& opt);
// The same inputs, each a file with the same size and hash.
bool same_inputs(const std::vector<ManifestInput>& a, const std::vector<ManifestInput>& b);

// report.json is listed by the hash of its deterministic part: the report
// without `timings_ms` (canonical JSON), so that manifest.json, like every file
// but report.json, is byte-identical between runs.
std::string report_sha256(const std::string& report_text);

// Every file the manifest lists is in `dir` with its hash: "" when so, else the
// first file that is missing or differs, and why.
std::string verify_files(const std::string& dir, const Manifest& m);

// SHA-256 fed piece by piece (OpenSSL's EVP), for digests over many objects.
class Sha256 {
 public:
  Sha256();
  ~Sha256();
  Sha256(const Sha256&) = delete;
  Sha256& operator=(const Sha256&) = delete;
  void add(const void* data, std::size_t n);
  void add(const std::string& s);  // its length, then its bytes (so "ab"+"c" differs from "a"+"bc")
  void add(double v);
  std::string hex();  // finishes the digest

 private:
  void* ctx_;
};

// --shard: the digest of what the share's tiles are made from, in two steps.
// share_objects_digest, over the source objects before the model consumes them:
// every building, line, area and tree whose bounds come within share_margin() of
// one of the share's cells (party walls, street blocks and ground squares reach
// across a cell's border, never that far); every coastline (the sea is closed
// from all of them); the objects the readers refused; for share 0, which reports
// the ground features' counts of the whole input, every line, area and tree;
// and the lon/lat bounds of all lines and areas (the ground grid is laid over
// them). share_digest adds the tiler's version, the options and the share, the
// frame and the buildings' extent (prepare() calls both).
std::string share_objects_digest(const SourceData& src, const TilerOptions& opt);
std::string share_digest(const std::string& objects, const TilerOptions& opt, const Prepared& p);
double share_margin(const TilerOptions& opt);

// Writes DIR/manifest.json in place, atomically (a temporary file renamed over
// it): used when --resume keeps an output whose share is unchanged.
Result<bool> rewrite_manifest(const std::string& dir, const Manifest& m);

}  // namespace merian
