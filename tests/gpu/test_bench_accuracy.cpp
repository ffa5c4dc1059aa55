// `boxcast bench accuracy --quick` end to end, as a user runs it: the real binary, its header,
// progress, table, Pareto fronts, CSV and PNG; and its one-line errors for bad flags.
#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include <gtest/gtest.h>

#include "../unit/cli_fixture.h"

namespace boxcast::test {
namespace {

class BenchAccuracy : public CliFixture {};

// Splits one CSV line (the bench writes no quoted cells in this table).
std::vector<std::string> cells(const std::string& line) {
  std::vector<std::string> out;
  std::stringstream ss(line);
  std::string c;
  while (std::getline(ss, c, ',')) out.push_back(c);
  return out;
}

TEST_F(BenchAccuracy, QuickRunWritesCsvPlotAndParetoFront) {
  const CliRun r = boxcast("bench accuracy --quick --csv acc.csv --plot acc.png");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("boxcast bench accuracy"), std::string::npos);
  const size_t device = r.out.find("  device: ");
  ASSERT_NE(device, std::string::npos);
  EXPECT_GT(r.out.find('\n', device), device + 11) << "the device is named";
  EXPECT_NE(r.out.find("refine steps: "), std::string::npos) << "settings are printed";
  EXPECT_NE(r.out.find("Pareto front, planar, median"), std::string::npos);
  EXPECT_NE(r.out.find("Pareto front, planar, 99th percentile"), std::string::npos);
  EXPECT_NE(r.err.find("[accuracy 100%"), std::string::npos) << "progress reaches the end: " << r.err;
  EXPECT_EQ(r.err.find("validation errors"), std::string::npos) << r.err;  // ctest sets BOXCAST_VALIDATION=1

  std::ifstream csv(dir_ / "acc.csv");
  ASSERT_TRUE(csv) << "no CSV";
  std::string line;
  std::vector<std::string> header;
  std::vector<std::map<std::string, std::string>> rows;
  bool device_comment = false;
  while (std::getline(csv, line)) {
    if (line.rfind("#", 0) == 0) {
      device_comment = device_comment || line.rfind("# device: ", 0) == 0;
      continue;
    }
    if (header.empty()) {
      header = cells(line);
      continue;
    }
    const std::vector<std::string> c = cells(line);
    ASSERT_EQ(c.size(), header.size()) << line;
    std::map<std::string, std::string> row;
    for (size_t i = 0; i < c.size(); ++i) row[header[i]] = c[i];
    rows.push_back(row);
  }
  EXPECT_TRUE(device_comment);
  // 5 sampling methods (linear, adaptive, texel) x (2 linear x 2 refine) + the skip's 2 step budgets.
  ASSERT_EQ(rows.size(), 22u);
  std::set<std::string> methods;
  int front = 0;
  double best_skip_median = 1.0, default_median = -1.0;
  for (const auto& row : rows) {
    methods.insert(row.at("method"));
    const double iou = std::stod(row.at("iou_mean")), median = std::stod(row.at("depth_median"));
    const double p99 = std::stod(row.at("depth_p99")), ms = std::stod(row.at("ms"));
    const double psnr = std::stod(row.at("psnr_db"));
    SCOPED_TRACE(row.at("method") + " " + row.at("linear") + "+" + row.at("refine"));
    EXPECT_GT(iou, 0.9);
    EXPECT_LE(iou, 1.0);
    EXPECT_GE(median, 0.0);
    EXPECT_GE(p99, median);
    EXPECT_LT(median, 0.05);
    EXPECT_GT(ms, 0.0);
    EXPECT_GT(psnr, 10.0);
    front += row.at("pareto_median") == "1";
    if (row.at("method") == "minmax-skip") best_skip_median = std::min(best_skip_median, median);
    if (row.at("method") == "linear+binary" && row.at("linear") == "10" && row.at("refine") == "8")
      default_median = median;
  }
  EXPECT_EQ(methods.size(), 6u);
  EXPECT_GE(front, 1);
  // Real outcomes, not just a format: the default lands within 1 % of the diagonal, and the skip
  // (exact on the reconstruction) is at least as close as the default's search.
  ASSERT_GE(default_median, 0.0);
  EXPECT_LT(default_median, 0.01);
  EXPECT_LE(best_skip_median, default_median);

  std::ifstream png(dir_ / "acc.png", std::ios::binary);
  ASSERT_TRUE(png) << "no plot";
  char sig[8] = {};
  png.read(sig, 8);
  EXPECT_EQ(std::string(sig + 1, 3), "PNG");
}

TEST_F(BenchAccuracy, BadFlagsAreOneLineErrors) {
  for (const char* args : {"bench accuracy --quick --methods nonsense", "bench accuracy --quick --meshes teapot",
                           "bench accuracy --quick --linear-steps 0", "bench accuracy --quick --representation sideways",
                           "bench accuracy --quick --csv /nonexistent/folder/a.csv"}) {
    SCOPED_TRACE(args);
    const CliRun r = boxcast(args);
    EXPECT_EQ(r.status, 2);
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    EXPECT_EQ(r.out.find("Pareto"), std::string::npos);
  }
}

}  // namespace
}  // namespace boxcast::test
