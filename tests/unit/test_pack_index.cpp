// The pack index (core/pack_index.h): a batch bake writes PACK/index.json, a scene names a pack
// through it, and two meshes with one stem never overwrite each other.
#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>

#include "cli_fixture.h"
#include "core/accuracy_bar.h"
#include "core/input_error.h"
#include "core/mesh_writer.h"
#include "core/pack_index.h"
#include "demo_scenes/shapes.h"
#include "scene/scene.h"

namespace boxcast::test {
namespace {

namespace fs = std::filesystem;

class PackIndex : public CliFixture {
 protected:
  // Two small meshes baked as one batch into assets/ (fast settings; the report still runs).
  void bakeBatch(const std::string& extra = "") {
    writeObj(makeSphere(1.0f, 12), dir_ / "ball.obj");
    writeObj(makeTorus(1.0f, 0.3f, 24, 12), dir_ / "ring.obj");
    const CliRun r = boxcast("bake ball.obj ring.obj " + extra + " -o assets --resolution 32 --cube-resolution 16");
    ASSERT_EQ(r.status, 0) << r.err;
  }
};

TEST_F(PackIndex, RoundTripsEveryField) {
  RepresentationReport planar{"planar", 0.01, 6, 14, 0.981, 0.002, 1e-4, 2e-3};
  RepresentationReport cube{"cube", 0.02, 8, 14, 0.975, 0.004, 2e-4, 3e-3};
  PackManifest m;
  m.source_mesh = "/meshes/rock_03.obj";
  m.settings = "planar r=256 l=4 axis=auto + cube r=128 l=4 fit chosen_axis=y";
  m.report = {planar, cube};
  const PackIndexEntry written = packIndexEntry("rock_03", "rock_03", m);
  EXPECT_EQ(written.automatic, "planar");
  EXPECT_TRUE(written.meets_bar);
  writePackIndex(dir_, {written, packIndexEntry("cactus", "sub/cactus", m)});
  const std::vector<PackIndexEntry> read = readPackIndex(dir_);
  ASSERT_EQ(read.size(), 2u);
  EXPECT_EQ(read[0].name, "cactus");  // sorted by name
  const PackIndexEntry& e = read[1];
  EXPECT_EQ(e.name, "rock_03");
  EXPECT_EQ(e.folder, "rock_03");
  EXPECT_EQ(e.source, m.source_mesh);
  EXPECT_EQ(e.settings, m.settings);
  EXPECT_EQ(e.automatic, "planar");
  EXPECT_TRUE(e.meets_bar);
  ASSERT_EQ(e.report.size(), 2u);
  for (size_t k = 0; k < 2; ++k) {
    EXPECT_EQ(e.report[k].representation, m.report[k].representation);
    EXPECT_EQ(e.report[k].silhouette_iou, m.report[k].silhouette_iou);
    EXPECT_EQ(e.report[k].hole_fraction, m.report[k].hole_fraction);
    EXPECT_EQ(e.report[k].median_depth_error, m.report[k].median_depth_error);
    EXPECT_EQ(e.report[k].lost_surface_fraction, m.report[k].lost_surface_fraction);
  }
  EXPECT_EQ(findInPackIndex(dir_, "cactus"), dir_ / "sub/cactus");
  EXPECT_EQ(findInPackIndex(dir_, "missing"), std::nullopt);
}

TEST_F(PackIndex, MalformedIndexNamesItsField) {
  const auto refused = [&](const std::string& text, const std::string& expected) {
    write("index.json", text);
    try {
      readPackIndex(dir_);
      ADD_FAILURE() << "accepted: " << text;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(expected), std::string::npos) << e.what();
    }
  };
  const std::string head = R"({"format": "boxcast pack index", "version": 1, "packs": [)";
  const std::string entry = R"("source": "s", "settings": "t", "auto": "planar", "meets_bar": true, "report": {})";
  refused("{", "malformed JSON");
  refused(R"({"format": "other", "version": 1, "packs": []})", "not a pack index");
  refused(head + R"({"folder": "a", )" + entry + "}]}", "'packs[0].name': missing");
  refused(head + R"({"name": "a", "folder": "../a", )" + entry + "}]}", "'packs[0].folder'");
  refused(head + R"({"name": "a", "folder": "a", )" + entry + R"(}, {"name": "a", "folder": "b", )" + entry + "}]}",
          "'packs[1].name': 'a' twice");
}

// mergePackIndexes (`boxcast index merge`; its errors through the CLI in test_bake_library.cpp):
// each input's folders are re-expressed from the output's folder, and an index file of any name
// reads and writes as index.json does.
TEST_F(PackIndex, MergeReexpressesFoldersFromTheOutputsFolder) {
  PackManifest m;
  m.source_mesh = "/lib/a.obj";
  m.settings = "planar r=32 l=4 axis=auto";
  m.report = {RepresentationReport{"planar", 0.0, 2, 14, 0.99, 0.0, 1e-4, 2e-3}};
  writePackIndexFile(dir_ / "out/part1/index.shard-1-of-2.json", {packIndexEntry("a", "a", m)});
  writePackIndexFile(dir_ / "out/part2/index.shard-2-of-2.json", {packIndexEntry("rocks/b", "rocks/b", m)});
  EXPECT_FALSE(fs::exists(dir_ / "out/part1" / kPackIndexName));
  const std::vector<PackIndexEntry> merged = mergePackIndexes(
      {dir_ / "out/part1/index.shard-1-of-2.json", dir_ / "out/part2/index.shard-2-of-2.json"}, dir_ / "out/index.json");
  ASSERT_EQ(merged.size(), 2u);
  EXPECT_EQ(merged[0].folder, "part1/a");
  EXPECT_EQ(merged[1].name, "rocks/b");
  EXPECT_EQ(merged[1].folder, "part2/rocks/b");
  EXPECT_EQ(merged[1].settings, m.settings);
  // Written into part1/, part2's pack would lie outside the index's folder.
  EXPECT_THROW(mergePackIndexes({dir_ / "out/part2/index.shard-2-of-2.json"}, dir_ / "out/part1/index.json"),
               InputError);
}

TEST_F(PackIndex, BatchBakeWritesItAndASceneNamesPacksThroughIt) {
  bakeBatch();
  const std::vector<PackIndexEntry> index = readPackIndex(dir_ / "assets");
  ASSERT_EQ(index.size(), 2u);
  for (const PackIndexEntry& e : index) {
    SCOPED_TRACE(e.name);
    const PackManifest m = readPackManifest(dir_ / "assets" / e.folder);
    EXPECT_EQ(e.folder, e.name);
    EXPECT_EQ(e.source, m.source_mesh);
    EXPECT_EQ(e.settings, m.settings);
    EXPECT_EQ(e.automatic, automaticRepresentation(m.report, true, true));
    ASSERT_EQ(e.report.size(), m.report.size());
    EXPECT_EQ(e.report[0].silhouette_iou, m.report[0].silhouette_iou);
  }
  EXPECT_EQ(index[0].name, "ball");
  EXPECT_EQ(index[1].name, "ring");

  const std::string camera = R"("camera": {"eye": [0, 0, 5], "target": [0, 0, 0]}, )";
  write("scene.json", "{" + camera + R"("packs": [{"index": "assets/", "name": "ring"}, {"path": "assets/ball"}]})");
  const Scene scene = loadScene(dir_ / "scene.json");
  EXPECT_EQ(fs::path(scene.packs[0].path), fs::absolute(dir_ / "assets/ring").lexically_normal());
  EXPECT_EQ(fs::path(scene.packs[1].path), dir_ / "assets/ball");

  // An unknown name is one line naming the field, exit status 2.
  write("bad.json", R"({"camera": {"eye": [0, 0, 5], "target": [0, 0, 0]}, "packs": [{"index": "assets", "name": "rock_03"}],
                        "instances": [{"pack": 0, "position": [0, 0, 0]}]})");
  const CliRun r = boxcast("render bad.json --out out.png");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("field 'packs[0].name': no pack 'rock_03' in"), std::string::npos) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  write("both.json", "{" + camera + R"("packs": [{"index": "assets", "name": "ring", "path": "assets/ring"}]})");
  EXPECT_THROW(loadScene(dir_ / "both.json"), InputError);  // one way to name a pack
  write("name_only.json", "{" + camera + R"("packs": [{"name": "ring", "path": "assets/ring"}]})");
  EXPECT_THROW(loadScene(dir_ / "name_only.json"), InputError);
}

