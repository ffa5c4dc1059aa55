// tools/bench_output: the table, its CSV (content, quoting, comments, atomic write), the aligned
// print, the gnuplot PNG (a real PNG is written; errors are one line naming the path), progress
// lines and the header.
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

#include "core/input_error.h"
#include "tools/bench_output.h"

namespace boxcast::cli {
namespace {
namespace fs = std::filesystem;

class BenchOutput : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("boxcast_bench_output_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  static std::string slurp(const fs::path& p) {
    std::ifstream in(p, std::ios::binary);
    std::stringstream ss;
    ss << in.rdbuf();
    return ss.str();
  }
  static Table sample() {
    Table t({"method", "instances", "ms"});
    t.addRow({"impostor", 1000, 12.5});
    t.addRow({"mesh, full", 1000, 3.25});
    t.addRow({"impostor", 4000, 40.0});
    t.addRow({"mesh, full", 4000, std::nan("")});
    return t;
  }
  fs::path dir_;
};

TEST_F(BenchOutput, CellsKeepNumbersAndTheirText) {
  EXPECT_EQ(Cell(1000).text(), "1000");
  EXPECT_EQ(Cell(uint64_t(1) << 40).text(), "1099511627776");
  EXPECT_DOUBLE_EQ(Cell(uint64_t(1) << 40).number(), 1099511627776.0);
  EXPECT_EQ(Cell(12.5).text(), "12.5");
  EXPECT_EQ(Cell(1.0 / 3.0, 3).text(), "0.333");
  EXPECT_TRUE(Cell(2.0).isNumber());
  EXPECT_FALSE(Cell("x").isNumber());
  EXPECT_TRUE(std::isnan(Cell("x").number()));
  EXPECT_EQ(Cell(std::nan("")).text(), "");
}

TEST_F(BenchOutput, CsvHasCommentsHeaderAndQuotedRows) {
  const Setting comments[] = {{"device", "llvmpipe (LLVM 15)"}, {"width", "1024"}};
  const std::string csv = sample().csv(comments);
  EXPECT_EQ(csv,
            "# device: llvmpipe (LLVM 15)\n"
            "# width: 1024\n"
            "method,instances,ms\n"
            "impostor,1000,12.5\n"
            "\"mesh, full\",1000,3.25\n"
            "impostor,4000,40\n"
            "\"mesh, full\",4000,\n");
  Table quotes({"a"});
  quotes.addRow({"say \"hi\""});
  EXPECT_EQ(quotes.csv(), "a\n\"say \"\"hi\"\"\"\n");
}

TEST_F(BenchOutput, WriteCsvIsAtomicAndLeavesNoTemporary) {
  const fs::path path = dir_ / "out.csv";
  writeCsv(path, sample());
  EXPECT_EQ(slurp(path), sample().csv());
  writeCsv(path, Table({"only"}));  // replaces the old file whole
  EXPECT_EQ(slurp(path), "only\n");
  for (const auto& entry : fs::directory_iterator(dir_))
    EXPECT_EQ(entry.path().filename(), "out.csv") << "left behind: " << entry.path();
}

TEST_F(BenchOutput, BadPathsAreOneLineNamingThePath) {
  const fs::path missing = dir_ / "no_such_folder" / "out.csv";
  try {
    writeCsv(missing, sample());
    FAIL() << "expected an InputError";
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_EQ(what.find('\n'), std::string::npos) << what;
    EXPECT_NE(what.find(missing.string()), std::string::npos) << what;
  }
  EXPECT_THROW(writeCsv(dir_, sample()), InputError);  // a folder
  const PlotPanel panel{"t", "x", "y", false, false, {tableSeries(sample(), "s", "instances", "ms")}};
  EXPECT_THROW(writePlotPng(dir_ / "none" / "p.png", std::span(&panel, 1)), InputError);
  EXPECT_FALSE(fs::exists(dir_ / "none"));
}

TEST_F(BenchOutput, AlignedTablePadsColumnsAndShowsMissingNumbers) {
  const std::string text = sample().aligned("");
  std::istringstream in(text);
  std::string header, first;
  std::getline(in, header);
  std::getline(in, first);
  EXPECT_EQ(header.find("method"), 0u);
  EXPECT_EQ(header.size(), first.size()) << text;  // numbers right-aligned to the last column
  EXPECT_NE(text.find(" -\n"), std::string::npos) << text;  // NaN shows as '-'
}

TEST_F(BenchOutput, SeriesSelectsRowsByColumnValues) {
  const PlotSeries s = tableSeries(sample(), "impostor", "instances", "ms", {{"method", "impostor"}});
  ASSERT_EQ(s.x.size(), 2u);
  EXPECT_DOUBLE_EQ(s.x[1], 4000.0);
  EXPECT_DOUBLE_EQ(s.y[1], 40.0);
  EXPECT_THROW(tableSeries(sample(), "x", "instances", "no such column"), std::out_of_range);
}

TEST_F(BenchOutput, PlotWritesAPngWithLogAxesAndSeveralPanels) {
  const Table t = sample();
  PlotPanel time{"time", "instances", "ms per frame", true, true, {}};
  time.series.push_back(tableSeries(t, "impostor", "instances", "ms", {{"method", "impostor"}}));
  time.series.push_back(tableSeries(t, "mesh, full 'quoted'", "instances", "ms", {{"method", "mesh, full"}}));
  PlotPanel linear{"linear", "instances", "ms", false, false, {time.series[0]}};
  const PlotPanel panels[] = {time, linear};
  const fs::path path = dir_ / "plot.png";
  writePlotPng(path, panels, {"two panels", 400, 300, 0});
  const std::string png = slurp(path);
  ASSERT_GT(png.size(), 1000u);
  EXPECT_EQ(png.substr(0, 8), std::string("\x89PNG\r\n\x1a\n", 8));
  for (const auto& entry : fs::directory_iterator(dir_))
    EXPECT_EQ(entry.path().filename(), "plot.png") << "left behind: " << entry.path();
}

// The gnuplot command goes through /bin/sh: a folder named with a quote, a dollar, backquotes and
// spaces is a path like any other, never shell syntax.
TEST_F(BenchOutput, PlotIntoAFolderWhoseNameLooksLikeShellSyntax) {
  const fs::path odd = dir_ / "it's $HOME `true` a;b";
  fs::create_directories(odd);
  const Table t = sample();
  PlotPanel time{"time", "instances", "ms", false, false, {}};
  time.series.push_back(tableSeries(t, "impostor", "instances", "ms", {{"method", "impostor"}}));
  const PlotPanel panels[] = {time};
  writePlotPng(odd / "plot.png", panels, {"odd folder", 300, 200, 0});
  EXPECT_EQ(slurp(odd / "plot.png").substr(0, 8), std::string("\x89PNG\r\n\x1a\n", 8));
  for (const auto& entry : fs::directory_iterator(odd))
    EXPECT_EQ(entry.path().filename(), "plot.png") << "left behind: " << entry.path();
}

TEST_F(BenchOutput, PlotWithNothingToDrawIsRefused) {
  PlotPanel empty{"empty", "x", "y", true, true, {PlotSeries{"s", {0.0, -1.0}, {1.0, 2.0}}}};
  try {
    writePlotPng(dir_ / "p.png", std::span(&empty, 1));
    FAIL() << "expected an InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("no point"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(fs::exists(dir_ / "p.png"));
}

TEST_F(BenchOutput, MissingGnuplotIsOneLineNamingThePackage) {
  const std::string path_before = std::getenv("PATH") ? std::getenv("PATH") : "";
  ::setenv("PATH", (dir_ / "empty_bin").c_str(), 1);
  const PlotPanel panel{"t", "x", "y", false, false, {tableSeries(sample(), "s", "instances", "ms")}};
  std::string what;
  try {
    writePlotPng(dir_ / "p.png", std::span(&panel, 1));
  } catch (const InputError& e) {
    what = e.what();
  }
  ::setenv("PATH", path_before.c_str(), 1);
  EXPECT_NE(what.find("gnuplot-nox"), std::string::npos) << what;
  EXPECT_EQ(what.find('\n'), std::string::npos) << what;
  EXPECT_FALSE(fs::exists(dir_ / "p.png"));
}

TEST_F(BenchOutput, ProgressPrintsShareAndEta) {
  const fs::path log = dir_ / "progress.txt";
  std::FILE* out = std::fopen(log.c_str(), "w");
  ASSERT_TRUE(out);
  Progress progress("instances", 4.0, out);
  progress.step("first", 1.0);
  progress.step("rest", 3.0);
  std::fclose(out);
  const std::string text = slurp(log);
  EXPECT_NE(text.find("[instances  25%"), std::string::npos) << text;
  EXPECT_NE(text.find("[instances 100%"), std::string::npos) << text;
  EXPECT_NE(text.find("ETA 0:00] rest"), std::string::npos) << text;
  EXPECT_EQ(formatDuration(3725), "1:02:05");
  EXPECT_EQ(formatDuration(65), "1:05");
}

TEST_F(BenchOutput, HeaderNamesDeviceAndSettings) {
  const fs::path log = dir_ / "header.txt";
  std::FILE* out = std::fopen(log.c_str(), "w");
  ASSERT_TRUE(out);
  const Setting settings[] = {{"width", "640"}, {"frames", "3"}};
  printBenchHeader(out, "fill", "llvmpipe", settings);
  std::fclose(out);
  EXPECT_EQ(slurp(log), "boxcast bench fill\n  device: llvmpipe\n  width: 640\n  frames: 3\n");
}

}  // namespace
}  // namespace boxcast::cli
