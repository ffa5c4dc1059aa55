// A library of assets through the real command line (issue 27, point 6): `bake LIB/` bakes every
// file under the folder that baker/asset_formats.h names, into PACK/<path below LIB without the
// extension>/; `--shard K/N` bakes every Nth and lists them in PACK/index.shard-K-of-N.json;
// `index merge` joins the shards' indexes. Three shards merged give what one bake gives, byte for
// byte; bad shards, an empty folder, clashing names and clashing indexes are one error line each.
#include <algorithm>
#include <chrono>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <string>

#include <gtest/gtest.h>

#include "cli_fixture.h"
#include "core/mesh_writer.h"
#include "core/pack.h"
#include "core/pack_index.h"
#include "demo_scenes/shapes.h"

namespace boxcast::test {
namespace {

namespace fs = std::filesystem;

const std::string kSmall = " --resolution 32 --cube-resolution 16";

// An octahedron as OFF: a second format in the library.
const char* kOctahedronOff =
    "OFF\n6 8 0\n1 0 0\n-1 0 0\n0 1 0\n0 -1 0\n0 0 1\n0 0 -1\n"
    "3 0 2 4\n3 2 1 4\n3 1 3 4\n3 3 0 4\n3 2 0 5\n3 1 2 5\n3 3 1 5\n3 0 3 5\n";

// OpenImageIO stamps every EXR it writes with the time it wrote it (its DateTime, the header
// attribute capDate, a 19-character string): the one thing two bakes of one asset at different
// times cannot share.
// Its value is blanked; the rest of the file (every other attribute, the compressed pixels) is
// compared byte for byte.
std::string withoutDateTime(std::string bytes) {
  const std::string key("capDate\0string\0", 15);
  const size_t at = bytes.find(key);
  if (at == std::string::npos || at + key.size() + 4 > bytes.size()) return bytes;
  uint32_t size = 0;  // little-endian, as OpenEXR writes it
  std::memcpy(&size, bytes.data() + at + key.size(), 4);
  const size_t value = at + key.size() + 4;
  if (value + size <= bytes.size()) std::fill_n(bytes.begin() + static_cast<std::ptrdiff_t>(value), size, '\0');
  return bytes;
}

class BakeLibrary : public CliFixture {
 protected:
  void writeFile(const std::string& name, const std::string& text) {
    fs::create_directories((dir_ / name).parent_path());
    write(name, text);
  }
  void writeMesh(const std::string& name, const TriangleMesh& mesh) {
    fs::create_directories((dir_ / name).parent_path());
    writeObj(mesh, dir_ / name);
  }

  // Five assets in subfolders (two with the stem "ball"), and files that are not assets: a
  // material library, a texture, a buffer, notes, a hidden folder and a macOS "._" leftover
  // (both of which would fail to bake if they were picked up).
  void writeLibrary() {
    writeMesh("lib/box.obj", makeCube(1.0f));
    writeMesh("lib/rocks/ball.obj", makeSphere(1.0f, 12));
    writeMesh("lib/rocks/big/ball.obj", makeSphere(1.5f, 16));
    writeFile("lib/rocks/pebble.off", kOctahedronOff);
    writeMesh("lib/shells/ring.obj", makeTorus(1.0f, 0.3f, 24, 12));
    writeFile("lib/rocks/ball.mtl", "newmtl stone\nKd 0.5 0.5 0.5\n");
    writeFile("lib/textures/stone.png", "not really a PNG");
    writeFile("lib/shells/ring.bin", std::string(64, '\0'));
    writeFile("lib/notes.txt", "rocks and shells\n");
    writeFile("lib/.cache/ghost.obj", "garbage");
    writeFile("lib/rocks/._ball.obj", "garbage");
  }