TEST_F(PackIndex, ALaterBatchKeepsTheEarlierPacksInTheIndex) {
  bakeBatch();
  writeObj(makeCube(1.0f), dir_ / "box.obj");
  writeObj(makeSphere(0.5f, 8), dir_ / "pebble.obj");
  const CliRun r = boxcast("bake box.obj pebble.obj -o assets --resolution 32 --cube-resolution 16");
  ASSERT_EQ(r.status, 0) << r.err;
  std::vector<std::string> names;
  for (const PackIndexEntry& e : readPackIndex(dir_ / "assets")) names.push_back(e.name);
  EXPECT_EQ(names, (std::vector<std::string>{"ball", "box", "pebble", "ring"}));
  fs::remove_all(dir_ / "assets/ring");  // gone from the folder: gone from the next index
  ASSERT_EQ(boxcast("bake box.obj pebble.obj -o assets --resolution 32 --cube-resolution 16").status, 0);
  names.clear();
  for (const PackIndexEntry& e : readPackIndex(dir_ / "assets")) names.push_back(e.name);
  EXPECT_EQ(names, (std::vector<std::string>{"ball", "box", "pebble"}));
}

TEST_F(PackIndex, TwoMeshesWithOneStemAreRefusedBeforeAnythingBakes) {
  writeObj(makeSphere(1.0f, 12), dir_ / "rock.obj");
  fs::create_directories(dir_ / "b");
  writeObj(makeCube(1.0f), dir_ / "b" / "rock.obj");
  const CliRun r = boxcast("bake rock.obj b/rock.obj -o assets --resolution 32 --cube-resolution 16");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("b/rock.obj: has the stem 'rock' of rock.obj"), std::string::npos) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_FALSE(fs::exists(dir_ / "assets")) << "nothing is written";
}

}  // namespace
}  // namespace boxcast::test
