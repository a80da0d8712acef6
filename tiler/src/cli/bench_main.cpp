// merian-tiler-bench INPUT... : measurements behind scripts/bench/tiler.sh,
// printed as JSON on stdout.
//  - end-to-end in-process runs (no process start): buildings/s, stage times;
//  - Draco position quantisation sweep: bytes per building vs the largest and
//    RMS distance of a decoded vertex from the exact (pre-Draco) vertex
//    positions of its building;
//  - Draco encoder speed sweep: bytes per building vs encode time.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <map>
#include <thread>
#include <sys/resource.h>
#include <unistd.h>

#include "merian/exit_codes.h"
#include "merian/tile_reader.h"
#include "merian/tiler.h"

using namespace merian;
using json = nlohmann::json;
using Clock = std::chrono::steady_clock;

namespace {

double cpu_ms() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return (u.ru_utime.tv_sec + u.ru_stime.tv_sec) * 1e3 + (u.ru_utime.tv_usec + u.ru_stime.tv_usec) / 1e3;
}

// Largest and RMS distance from each decoded vertex to the nearest exact
// vertex of the same feature, in metres.
void vertex_error(const TileContent& c, const DecodedPrimitive& d, double& max_err, double& sum2, std::size_t& n) {
  std::map<uint32_t, std::vector<const float*>> by_feature;
  for (std::size_t v = 0; v < c.mesh.vertex_count(); ++v) by_feature[c.mesh.feature_ids[v]].push_back(&c.mesh.positions[3 * v]);
  for (std::size_t v = 0; v < d.feature_ids.size(); ++v) {
    const float* p = &d.positions[3 * v];
    double best = 1e300;
    for (const float* q : by_feature[d.feature_ids[v]]) {
      const double dx = p[0] - q[0], dy = p[1] - q[1], dz = p[2] - q[2];
      best = std::min(best, dx * dx + dy * dy + dz * dz);
    }
    max_err = std::max(max_err, std::sqrt(best));
    sum2 += best;
    ++n;
  }
}

}  // namespace

