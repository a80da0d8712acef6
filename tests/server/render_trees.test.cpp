// Tree tiles in the server's renderer (docs/tile-format.md "Trees"): the tiler
// tiles tests/data/tiler/trees.osm; load_tile_meshes gives every instance of the
// prototypes as one mesh, with its edge records and one shadow volume over all of
// them, each instance's vertices carrying its row (every row drawn).
#include <gtest/gtest.h>

#include <filesystem>
#include <set>

#include "merian/tile_reader.h"
#include "merian/tiler.h"
#include "render_test_util.h"
#include "tile_mesh.h"

namespace merian::render {
namespace {

TEST(RenderTrees, EveryInstanceIsDrawnWithEdgesAndAShadowVolume) {
  TilerOptions opt;
  opt.inputs = {test::source_dir() + "/tests/data/tiler/trees.osm"};
  opt.output = (std::filesystem::temp_directory_path() / "merian-render-trees").string();
  std::filesystem::remove_all(opt.output);
  opt.threads = 1;
  auto run = run_tiler(opt);
  ASSERT_TRUE(run.ok()) << run.errors.front();
  std::size_t drawn = 0, files = 0;
  for (const auto& e : std::filesystem::recursive_directory_iterator(opt.output + "/tiles/trees")) {
    if (e.path().extension() != ".glb") continue;
    ++files;
    auto t = load_tile_meshes(e.path().string());
    ASSERT_TRUE(t.ok()) << t.errors.front();
    const MeshData& m = t.value->mesh;
    auto d = read_glb_file(e.path().string());
    ASSERT_TRUE(d.ok());
    const std::size_t rows = d.value->properties["count"];
    std::set<float> ids(m.feature_ids.begin(), m.feature_ids.end());
    EXPECT_EQ(ids.size(), rows) << e.path();
    EXPECT_EQ(*ids.rbegin(), float(rows - 1));
    EXPECT_EQ(m.surfaces.size(), m.positions.size() / 3) << "trunk wall, crown roof";
    EXPECT_GT(m.edges.size(), 13 * rows) << "principal edges of every instance";
    EXPECT_FALSE(t.value->shadow.indices.empty());
    std::set<float> casters(t.value->shadow.feature_ids.begin(), t.value->shadow.feature_ids.end());
    EXPECT_EQ(casters.size(), rows) << "every tree casts";
    drawn += rows;
  }
  EXPECT_GT(files, 0u);
  EXPECT_EQ(drawn, run.value->report["trees"]["planted"].get<std::size_t>());
  std::filesystem::remove_all(opt.output);
}

}  // namespace
}  // namespace merian::render
