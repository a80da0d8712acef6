// merian-roof-bench CITY.json [--grid M] [--tolerances 0.25,0.5,1,2]
//                   [--workers N] [--all-solids] [-o OUT.json]
// Roof accuracy and speed per method against a CityJSON LoD2 model
// (src/bench/roof_accuracy.h); JSON to OUT.json (or stdout), a summary on
// stderr. scripts/bench/roofs.sh runs it on the Den Haag model and charts it.
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <sstream>

#include "../bench/roof_accuracy.h"
#include "merian/exit_codes.h"

using namespace merian;
using json = nlohmann::json;

int main(int argc, char** argv) {
  std::string input, output;
  bench::AccuracyOptions opt;
  std::vector<double> tolerances = {0.25, 0.5, 1, 2};
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= argc) { std::cerr << a << " needs a value\n"; std::exit(kExitArgs); }
      return argv[++i];
    };
    if (a == "--grid") opt.grid = std::atof(value().c_str());
    else if (a == "--workers") opt.skeleton_workers = std::atoi(value().c_str());
    else if (a == "--all-solids") opt.parts_only = false;
    else if (a == "-o") output = value();
    else if (a == "--tolerances") {
      tolerances.clear();
      std::stringstream ss(value());
      for (std::string t; std::getline(ss, t, ',');) tolerances.push_back(std::atof(t.c_str()));
    } else if (a[0] != '-' && input.empty()) input = a;
    else { std::cerr << "usage: merian-roof-bench CITY.json [--grid M] [--tolerances a,b] [--workers N] [--all-solids] [-o OUT]\n"; return kExitArgs; }
  }
  if (input.empty() || !(opt.grid > 0)) { std::cerr << "merian-roof-bench: no input (or a bad --grid)\n"; return kExitArgs; }
  auto data = bench::load_truth(input, opt);
  if (!data.ok()) { std::cerr << data.errors.front() << "\n"; return kExitRead; }
  std::vector<bench::RoofMethod> methods = {{"skeleton", 0}};
  for (double t : tolerances) methods.push_back({"skeleton_simplified", t});
  methods.push_back({"flat", 0});
  methods.push_back({"plausible", 0});
  methods.push_back({"skeleton_across", 0});
  json out = {{"input", input}, {"grid_m", opt.grid}, {"skeleton_workers", opt.skeleton_workers},
              {"parts", data.value->parts.size()},
              {"party_wall_parts", data.value->party_walls},
              {"left_out", {{"no_footprint", data.value->no_footprint}, {"no_roof", data.value->no_roof}}},
              {"methods", json::array()}};
  for (const auto& m : methods) {
    const json s = bench::summarise(bench::score_method(*data.value, m, opt));
    std::fprintf(stderr, "%-26s median RMSE %.3f m (non-flat %.3f, p90 %.3f)  %.3f ms/building  %.0f buildings/s  failures %ld\n",
                 m.label().c_str(), s["rmse_m"]["all"]["median"].get<double>(), s["rmse_m"]["non_flat"]["median"].get<double>(),
                 s["rmse_m"]["non_flat"]["p90"].get<double>(), s["ms"]["median"].get<double>(), s["buildings_per_s"].get<double>(),
                 s["failures"].get<long>());
    out["methods"].push_back(s);
  }
  const std::string text = out.dump(2) + "\n";
  if (output.empty()) {
    std::cout << text;
  } else {
    std::ofstream f(output);
    f << text;
    if (!f) { std::cerr << output << ": cannot write\n"; return 120; }
  }
  return 0;
}
