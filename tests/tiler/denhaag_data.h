// The Den Haag LoD2 city model (licensed: read in place, never copied into
// the repository): unzipped once per test process into a temp directory.
#pragma once
#include <cstdlib>
#include <filesystem>
#include <string>
#include <unistd.h>

#ifndef MERIAN_DENHAAG_ZIP
#define MERIAN_DENHAAG_ZIP "/work/shared/data/citymodel/DenHaag_01.city.json.zip"
#endif

namespace merian::test {

// Path of DenHaag_01.city.json, or "" (with `why`) if the zip is absent or unzip failed.
inline std::string denhaag_city_json(std::string& why) {
  static std::string path, error;
  static bool done = false;
  if (!done) {
    done = true;
    const char* env = std::getenv("MERIAN_DENHAAG_ZIP");
    const std::string zip = env && *env ? env : MERIAN_DENHAAG_ZIP;
    if (!std::filesystem::exists(zip)) {
      error = zip + " is absent (set MERIAN_DENHAAG_ZIP)";
    } else {
      static std::filesystem::path dir;
      dir = std::filesystem::temp_directory_path() / ("merian-denhaag-" + std::to_string(getpid()));
      std::filesystem::create_directories(dir);
      // the licensed copy lives only as long as the test process
      std::atexit([] { std::error_code ec; std::filesystem::remove_all(dir, ec); });
      const std::string cmd = "unzip -o -q '" + zip + "' -d '" + dir.string() + "'";
      const auto file = dir / "DenHaag_01.city.json";
      if (std::system(cmd.c_str()) != 0 || !std::filesystem::exists(file)) error = "unzip of " + zip + " failed";
      else path = file.string();
    }
  }
  why = error;
  return path;
}

}  // namespace merian::test