  // Every file below `root` by its path there, with its bytes (an EXR's without its DateTime).
  std::map<std::string, std::string> filesBelow(const fs::path& root) {
    std::map<std::string, std::string> files;
    for (const auto& entry : fs::recursive_directory_iterator(root))
      if (entry.is_regular_file()) {
        std::string bytes = slurp(entry.path());
        if (entry.path().extension() == ".exr") bytes = withoutDateTime(std::move(bytes));
        files[entry.path().lexically_relative(root).generic_string()] = std::move(bytes);
      }
    return files;
  }

  static std::vector<std::string> namesIn(const std::vector<PackIndexEntry>& entries) {
    std::vector<std::string> names;
    for (const PackIndexEntry& e : entries) names.push_back(e.name);
    return names;
  }

  // Exit status 2, exactly one line on stderr, and it names `what`.
  static void expectOneErrorLine(const CliRun& r, const std::string& what) {
    EXPECT_EQ(r.status, 2) << r.err;
    ASSERT_FALSE(r.err.empty());
    EXPECT_EQ(r.err.find('\n'), r.err.size() - 1) << "more than one line:\n" << r.err;
    EXPECT_NE(r.err.find(what), std::string::npos) << r.err;
  }
};

TEST_F(BakeLibrary, ThreeShardsMergedAreOneBakeByteForByte) {
  writeLibrary();
  const auto start = std::chrono::steady_clock::now();
  const CliRun whole = boxcast("bake lib/ -o whole" + kSmall);
  ASSERT_EQ(whole.status, 0) << whole.err;
  EXPECT_NE(whole.err.find("bake: lib/: 5 assets"), std::string::npos) << whole.err;
  EXPECT_NE(whole.err.find("[5/5] baked "), std::string::npos) << whole.err;  // the progress count
  const std::vector<std::string> all = {"box", "rocks/ball", "rocks/big/ball", "rocks/pebble", "shells/ring"};
  EXPECT_EQ(namesIn(readPackIndex(dir_ / "whole")), all);
  for (const std::string& name : all) EXPECT_NO_THROW(readPack(dir_ / "whole" / name)) << name;

  // Sorted by path: box.obj, rocks/ball.obj, rocks/big/ball.obj, rocks/pebble.off, shells/ring.obj;
  // shard K takes the places i with i % 3 == K - 1.
  const std::vector<std::vector<std::string>> shares = {
      {"box", "rocks/pebble"}, {"rocks/ball", "shells/ring"}, {"rocks/big/ball"}};
  std::string indexes;
  for (int k = 1; k <= 3; ++k) {
    SCOPED_TRACE(k);
    const std::string shard = std::to_string(k) + "/3";
    const CliRun r = boxcast("bake lib/ --shard " + shard + " -o sharded" + kSmall);
    ASSERT_EQ(r.status, 0) << r.err;
    EXPECT_NE(r.err.find("shard " + shard + " bakes " + std::to_string(shares[k - 1].size()) + " of them"),
              std::string::npos)
        << r.err;
    const std::string index = "sharded/index.shard-" + std::to_string(k) + "-of-3.json";
    EXPECT_EQ(namesIn(readPackIndexFile(dir_ / index)), shares[k - 1]);  // its own packs only
    indexes += " " + index;
  }
  EXPECT_FALSE(fs::exists(dir_ / "sharded" / "index.json")) << "the shards leave index.json to the merge";
  const CliRun merged = boxcast("index merge" + indexes + " -o sharded/index.json");
  ASSERT_EQ(merged.status, 0) << merged.err;
  EXPECT_NE(merged.out.find("merged 5 packs from 3 indexes"), std::string::npos) << merged.out;
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::printf("one bake of 5 assets, then 3 shards and the merge: %.2f s\n", seconds);

  std::map<std::string, std::string> sharded = filesBelow(dir_ / "sharded");
  for (int k = 1; k <= 3; ++k) sharded.erase("index.shard-" + std::to_string(k) + "-of-3.json");
  const std::map<std::string, std::string> one = filesBelow(dir_ / "whole");
  ASSERT_GT(one.size(), 5u * 3u);
  std::vector<std::string> only_one, only_sharded, different;
  for (const auto& [path, bytes] : one) {
    const auto it = sharded.find(path);
    if (it == sharded.end())
      only_one.push_back(path);
    else if (it->second != bytes)
      different.push_back(path);
  }
  for (const auto& [path, bytes] : sharded)
    if (!one.contains(path)) only_sharded.push_back(path);
  EXPECT_TRUE(only_one.empty()) << "missing from the shards: " << ::testing::PrintToString(only_one);
  EXPECT_TRUE(only_sharded.empty()) << "only in the shards: " << ::testing::PrintToString(only_sharded);
  EXPECT_TRUE(different.empty()) << "different bytes: " << ::testing::PrintToString(different);
  EXPECT_EQ(slurp(dir_ / "sharded" / "index.json"), slurp(dir_ / "whole" / "index.json"));

  // A shard run again finds its packs up to date, and the same merge gives the same index.
  const CliRun again = boxcast("bake lib/ --shard 2/3 -o sharded" + kSmall);
  ASSERT_EQ(again.status, 0) << again.err;
  EXPECT_NE(again.err.find("[2/2] lib/"), std::string::npos) << again.err;
  EXPECT_EQ(again.err.find("baked "), std::string::npos) << again.err;
  ASSERT_EQ(boxcast("index merge" + indexes + " -o sharded/").status, 0);  // a folder: its index.json
  EXPECT_EQ(slurp(dir_ / "sharded" / "index.json"), slurp(dir_ / "whole" / "index.json"));
}

// Each shard in a folder of its own (no shared file system): the merged index, in the folder
// above them, names each pack's folder from there.
TEST_F(BakeLibrary, ShardsInFoldersOfTheirOwnMergeIntoTheFolderAbove) {
  writeMesh("lib/a/cube.obj", makeCube(1.0f));
  writeFile("lib/b/pebble.off", kOctahedronOff);
  for (int k = 1; k <= 2; ++k) {
    const CliRun r = boxcast("bake lib --shard " + std::to_string(k) + "/2 -o out/part" + std::to_string(k) + kSmall);
    ASSERT_EQ(r.status, 0) << r.err;
  }
  const CliRun merged =
      boxcast("index merge out/part1/index.shard-1-of-2.json out/part2/index.shard-2-of-2.json -o out/index.json");
  ASSERT_EQ(merged.status, 0) << merged.err;
  const std::vector<PackIndexEntry> index = readPackIndex(dir_ / "out");
  ASSERT_EQ(index.size(), 2u);
  EXPECT_EQ(index[0].name, "a/cube");
  EXPECT_EQ(index[0].folder, "part1/a/cube");
  EXPECT_EQ(index[1].folder, "part2/b/pebble");
  EXPECT_EQ(findInPackIndex(dir_ / "out", "b/pebble"), dir_ / "out/part2/b/pebble");
  EXPECT_NO_THROW(readPack(dir_ / "out" / index[1].folder));

  // Merged into one of the shards' folders, the other's packs lie outside it: refused.
  const CliRun outside =
      boxcast("index merge out/part1/index.shard-1-of-2.json out/part2/index.shard-2-of-2.json -o out/part1/all.json");
  expectOneErrorLine(outside, "out/part2/index.shard-2-of-2.json: pack 'b/pebble'");
  EXPECT_NE(outside.err.find("outside"), std::string::npos) << outside.err;
  EXPECT_FALSE(fs::exists(dir_ / "out/part1/all.json"));
}

TEST_F(BakeLibrary, BadShardIsOneErrorLineNamingTheFlag) {
  writeMesh("lib/cube.obj", makeCube(1.0f));
  for (const std::string shard : {"0/3", "4/3", "1/0", "a/3", "3", "1/3/2", "-1/3", "/3", "1.5/3", "99999999/99999999", "''"}) {
    SCOPED_TRACE(shard);
    const CliRun r = boxcast("bake lib/ --shard " + shard + " -o packs" + kSmall);
    expectOneErrorLine(r, "--shard");
    EXPECT_FALSE(fs::exists(dir_ / "packs"));
  }
  // A shard of something that is not a folder.
  const CliRun file = boxcast("bake lib/cube.obj --shard 1/2 -o packs" + kSmall);
  expectOneErrorLine(file, "--shard: only with a folder");
  EXPECT_FALSE(fs::exists(dir_ / "packs"));
  // A folder is baked alone.
  const CliRun mixed = boxcast("bake lib/ lib/cube.obj -o packs" + kSmall);
  expectOneErrorLine(mixed, "lib/: a folder is baked alone");
  EXPECT_FALSE(fs::exists(dir_ / "packs"));
}

TEST_F(BakeLibrary, AFolderWithoutAssetsIsOneErrorLineNamingIt) {
  fs::create_directories(dir_ / "bare");
  const CliRun bare = boxcast("bake bare/ -o packs" + kSmall);
  expectOneErrorLine(bare, "bare/: no file boxcast reads");
  EXPECT_NE(bare.err.find(".obj"), std::string::npos) << "lists what it reads: " << bare.err;
  // Files beside assets, a hidden folder's mesh and a "._" leftover are not assets.
  writeFile("textures/stone.png", "png");
  writeFile("textures/stone.mtl", "newmtl stone\n");
  writeFile("textures/mesh.bin", "bin");
  writeFile("textures/.git/old.obj", "v 0 0 0\n");
  writeFile("textures/._stone.obj", "junk");
  const CliRun textures = boxcast("bake textures --shard 1/2 -o packs" + kSmall);
  expectOneErrorLine(textures, "textures: no file boxcast reads");
  EXPECT_FALSE(fs::exists(dir_ / "packs"));
}

TEST_F(BakeLibrary, ClashingPackFoldersAreRefusedBeforeAnythingBakes) {
  writeMesh("lib/rock.obj", makeCube(1.0f));
  writeFile("lib/rock.off", kOctahedronOff);
  const CliRun same = boxcast("bake lib/ -o packs" + kSmall);
  expectOneErrorLine(same, "lib/rock.off: has the name 'rock' of lib/rock.obj");
  EXPECT_FALSE(fs::exists(dir_ / "packs"));

  // LIB/rocks.obj's pack folder would hold LIB/rocks/granite.obj's, and rebaking it would drop it.
  fs::remove(dir_ / "lib/rock.off");
  writeMesh("lib/rocks.obj", makeCube(1.0f));
  writeMesh("lib/rocks/granite.obj", makeSphere(1.0f, 8));
  const CliRun nested = boxcast("bake lib/ --shard 1/3 -o packs" + kSmall);
  expectOneErrorLine(nested, "lib/rocks/granite.obj: would bake into the pack folder 'rocks/granite', inside the "
                             "pack folder 'rocks' of lib/rocks.obj");
  EXPECT_FALSE(fs::exists(dir_ / "packs"));
}

// More shards than assets: a shard with nothing to do says so and writes an empty index; a
// library of one asset still bakes into PACK/<name>/ with an index.
TEST_F(BakeLibrary, AShardWithNothingToDoWritesAnEmptyIndex) {
  writeMesh("lib/solo/cube.obj", makeCube(1.0f));
  const CliRun idle = boxcast("bake lib/ --shard 2/2 -o packs" + kSmall);
  ASSERT_EQ(idle.status, 0) << idle.err;
  EXPECT_NE(idle.err.find("shard 2/2 bakes 0 of them"), std::string::npos) << idle.err;
  EXPECT_TRUE(readPackIndexFile(dir_ / "packs/index.shard-2-of-2.json").empty());
  const CliRun one = boxcast("bake lib/ -o packs" + kSmall);
  ASSERT_EQ(one.status, 0) << one.err;
  EXPECT_EQ(namesIn(readPackIndex(dir_ / "packs")), std::vector<std::string>{"solo/cube"});
  EXPECT_NO_THROW(readPack(dir_ / "packs/solo/cube"));
}

class IndexMerge : public BakeLibrary {
 protected:
  static PackIndexEntry entry(const std::string& name, const std::string& folder, const std::string& settings = "r=32") {
    PackIndexEntry e;
    e.name = name;
    e.folder = folder;
    e.source = "/lib/" + name + ".obj";
    e.settings = settings;
    e.automatic = "planar";
    e.report = {RepresentationReport{"planar", 0.0, 2, 14, 0.99, 0.001, 1e-4, 2e-3}};
    return e;
  }
};

TEST_F(IndexMerge, IdenticalDuplicatesAreOneEntryAndDifferentOnesAnError) {
  writePackIndexFile(dir_ / "packs/index.shard-1-of-2.json", {entry("box", "box"), entry("rock", "rock")});
  writePackIndexFile(dir_ / "packs/index.shard-2-of-2.json", {entry("ring", "ring")});
  writePackIndexFile(dir_ / "packs/again.json", {entry("rock", "rock")});  // shard 1 run again
  const CliRun ok = boxcast(
      "index merge packs/index.shard-1-of-2.json packs/index.shard-2-of-2.json packs/again.json -o packs/index.json");
  ASSERT_EQ(ok.status, 0) << ok.err;
  EXPECT_EQ(namesIn(readPackIndex(dir_ / "packs")), (std::vector<std::string>{"box", "ring", "rock"}));

  // One name, other settings: the error names both files and the field.
  writePackIndexFile(dir_ / "packs/other.json", {entry("rock", "rock", "r=64")});
  fs::remove(dir_ / "packs/index.json");
  const CliRun differs = boxcast("index merge packs/index.shard-1-of-2.json packs/other.json -o packs/index.json");
  expectOneErrorLine(differs, "packs/other.json: pack 'rock' differs from the pack of that name in "
                              "packs/index.shard-1-of-2.json (field 'settings')");
  EXPECT_FALSE(fs::exists(dir_ / "packs/index.json")) << "no index written";

  // One name in two folders, and one folder under two names.
  writePackIndexFile(dir_ / "packs/moved.json", {entry("rock", "stones/rock")});
  expectOneErrorLine(boxcast("index merge packs/index.shard-1-of-2.json packs/moved.json -o packs/index.json"),
                     "(field 'folder')");
  writePackIndexFile(dir_ / "packs/alias.json", {entry("stone", "rock")});
  expectOneErrorLine(boxcast("index merge packs/index.shard-1-of-2.json packs/alias.json -o packs/index.json"),
                     "packs/alias.json: pack 'stone' has the folder 'rock' of pack 'rock' in packs/index.shard-1-of-2.json");
  EXPECT_FALSE(fs::exists(dir_ / "packs/index.json"));
}

TEST_F(IndexMerge, BadInputsAndTheCommandLine) {
  writeFile("packs/broken.json", "{");
  expectOneErrorLine(boxcast("index merge packs/broken.json -o packs/index.json"), "packs/broken.json: malformed JSON");
  expectOneErrorLine(boxcast("index merge packs/gone.json -o packs/index.json"), "packs/gone.json: no such file");
  EXPECT_FALSE(fs::exists(dir_ / "packs/index.json"));
  EXPECT_EQ(boxcast("index merge packs/broken.json").status, 2);  // no -o
  EXPECT_EQ(boxcast("index").status, 2);                          // no subcommand
  const CliRun help = boxcast("index merge --help");
  EXPECT_EQ(help.status, 0);
  EXPECT_NE(help.out.find("--out"), std::string::npos) << help.out;
  const CliRun top = boxcast("--help");
  EXPECT_NE(top.out.find("index"), std::string::npos) << top.out;
}

}  // namespace
}  // namespace boxcast::test
