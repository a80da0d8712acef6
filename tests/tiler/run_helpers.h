// Helpers for end-to-end tests: run the tiler into a fresh directory, then
// read everything back through the one tile reader.
#pragma once
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "merian/tile_reader.h"
#include "merian/tiler.h"

namespace merian::test {

std::string fresh_dir(const std::string& name);

struct Feature {
  std::string tile;
  uint32_t id;
  nlohmann::json row;  // property name → value
  bool geometry = false;  // has triangles
  double volume = 0;      // of its closed shell(s), m³
};

struct ReadBack {
  nlohmann::json tileset, report;
  std::vector<std::string> tiles;           // relative paths of .glb files (building and ground tiles)
  std::size_t ground_tiles = 0;             // of them under tiles/ground/: metadata checked, no building rows
  std::size_t tree_tiles = 0;               // of them under tiles/trees/: metadata checked, no building rows
  std::map<std::string, Feature> features;  // by source_id
  std::size_t duplicate_ids = 0;
  std::size_t triangles = 0, outline_pairs = 0;
  std::size_t outline_not_triangle_edges = 0;
  std::size_t features_not_closed = 0;  // with geometry, but not a closed shell
  std::size_t features_negative_volume = 0;
  std::vector<std::string> errors;
};

ReadBack read_back(const std::string& dir);

// Every file below dir, relative path → bytes.
std::map<std::string, std::string> files_of(const std::string& dir);

// A run of the merian-tiler binary through the shell.
struct Ran {
  int code = -1;     // exit status; 128 + signal when killed
  std::string text;  // what it wrote to the captured stream
};
enum class Capture { err, out };
// Runs merian-tiler with `args` (shell words), capturing stderr (the other
// stream is discarded) or stdout (stderr discarded).
Ran tiler(const std::string& args, Capture capture = Capture::err);

// tests/data/tiler/NAME
std::string data(const std::string& name);

// Hidden staging dirs (.NAME.tmp-*) beside `out`.
std::vector<std::string> leftovers(const std::string& out);

}  // namespace merian::test
