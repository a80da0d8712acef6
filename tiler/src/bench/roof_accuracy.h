// Roof accuracy against LoD2 ground truth (tiler/README.md, the roof accuracy
// table): for every BuildingPart of a CityJSON model with a LoD2
// solid, our roof is built from its ground polygon, eaves/ridge heights and
// roofType (exactly what read_cityjson gives the tiler), per method, and
// compared with the model's RoofSurfaces on a regular grid over the
// footprint: vertical RMSE of z(x, y), the highest roof surface hit by a
// vertical ray, ours against theirs. Used by merian-roof-bench
// (scripts/bench/roofs.sh) and the accuracy test.
#pragma once
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "merian/pipeline.h"

namespace merian::bench {

struct RoofMethod {
  std::string name;       // "skeleton", "skeleton_simplified", "flat", "plausible", "skeleton_across"
  double tolerance = 0;   // m, skeleton_simplified only
  std::string label() const;
};

struct AccuracyOptions {
  double grid = 0.5;          // m between samples
  int skeleton_workers = 1;   // forked skeleton processes (the tiler's default isolation); 0 in-process
  bool parts_only = true;     // BuildingParts only (Den Haag: 1,653); false adds Buildings with their own solid
};

struct BuildingScore {
  std::string id, roof_type;  // roofType code as given
  double rmse = 0;            // m
  double ms = 0;              // build_lod2 wall time
  double missing = 0;         // fraction of samples where our roof is absent (counted as z = 0)
  std::string method;         // RoofOutcome::method we got
  bool ok = true;             // build_lod2 succeeded
};

struct MethodScores {
  RoofMethod method;
  std::vector<BuildingScore> buildings;
  long no_samples = 0;  // parts without a grid sample inside (smaller than a cell or two)
};

// A roof face of the ground truth: ENU metres, z above the part's ground,
// with its plane (n · p = d, n.z > 0).
struct TruthFace {
  Polygon poly;  // xy
  Vec3 n;
  double d = 0;
};
// One part: what the tiler gets (the Building) and the real roof.
struct Truth {
  Building building;
  std::string roof_type;  // roofType code
  std::vector<TruthFace> roof;
};
struct Dataset {
  std::vector<Truth> parts;
  long party_walls = 0;  // parts with a party-wall ridge direction (find_party_walls over every part built)
  long no_footprint = 0, no_roof = 0;  // parts left out: footprint repaired away (< 0.5 m²), no non-vertical roof face
};
Result<Dataset> load_truth(const std::string& city_json, const AccuracyOptions& opt);

MethodScores score_method(const Dataset& data, const RoofMethod& m, const AccuracyOptions& opt);

// Median / 90th percentile of rmse over a subset ("all", "non_flat", per roofType), ms, counts.
nlohmann::json summarise(const MethodScores& s);
double median_rmse(const MethodScores& s, bool non_flat_only);

}  // namespace merian::bench