int main(int argc, char** argv) {
  TilerOptions opt;
  int runs = 5;
  for (int i = 1; i < argc; ++i) {
    std::string a = argv[i];
    if (a == "--runs" && i + 1 < argc) runs = std::atoi(argv[++i]);
    else opt.inputs.push_back(a);
  }
  if (opt.inputs.empty()) {
    std::cerr << "usage: merian-tiler-bench [--runs N] INPUT...\n";
    return kExitArgs;
  }
  json out;

  // ---- end to end, in process
  const auto dir = std::filesystem::temp_directory_path() / ("merian-bench-" + std::to_string(getpid()));
  opt.output = dir.string();
  std::vector<json> reports;
  std::vector<double> cpu;
  for (int r = 0; r < runs; ++r) {
    const double c0 = cpu_ms();
    auto res = run_tiler(opt);
    cpu.push_back(cpu_ms() - c0);
    if (!res.errors.empty()) {
      std::cerr << "merian-tiler-bench: " << res.errors.front() << "\n";
      return kExitRead;
    }
    reports.push_back(res.value->report);
  }
  std::filesystem::remove_all(dir);
  std::sort(reports.begin(), reports.end(), [](const json& a, const json& b) {
    return a["timings_ms"]["total"].get<double>() < b["timings_ms"]["total"].get<double>();
  });
  const json& median = reports[reports.size() / 2];
  const double buildings = median["counts"]["buildings_out"];
  std::sort(cpu.begin(), cpu.end());
  out["end_to_end"] = {{"runs", runs},
                       {"buildings_out", buildings},
                       {"buildings_in", median["counts"]["buildings_in"]},
                       {"threads", std::thread::hardware_concurrency()},
                       {"median_total_ms", median["timings_ms"]["total"]},
                       {"best_total_ms", reports.front()["timings_ms"]["total"]},
                       {"buildings_per_s_median", buildings / median["timings_ms"]["total"].get<double>() * 1000},
                       {"buildings_per_s_best", buildings / reports.front()["timings_ms"]["total"].get<double>() * 1000},
                       {"median_timings_ms", median["timings_ms"]},
                       // CPU time (all threads): stable when the machine is shared
                       {"median_cpu_ms", cpu[cpu.size() / 2]},
                       {"buildings_per_cpu_s", buildings / cpu[cpu.size() / 2] * 1000},
                       {"glb_bytes", median["counts"]["glb_bytes"]},
                       {"glb_bytes_per_building", median["counts"]["glb_bytes"].get<double>() / buildings}};

  // ---- sweeps over the same tile contents
  auto prep = prepare(opt);
  if (!prep.ok()) return kExitRead;
  // the contents the run encodes (build_tile: model, edges, records, shadow volumes)
  std::vector<TileContent> contents;
  for (TileNode* l : tile_leaves(prep.value->root)) contents.push_back(build_tile(*l, prep.value->buildings, opt).content);

  // where the bytes go, at the default options: JSON chunk, Draco geometry,
  // outline indices, MERIAN_npr_edges, shadow volumes, property table
  {
    double json_b = 0, draco_b = 0, outline_b = 0, npr_b = 0, shadow_b = 0, props_b = 0;
    for (const auto& c : contents) {
      auto glb = write_glb(c, opt.encode);
      if (!glb.ok()) return kExitEncode;
      auto d = read_glb_bytes(*glb.value);
      const json& g = d.value->gltf;
      const auto& views = g["bufferViews"];
      const json& prim = g["meshes"][0]["primitives"][0];
      std::vector<int> npr_views;
      for (const auto& [k, acc] : prim["extensions"]["MERIAN_npr_edges"].items())
        if (k != "indices") npr_views.push_back(g["accessors"][acc.get<int>()]["bufferView"].get<int>());
      const int shadow_view =
          g["meshes"].size() > 1 ? g["meshes"][1]["primitives"][0]["extensions"]["KHR_draco_mesh_compression"]["bufferView"].get<int>() : -1;
      json_b += glb.value->size() - 28.0;  // minus headers; the BIN part is subtracted below
      for (std::size_t v = 0; v < views.size(); ++v) {
        const double n = views[v]["byteLength"].get<double>();
        json_b -= n;
        const int vi = static_cast<int>(v);
        (v == 0 ? draco_b
         : v == 1 ? outline_b
         : vi == shadow_view ? shadow_b
         : std::count(npr_views.begin(), npr_views.end(), vi) ? npr_b
                                                               : props_b) += n;
      }
    }
    out["bytes_per_building_by_part"] = {{"json_and_padding", json_b / buildings},
                                         {"draco_geometry", draco_b / buildings},
                                         {"outline_indices", outline_b / buildings},
                                         {"npr_edges", npr_b / buildings},
                                         {"shadow_volumes", shadow_b / buildings},
                                         {"property_table", props_b / buildings}};
  }

  json sweep = json::array();
  for (int bits = 10; bits <= 16; ++bits) {
    EncodeOptions e = opt.encode;
    e.position_bits = bits;
    std::size_t bytes = 0, n = 0;
    double max_err = 0, sum2 = 0;
    for (const auto& c : contents) {
      auto glb = write_glb(c, e);
      if (!glb.ok()) return kExitEncode;
      bytes += glb.value->size();
      auto d = read_glb_bytes(*glb.value);
      if (!d.ok()) return kExitEncode;
      vertex_error(c, d.value->primitives[0], max_err, sum2, n);
    }
    sweep.push_back({{"position_bits", bits},
                     {"bytes_per_building", bytes / buildings},
                     {"max_vertex_error_mm", max_err * 1000},
                     {"rms_vertex_error_mm", std::sqrt(sum2 / n) * 1000}});
  }
  out["quantisation_sweep"] = sweep;

  json speeds = json::array();
  for (int speed : {0, 3, 5, 7, 10}) {
    EncodeOptions e = opt.encode;
    e.speed = speed;
    std::size_t bytes = 0;
    double best = 1e300;
    for (int r = 0; r < 3; ++r) {
      bytes = 0;
      const auto t = Clock::now();
      for (const auto& c : contents) bytes += write_glb(c, e).value->size();
      best = std::min(best, std::chrono::duration<double, std::milli>(Clock::now() - t).count());
    }
    speeds.push_back({{"draco_speed", speed}, {"bytes_per_building", bytes / buildings}, {"encode_ms", best}});
  }
  out["draco_speed_sweep"] = speeds;
  out["input"] = opt.inputs;
  std::cout << out.dump(2) << "\n";
  return 0;
}
