// `boxcast bench instances|fill|boids|effects|animation --quick` end to end, as a user runs
// them: the real binary under validation (a validation error makes a bench exit 1), its header,
// progress, CSV and PNG, and numbers that mean something: every drawn row has a positive, finite
// time and fill rate and covers pixels; the polygon peer covers what the impostors cover; the
// fill bench's object fills the screen, every search method is measured, and the trivial shader
// fills faster than any impostor. Bad flags are one line and exit 2.
#include <cmath>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include <gtest/gtest.h>

#include "../unit/cli_fixture.h"
#include "runtime/pipelines.h"

namespace boxcast::test {
namespace {

using Row = std::map<std::string, std::string>;

// RFC 4180 fields of one line (quoted fields may hold commas and doubled quotes).
std::vector<std::string> csvFields(const std::string& line) {
  std::vector<std::string> out(1);
  bool quoted = false;
  for (size_t i = 0; i < line.size(); ++i) {
    const char c = line[i];
    if (quoted && c == '"' && i + 1 < line.size() && line[i + 1] == '"') {
      out.back() += '"';
      ++i;
    } else if (c == '"') {
      quoted = !quoted;
    } else if (c == ',' && !quoted) {
      out.emplace_back();
    } else {
      out.back() += c;
    }
  }
  return out;
}

struct Csv {
  std::vector<std::string> comments;
  std::vector<Row> rows;
};

Csv readCsv(const std::filesystem::path& path) {
  Csv csv;
  std::ifstream in(path);
  std::vector<std::string> header;
  for (std::string line; std::getline(in, line);) {
    if (line.rfind("#", 0) == 0) {
      csv.comments.push_back(line);
      continue;
    }
    const std::vector<std::string> fields = csvFields(line);
    if (header.empty()) {
      header = fields;
      continue;
    }
    EXPECT_EQ(fields.size(), header.size()) << line;
    Row row;
    for (size_t i = 0; i < std::min(fields.size(), header.size()); ++i) row[header[i]] = fields[i];
    csv.rows.push_back(row);
  }
  return csv;
}

double number(const Row& row, const std::string& column) {
  const auto found = row.find(column);
  if (found == row.end() || found->second.empty()) return NAN;
  return std::stod(found->second);
}

bool isPng(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  char head[8] = {};
  in.read(head, 8);
  return in && std::string(head, 8) == std::string("\x89PNG\r\n\x1a\n", 8);
}

bool hasComment(const Csv& csv, const std::string& prefix) {
  for (const std::string& c : csv.comments)
    if (c.rfind(prefix, 0) == 0) return true;
  return false;
}

class BenchCli : public CliFixture {};

TEST_F(BenchCli, InstancesQuickMeasuresImpostorsAndTheirPolygonPeer) {
  const CliRun r = boxcast("bench instances --quick --csv inst.csv --plot inst.png");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("boxcast bench instances"), std::string::npos);
  EXPECT_NE(r.out.find("device: llvmpipe"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("resolution: 320x240"), std::string::npos) << "settings are printed: " << r.out;
  EXPECT_NE(r.out.find("vertex_ms: "), std::string::npos) << "how vertex cost is separated is said";
  EXPECT_NE(r.err.find("[instances 100%"), std::string::npos) << "progress reaches the end: " << r.err;
  EXPECT_TRUE(isPng(dir_ / "inst.png"));

  const Csv csv = readCsv(dir_ / "inst.csv");
  EXPECT_TRUE(hasComment(csv, "# device: llvmpipe"));
  ASSERT_EQ(csv.rows.size(), 2u * 2u * 3u) << "2 layouts x 2 counts x 3 methods";
  std::map<std::string, double> covered;  // layout/instances/method -> covered pixels
  std::set<std::string> methods;
  for (const Row& row : csv.rows) {
    const std::string key = row.at("layout") + "/" + row.at("instances") + "/" + row.at("method");
    methods.insert(row.at("method"));
    EXPECT_TRUE(row.at("note").empty()) << key << ": " << row.at("note");
    for (const char* column : {"frame_ms", "vertex_ms", "covered_px", "shaded_fragments", "mpix_per_s", "triangles"}) {
      const double v = number(row, column);
      EXPECT_TRUE(std::isfinite(v) && v > 0) << key << " " << column << " = " << v;
    }
    EXPECT_GE(number(row, "fragment_ms"), 0.0) << key;
    // Every covered pixel was shaded at least once, give or take rasterisation rules.
    EXPECT_GE(number(row, "fragments_per_covered_px"), 0.95) << key;
    EXPECT_LE(number(row, "coverage"), 1.0) << key;
    covered[key] = number(row, "covered_px");
  }
  EXPECT_EQ(methods, (std::set<std::string>{"impostor", "mesh-full", "mesh-lod"}));
  for (const std::string layout : {"fixed-size", "fixed-coverage"})
    for (const std::string n : {"300", "3000"}) {
      const double impostor = covered[layout + "/" + n + "/impostor"];
      // The same objects: full-detail meshes cover what the impostors cover, to a few per cent;
      // the simplified LODs lose a little silhouette, within the error the LOD rule allows.
      EXPECT_NEAR(covered[layout + "/" + n + "/mesh-full"] / impostor, 1.0, 0.04) << layout << " " << n;
      EXPECT_NEAR(covered[layout + "/" + n + "/mesh-lod"] / impostor, 1.0, 0.15) << layout << " " << n;
    }
  // Fixed coverage holds coverage still across N; fixed size lets it grow with N.
  auto coverage = [&](const std::string& layout, const std::string& n) -> double {
    for (const Row& row : csv.rows)
      if (row.at("layout") == layout && row.at("instances") == n && row.at("method") == "impostor")
        return number(row, "coverage");
    return double(NAN);
  };
  EXPECT_NEAR(coverage("fixed-coverage", "3000") / coverage("fixed-coverage", "300"), 1.0, 0.1);
  EXPECT_GT(coverage("fixed-size", "3000"), 5.0 * coverage("fixed-size", "300"));
}

TEST_F(BenchCli, FillQuickMeasuresEverySearchMethodBelowTheCeiling) {
  const CliRun r = boxcast("bench fill --quick --csv fill.csv --plot fill.png");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("boxcast bench fill"), std::string::npos);
  EXPECT_NE(r.out.find("device: llvmpipe"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("budgets (linear:refine steps): 4:4,10:8"), std::string::npos) << r.out;
  EXPECT_NE(r.err.find("[fill 100%"), std::string::npos) << r.err;
  EXPECT_TRUE(isPng(dir_ / "fill.png"));

  const Csv csv = readCsv(dir_ / "fill.csv");
  EXPECT_TRUE(hasComment(csv, "# device: llvmpipe"));
  // The ceiling, then per budget the march-only reference and every method.
  ASSERT_EQ(csv.rows.size(), 1u + (std::size(kSearchMethods) + 1u) * 2u);
  double ceiling = NAN;
  std::set<std::string> methods;
  for (const Row& row : csv.rows) {
    const double mpix = number(row, "mpix_per_s");
    EXPECT_TRUE(std::isfinite(mpix) && mpix > 0) << row.at("method") << " " << mpix;
    EXPECT_GT(number(row, "frame_ms"), 0.0);
    if (row.at("method") == "trivial shader") {
      ceiling = mpix;
      continue;
    }
    methods.insert(row.at("method"));
    // One object fills the 160x120 screen, and each of its pixels runs the shader once.
    EXPECT_GE(number(row, "covered_px"), 0.95 * 160 * 120) << row.at("method");
    if (row.at("method") == "minimal march") {
      EXPECT_EQ(number(row, "x_minimal"), 1.0);
      continue;
    }
    // Every method's row is held against the reference at its budget (a ratio of two timings: its
    // size is the bench's to report, not a test's to bound on a shared machine).
    EXPECT_TRUE(std::isfinite(number(row, "x_minimal")) && number(row, "x_minimal") > 0.0) << row.at("method");
    EXPECT_NEAR(number(row, "shaded_fragments"), 160.0 * 120.0, 160.0 * 120.0 * 0.02) << row.at("method");
  }
  for (SearchMethod m : kSearchMethods) EXPECT_EQ(methods.count(searchMethodName(m)), 1u) << searchMethodName(m);
  EXPECT_EQ(methods.count("minimal march"), 1u);
  ASSERT_TRUE(std::isfinite(ceiling));
  for (const Row& row : csv.rows) {
    if (row.at("method") == "trivial shader") continue;
    EXPECT_LT(number(row, "mpix_per_s"), ceiling) << row.at("method") << " fills faster than a constant";
  }
}

// The flock's bench: ms per step on the grid and by brute force on each thread count, and the
// demo's frame rendered; the grid beats brute force already at 4k boids.
TEST_F(BenchCli, BoidsQuickStepsGridAndBruteForceAndRendersTheFlock) {
  const CliRun r = boxcast("bench boids --quick --csv boids.csv --plot boids.png");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("boxcast bench boids"), std::string::npos);
  EXPECT_NE(r.out.find("device: llvmpipe"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("brute force: up to 4000 boids"), std::string::npos) << "settings are printed: " << r.out;
  EXPECT_NE(r.err.find("[boids 100%"), std::string::npos) << "progress reaches the end: " << r.err;
  EXPECT_TRUE(isPng(dir_ / "boids.png"));
  const Csv csv = readCsv(dir_ / "boids.csv");
  EXPECT_TRUE(hasComment(csv, "# device: llvmpipe"));
  std::set<std::string> cases;
  size_t frames = 0;
  for (const Row& row : csv.rows) {
    if (row.at("what") == "frame") {
      ++frames;
      EXPECT_GT(number(row, "frame_ms"), 0.0);
      EXPECT_GT(number(row, "drawn"), 100.0) << "the flock is in view";
      EXPECT_GE(number(row, "cpu_simulation_ms"), 0.0);
      continue;
    }
    cases.insert(row.at("boids") + "/" + row.at("search") + "/" + row.at("threads"));
    EXPECT_GT(number(row, "ms_per_step"), 0.0);
    EXPECT_GT(number(row, "neighbours_mean"), 1.0) << "a flock at the demo's density has neighbours";
    if (row.at("search") == "brute force" && row.at("boids") == "4000") {
      EXPECT_GT(number(row, "grid_speedup"), 2.0) << "the grid should win at 4k boids";
    }
  }
  EXPECT_EQ(cases.size(), 8u);  // 1k and 4k, grid and brute force, 1 and 2 threads
  EXPECT_EQ(frames, 1u);
}

// The effects' bench: every effect set on both scenes, side by side, each frame timed.
TEST_F(BenchCli, EffectsQuickTimesEveryEffectSetOnBothScenes) {
  const CliRun r = boxcast("bench effects --quick --csv effects.csv --plot effects.png");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("boxcast bench effects"), std::string::npos);
  EXPECT_NE(r.out.find("device: llvmpipe"), std::string::npos) << r.out;
  EXPECT_NE(r.err.find("[effects 100%"), std::string::npos) << "progress reaches the end: " << r.err;
  EXPECT_TRUE(isPng(dir_ / "effects.png"));
  const Csv csv = readCsv(dir_ / "effects.csv");
  EXPECT_TRUE(hasComment(csv, "# device: llvmpipe"));
  std::set<std::string> cases;
  for (const Row& row : csv.rows) {
    cases.insert(row.at("scene") + "/" + row.at("effects"));
    EXPECT_GT(number(row, "frame_ms"), 0.0);
    EXPECT_GT(number(row, "drawn"), 0.0);
    // The shadow map's pass is timed where the set draws one, and is 0 elsewhere.
    const std::string effects = row.at("effects");
    if (effects == "shadows" || effects == "all")
      EXPECT_GT(number(row, "shadow_map_ms"), 0.0) << effects;
    else
      EXPECT_EQ(number(row, "shadow_map_ms"), 0.0) << effects;
  }
  // object and ring; none, self-shadowing, shadows, absorption, reflection, refraction, all
  EXPECT_EQ(cases.size(), 14u);
}

// The animation bench: per clip the character's bytes and bake time per frame, per count the
// crowd's frame as impostors and as posed meshes, the same characters drawn by both.
TEST_F(BenchCli, AnimationQuickMeasuresTheCharacterAndTheCrowdAgainstPosedMeshes) {
  const CliRun r = boxcast("bench animation --quick --csv anim.csv");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("boxcast bench animation"), std::string::npos);
  EXPECT_NE(r.out.find("device: llvmpipe"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("resolution: 320x240"), std::string::npos) << "settings are printed: " << r.out;
  EXPECT_NE(r.err.find("[animation 100%"), std::string::npos) << "progress reaches the end: " << r.err;
  const Csv csv = readCsv(dir_ / "anim.csv");
  EXPECT_TRUE(hasComment(csv, "# device: llvmpipe"));
  EXPECT_TRUE(hasComment(csv, "# bake phases: "));
  std::set<std::string> clips, counts;
  for (const Row& row : csv.rows) {
    for (const char* column : {"what", "clip", "frames", "gpu_bytes_per_frame", "mesh_bytes_per_frame", "bake_s_per_frame",
                               "characters", "impostor_ms", "peer_ms", "peer_over_impostor", "impostor_drawn",
                               "peer_drawn", "peer_triangles", "peer_lod_instances"})
      EXPECT_TRUE(row.count(column)) << "no column " << column;
    if (row.at("what") == "clip") {
      clips.insert(row.at("clip"));
      for (const char* column : {"frames", "gpu_bytes_per_frame", "mesh_bytes_per_frame", "bake_s_per_frame"}) {
        const double v = number(row, column);
        EXPECT_TRUE(std::isfinite(v) && v > 0) << row.at("clip") << " " << column << " = " << v;
      }
      continue;
    }
    ASSERT_EQ(row.at("what"), "frame");
    counts.insert(row.at("characters"));
    for (const char* column : {"impostor_ms", "peer_ms", "peer_over_impostor", "impostor_drawn", "peer_triangles"}) {
      const double v = number(row, column);
      EXPECT_TRUE(std::isfinite(v) && v > 0) << row.at("characters") << " " << column << " = " << v;
    }
    EXPECT_NEAR(number(row, "peer_over_impostor"), number(row, "peer_ms") / number(row, "impostor_ms"),
                0.01 * number(row, "peer_over_impostor"));
    EXPECT_EQ(number(row, "peer_drawn"), number(row, "impostor_drawn")) << "the same characters in view";
    EXPECT_LE(number(row, "impostor_drawn"), number(row, "characters"));
  }
  EXPECT_EQ(clips, (std::set<std::string>{"run", "stand"}));
  EXPECT_EQ(counts, (std::set<std::string>{"500", "2000"}));
  for (const char* args : {"bench animation --counts 0", "bench animation --frames 0",
                           "bench animation --csv no_such_folder/x.csv", "bench animation --images no_such_folder"}) {
    const CliRun bad = boxcast(args);
    EXPECT_EQ(bad.status, 2) << args << ": " << bad.err;
    EXPECT_EQ(std::count(bad.err.begin(), bad.err.end(), '\n'), 1) << args << ": " << bad.err;
    EXPECT_EQ(bad.out.find("device:"), std::string::npos) << args << ": ran before refusing";
  }
}

TEST_F(BenchCli, BadFlagsAreOneLineAndExitTwoBeforeAnyWork) {
  struct Case {
    const char* args;
    const char* names;
  };
  const Case cases[] = {
      {"bench instances --counts 0", "--counts"},
      {"bench instances --layouts sideways", "--layouts"},
      {"bench instances --sizes 0.1", "--sizes"},
      {"bench instances --frames 0", "--frames"},
      {"bench instances --csv no_such_folder/x.csv", "no_such_folder"},
      {"bench fill --budgets 10", "--budgets"},
      {"bench fill --resolutions 640by480", "--resolutions"},
      {"bench fill --methods bogus", "--methods"},
      {"bench fill --plot no_such_folder/x.png", "no_such_folder"},
      {"bench boids --counts 0", "--counts"},
      {"bench boids --threads 0", "--threads"},
      {"bench boids --render 0", "--render"},
      {"bench boids --csv no_such_folder/x.csv", "no_such_folder"},
      {"bench effects --instances 0", "--instances"},
      {"bench effects --frames 0", "--frames"},
      {"bench effects --plot no_such_folder/x.png", "no_such_folder"},
  };
  for (const Case& c : cases) {
    const CliRun r = boxcast(c.args);
    EXPECT_EQ(r.status, 2) << c.args << ": " << r.err;
    EXPECT_NE(r.err.find(c.names), std::string::npos) << c.args << ": " << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << c.args << ": " << r.err;
    EXPECT_EQ(r.out.find("device:"), std::string::npos) << c.args << ": ran before refusing";
  }
}

}  // namespace
}  // namespace boxcast::test
