// What every `boxcast bench ...` prints and writes, so that all benches look and parse alike
// (STYLE.md, lesson 7: device name, settings, medians, CSV that a plot is made from):
//
//   - a header naming the bench, the Vulkan device and every setting (printBenchHeader);
//   - progress lines with an ETA on stderr while it runs (Progress);
//   - the results as a Table: printed aligned on stdout, written as CSV (writeCsv, atomic);
//   - a PNG plot of series taken from the table, drawn by gnuplot (writePlotPng; Debian package
//     gnuplot-nox).
//
// Errors about a path the user gave (an unwritable CSV, a plot gnuplot cannot make) are
// InputError naming the path, which the command line prints as one line with exit status 2.
#pragma once

#include <chrono>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <initializer_list>
#include <limits>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "core/median.h"

namespace boxcast::cli {

// One table cell: text, or a number. A number keeps its value (for plots and tests) and its
// printed form (`digits` significant digits, integers exactly). NaN is "no value": empty in CSV,
// "-" in the aligned table, left out of plots.
class Cell {
 public:
  Cell(std::string text) : text_(std::move(text)) {}  // NOLINT: implicit by design
  Cell(const char* text) : text_(text) {}              // NOLINT
  Cell(double value, int digits = 5);                  // NOLINT
  Cell(int value) : Cell(int64_t(value)) {}            // NOLINT
  Cell(unsigned value) : Cell(int64_t(value)) {}       // NOLINT
  Cell(int64_t value);                                 // NOLINT
  Cell(uint64_t value) : Cell(int64_t(value)) {}       // NOLINT
  Cell(long long value) : Cell(int64_t(value)) {}      // NOLINT
  Cell(unsigned long long value) : Cell(int64_t(value)) {}  // NOLINT

  bool isNumber() const { return is_number_; }
  double number() const { return value_; }  // NaN for text
  const std::string& text() const { return text_; }

 private:
  std::string text_;
  double value_ = std::numeric_limits<double>::quiet_NaN();
  bool is_number_ = false;
};

// A name and its value, for the header and the CSV's comment lines ("# name: value").
struct Setting {
  std::string name, value;
};

// Rows of cells under named columns. Every row has one cell per column (asserted).
class Table {
 public:
  explicit Table(std::vector<std::string> columns);

  void addRow(std::vector<Cell> row);
  const std::vector<std::string>& columns() const { return columns_; }
  const std::vector<std::vector<Cell>>& rows() const { return rows_; }
  // Index of a column by name; throws std::out_of_range naming it when there is none.
  size_t column(const std::string& name) const;
  // The cell in row `row` under column `name`.
  const Cell& at(size_t row, const std::string& name) const { return rows_.at(row).at(column(name)); }

  // Columns padded to their widest cell (numbers right-aligned, text left), one row a line,
  // each line starting with `indent`.
  std::string aligned(const std::string& indent = "  ") const;
  // RFC 4180 CSV (cells with commas, quotes or line breaks are quoted), one header line, then the
  // rows. `comments`, if any, come first as "# name: value" lines (gnuplot and pandas'
  // comment='#' skip them; they carry the device and settings with the numbers).
  std::string csv(std::span<const Setting> comments = {}) const;

 private:
  std::vector<std::string> columns_;
  std::vector<std::vector<Cell>> rows_;
};

// Writes table.csv(comments) to `path` atomically: to a temporary file beside it, then renamed,
// so a reader never sees half a file and a failed write leaves any old file as it was.
// Throws InputError(path, why) when it cannot.
void writeCsv(const std::filesystem::path& path, const Table& table,
              std::span<const Setting> comments = {});

// Writes `text` to `path` atomically (as writeCsv does).
void writeFileAtomically(const std::filesystem::path& path, const std::string& text);

// One line of a plot.
struct PlotSeries {
  std::string title;
  std::vector<double> x, y;  // same length; points with a non-finite coordinate are left out
  int color = 0;  // gnuplot line colour 1..8 (0: by position in the panel)
  int dash = 1;   // gnuplot dash type: 1 solid, 2 dashed, 3 dotted, ...
};

// One panel (one pair of axes). On a log axis points <= 0 are left out.
struct PlotPanel {
  std::string title, x_label, y_label;
  bool log_x = false, log_y = false;
  std::vector<PlotSeries> series;
  // Where the legend goes, as gnuplot's `set key` takes it ("below", "outside right top", "off").
  std::string key = "top left";
};

// The points of `table` whose cells match every (column, text) pair of `where`, as (x_column,
// y_column) numbers, in row order.
PlotSeries tableSeries(const Table& table, std::string title, const std::string& x_column,
                       const std::string& y_column,
                       const std::vector<std::pair<std::string, std::string>>& where = {});

struct PlotLayout {
  std::string title;        // above all panels
  int panel_width = 640;    // pixels per panel
  int height = 480;         // pixels
  int columns = 0;          // panels per row (0: all in one row)
};

// Draws the panels side by side into a PNG at `path` with gnuplot (pngcairo), atomically.
// Throws InputError(path, why) in one line: gnuplot missing, gnuplot's own error, no PNG made,
// or a panel without a single point to draw.
void writePlotPng(const std::filesystem::path& path, std::span<const PlotPanel> panels,
                  const PlotLayout& layout = {});

// writePlotPng, then "plot: PATH" on stdout (as a bench reports the plot it made).
void writePlotAndPrint(const std::filesystem::path& path, std::span<const PlotPanel> panels,
                       const PlotLayout& layout = {});

// Progress of a bench on `out` (stderr by default, so stdout holds the header and the table):
// a line per finished step, with the share of the work done, the time so far and an ETA
// extrapolated from the work done. `total_work` and each step's `work` are in any one unit that
// tracks cost (e.g. instances x frames); the ETA is as good as that estimate.
class Progress {
 public:
  Progress(std::string name, double total_work, std::FILE* out = stderr);
  // Prints "[NAME  12%  0:41 elapsed, ETA 4:52] what" and flushes.
  void step(const std::string& what, double work);
  double elapsedSeconds() const;
  int steps() const { return steps_; }

 private:
  std::string name_;
  double total_work_, done_work_ = 0.0;
  int steps_ = 0;
  std::FILE* out_;
  std::chrono::steady_clock::time_point start_;
};

// "m:ss" (or "h:mm:ss") for a duration in seconds.
std::string formatDuration(double seconds);

// The header every bench prints first:
//   boxcast bench NAME
//     device: ...
//     name: value    (each setting)
void printBenchHeader(std::FILE* out, const std::string& bench, const std::string& device,
                      std::span<const Setting> settings);

// The middle value of `v` (the upper one of an even count); NaN for none.

// Refuses an output file (--csv, --plot) whose folder does not exist before the run, not after it:
// InputError naming the path. Empty paths (not given) pass.
void checkOutputFolders(std::initializer_list<std::string> paths);

// The results at the end of a bench: the table aligned on stdout, then, where `csv` names a file,
// the table written there (with `comments`, as writeCsv) and its path printed.
void printTableAndCsv(const Table& table, const std::string& csv, std::span<const Setting> comments);

// The last lines of a bench: the time it took on stdout and, where the Vulkan validation layers
// found errors, their count on stderr. Returns the exit status: 1 after validation errors, else 0.
int finishBench(const Progress& progress, bool validation_enabled, uint32_t validation_errors);

}  // namespace boxcast::cli
