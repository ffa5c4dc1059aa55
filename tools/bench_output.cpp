#include "bench_output.h"

#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include "core/contract.h"
#include <cerrno>
#include <cmath>
#include <cstring>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "core/input_error.h"

namespace boxcast::cli {
namespace fs = std::filesystem;

Cell::Cell(double value, int digits) : value_(value), is_number_(true) {
  if (!std::isfinite(value)) {
    text_ = std::isnan(value) ? "" : (value > 0 ? "inf" : "-inf");
    return;
  }
  char buffer[64];
  std::snprintf(buffer, sizeof(buffer), "%.*g", std::clamp(digits, 1, 17), value);
  text_ = buffer;
}

Cell::Cell(int64_t value) : text_(std::to_string(value)), value_(double(value)), is_number_(true) {}

Table::Table(std::vector<std::string> columns) : columns_(std::move(columns)) {}

void Table::addRow(std::vector<Cell> row) {
  BC_REQUIRE(row.size() == columns_.size() && "a row needs one cell per column");
  row.resize(columns_.size(), Cell(""));
  rows_.push_back(std::move(row));
}

size_t Table::column(const std::string& name) const {
  const auto found = std::find(columns_.begin(), columns_.end(), name);
  if (found == columns_.end()) throw std::out_of_range("table has no column '" + name + "'");
  return size_t(found - columns_.begin());
}

std::string Table::aligned(const std::string& indent) const {
  std::vector<size_t> widths(columns_.size());
  auto shown = [](const Cell& c) { return c.isNumber() && c.text().empty() ? std::string("-") : c.text(); };
  for (size_t c = 0; c < columns_.size(); ++c) {
    widths[c] = columns_[c].size();
    for (const auto& row : rows_) widths[c] = std::max(widths[c], shown(row[c]).size());
  }
  // A column is right-aligned when every cell in it is a number.
  std::vector<bool> numeric(columns_.size(), true);
  for (const auto& row : rows_)
    for (size_t c = 0; c < columns_.size(); ++c) numeric[c] = numeric[c] && row[c].isNumber();
  std::string out;
  auto line = [&](auto cell_text) {
    out += indent;
    for (size_t c = 0; c < columns_.size(); ++c) {
      const std::string text = cell_text(c);
      const std::string pad(widths[c] - std::min(widths[c], text.size()), ' ');
      out += numeric[c] ? pad + text : text + (c + 1 < columns_.size() ? pad : "");
      if (c + 1 < columns_.size()) out += "  ";
    }
    out += "\n";
  };
  line([&](size_t c) { return columns_[c]; });
  for (const auto& row : rows_) line([&](size_t c) { return shown(row[c]); });
  return out;
}

namespace {

std::string csvField(const std::string& text) {
  if (text.find_first_of(",\"\r\n") == std::string::npos) return text;
  std::string quoted = "\"";
  for (char ch : text) quoted += ch == '"' ? std::string("\"\"") : std::string(1, ch);
  return quoted + "\"";
}

// One line, so that a comment cannot end early and turn into a data row.
std::string oneLine(std::string text) {
  std::replace(text.begin(), text.end(), '\n', ' ');
  std::replace(text.begin(), text.end(), '\r', ' ');
  return text;
}

}  // namespace

std::string Table::csv(std::span<const Setting> comments) const {
  std::string out;
  for (const Setting& s : comments) out += "# " + oneLine(s.name) + ": " + oneLine(s.value) + "\n";
  for (size_t c = 0; c < columns_.size(); ++c) {
    if (c) out += ',';
    out += csvField(columns_[c]);
  }
  out += "\n";
  for (const auto& row : rows_) {
    for (size_t c = 0; c < row.size(); ++c) {
      if (c) out += ',';
      out += csvField(row[c].text());
    }
    out += "\n";
  }
  return out;
}

void writeFileAtomically(const fs::path& path, const std::string& text) {
  if (path.empty()) throw InputError("(empty path)", "no file name given");
  const fs::path parent = path.parent_path().empty() ? fs::path(".") : path.parent_path();
  std::error_code ec;
  if (!fs::is_directory(parent, ec)) throw InputError(path, "folder '" + parent.string() + "' does not exist");
  if (fs::is_directory(path, ec)) throw InputError(path, "is a folder");
  const fs::path temporary = parent / ("." + path.filename().string() + ".tmp" + std::to_string(::getpid()));
  {
    std::ofstream out(temporary, std::ios::binary | std::ios::trunc);
    if (!out) throw InputError(path, std::string("cannot write: ") + std::strerror(errno));
    out << text;
    out.flush();
    if (!out) {
      fs::remove(temporary, ec);
      throw InputError(path, "cannot write (disk full?)");
    }
  }
  fs::rename(temporary, path, ec);
  if (ec) {
    fs::remove(temporary);
    throw InputError(path, "cannot write: " + ec.message());
  }
}

void writeCsv(const fs::path& path, const Table& table, std::span<const Setting> comments) {
  writeFileAtomically(path, table.csv(comments));
}

PlotSeries tableSeries(const Table& table, std::string title, const std::string& x_column,
                       const std::string& y_column,
                       const std::vector<std::pair<std::string, std::string>>& where) {
  PlotSeries s{std::move(title), {}, {}};
  const size_t xc = table.column(x_column), yc = table.column(y_column);
  std::vector<size_t> wc;
  for (const auto& [column, text] : where) wc.push_back(table.column(column));
  for (const auto& row : table.rows()) {
    bool match = true;
    for (size_t i = 0; i < wc.size() && match; ++i) match = row[wc[i]].text() == where[i].second;
    if (!match) continue;
    s.x.push_back(row[xc].number());
    s.y.push_back(row[yc].number());
  }
  return s;
}

namespace {

// A gnuplot single-quoted string: only ' needs escaping (doubled); enhanced text is off, so _ and
// ^ print as themselves.
std::string gnuplotString(const std::string& text) {
  std::string out = "'";
  for (char ch : oneLine(text)) out += ch == '\'' ? std::string("''") : std::string(1, ch);
  return out + "'";
}

bool isPng(const fs::path& path) {
  static const unsigned char kSignature[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
  std::ifstream in(path, std::ios::binary);
  unsigned char head[8] = {};
  in.read(reinterpret_cast<char*>(head), 8);
  return in && std::memcmp(head, kSignature, 8) == 0;
}

// A word for /bin/sh: single-quoted, each ' closed, escaped and reopened, so no path character
// (a quote, a space, $, `) reaches the shell as syntax.
std::string shellQuoted(const std::string& text) {
  std::string out = "'";
  for (const char c : text) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

std::string lastLine(const std::string& text) {
  std::istringstream in(text);
  std::string line, last;
  while (std::getline(in, line)) {
    const size_t first = line.find_first_not_of(" \t^");
    if (first != std::string::npos) last = line.substr(first);
  }
  return last;
}

std::string readAll(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

}  // namespace

void writePlotPng(const fs::path& path, std::span<const PlotPanel> panels, const PlotLayout& layout) {
  if (path.empty()) throw InputError("(empty path)", "no plot file name given");
  const fs::path parent = path.parent_path().empty() ? fs::path(".") : path.parent_path();
  std::error_code ec;
  if (!fs::is_directory(parent, ec)) throw InputError(path, "folder '" + parent.string() + "' does not exist");
  if (panels.empty()) throw InputError(path, "nothing to plot");

  const int columns = layout.columns > 0 ? std::min<int>(layout.columns, int(panels.size())) : int(panels.size());
  const int rows = (int(panels.size()) + columns - 1) / columns;
  std::ostringstream script;
  script.precision(10);
  script << "set terminal pngcairo size " << layout.panel_width * columns << "," << layout.height * rows
         << " noenhanced font ',10'\n";
  const fs::path temporary = parent / ("." + path.filename().string() + ".tmp" + std::to_string(::getpid()));
  script << "set output " << gnuplotString(temporary.string()) << "\n";
  script << "set grid\n";
  // Data as inline datablocks: no data files to clean up, and titles need no escaping in data.
  for (size_t p = 0; p < panels.size(); ++p)
    for (size_t s = 0; s < panels[p].series.size(); ++s) {
      const PlotSeries& series = panels[p].series[s];
      script << "$d" << p << "_" << s << " << EOD\n";
      for (size_t i = 0; i < std::min(series.x.size(), series.y.size()); ++i) {
        const double x = series.x[i], y = series.y[i];
        if (!std::isfinite(x) || !std::isfinite(y)) continue;
        if ((panels[p].log_x && x <= 0) || (panels[p].log_y && y <= 0)) continue;
        script << x << " " << y << "\n";
      }
      script << "EOD\n";
    }
  script << "set multiplot layout " << rows << "," << columns;
  if (!layout.title.empty()) script << " title " << gnuplotString(layout.title);
  script << "\n";
  for (size_t p = 0; p < panels.size(); ++p) {
    const PlotPanel& panel = panels[p];
    // The key spec is gnuplot syntax by design; keep it to one line so it cannot add commands.
    script << "set key " << oneLine(panel.key) << (panel.key == "off" ? "" : " box opaque") << "\n";
    script << "set title " << gnuplotString(panel.title) << "\n";
    script << "set xlabel " << gnuplotString(panel.x_label) << "\n";
    script << "set ylabel " << gnuplotString(panel.y_label) << "\n";
    script << (panel.log_x ? "set logscale x\n" : "unset logscale x\n");
    script << (panel.log_y ? "set logscale y\n" : "unset logscale y\n");
    bool any = false;
    std::string plot = "plot ";
    for (size_t s = 0; s < panel.series.size(); ++s) {
      const PlotSeries& series = panel.series[s];
      bool points = false;
      for (size_t i = 0; i < std::min(series.x.size(), series.y.size()); ++i)
        points = points || (std::isfinite(series.x[i]) && std::isfinite(series.y[i]) &&
                            (!panel.log_x || series.x[i] > 0) && (!panel.log_y || series.y[i] > 0));
      if (!points) continue;  // gnuplot refuses an empty datablock
      plot += std::string(any ? ", " : "") + "$d" + std::to_string(p) + "_" + std::to_string(s) +
              " using 1:2 with linespoints lw 2 pt 7 ps 0.8 lc " +
              std::to_string(series.color > 0 ? series.color : int(s % 8) + 1) + " dt " +
              std::to_string(std::max(series.dash, 1)) + " title " + gnuplotString(series.title);
      any = true;
    }
    if (!any) throw InputError(path, "panel '" + panel.title + "' has no point to plot");
    script << plot << "\n";
  }
  script << "unset multiplot\nset output\n";

  const fs::path script_path = parent / ("." + path.filename().string() + ".gp" + std::to_string(::getpid()));
  const fs::path errors_path = parent / ("." + path.filename().string() + ".err" + std::to_string(::getpid()));
  {
    std::ofstream out(script_path, std::ios::binary | std::ios::trunc);
    out << script.str();
    if (!out) throw InputError(path, "cannot write the gnuplot script beside it");
  }
  const std::string command =
      "gnuplot " + shellQuoted(script_path.string()) + " > /dev/null 2> " + shellQuoted(errors_path.string());
  const int raw = std::system(command.c_str());
  const int status = WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
  const std::string errors = readAll(errors_path);
  fs::remove(script_path, ec);
  fs::remove(errors_path, ec);
  if (status == 127) {
    fs::remove(temporary, ec);
    throw InputError(path, "gnuplot not found (install the Debian package gnuplot-nox)");
  }
  if (status != 0 || !isPng(temporary)) {
    fs::remove(temporary, ec);
    const std::string why = lastLine(errors);
    throw InputError(path, "gnuplot failed" + (why.empty() ? std::string() : ": " + why));
  }
  fs::rename(temporary, path, ec);
  if (ec) {
    fs::remove(temporary);
    throw InputError(path, "cannot write: " + ec.message());
  }
}

void writePlotAndPrint(const fs::path& path, std::span<const PlotPanel> panels, const PlotLayout& layout) {
  writePlotPng(path, panels, layout);
  std::printf("plot: %s\n", path.c_str());
}

std::string formatDuration(double seconds) {
  const long total = std::lround(std::max(0.0, seconds));
  char buffer[32];
  if (total >= 3600)
    std::snprintf(buffer, sizeof(buffer), "%ld:%02ld:%02ld", total / 3600, total / 60 % 60, total % 60);
  else
    std::snprintf(buffer, sizeof(buffer), "%ld:%02ld", total / 60, total % 60);
  return buffer;
}

Progress::Progress(std::string name, double total_work, std::FILE* out)
    : name_(std::move(name)), total_work_(std::max(total_work, 1e-9)), out_(out),
      start_(std::chrono::steady_clock::now()) {}

double Progress::elapsedSeconds() const {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
}

void Progress::step(const std::string& what, double work) {
  ++steps_;
  done_work_ += std::max(work, 0.0);
  const double fraction = std::min(done_work_ / total_work_, 1.0);
  const double elapsed = elapsedSeconds();
  const std::string eta = fraction > 0 ? formatDuration(elapsed * (1.0 - fraction) / fraction) : "?";
  std::fprintf(out_, "[%s %3d%%  %s elapsed, ETA %s] %s\n", name_.c_str(), int(std::floor(fraction * 100)),
               formatDuration(elapsed).c_str(), eta.c_str(), what.c_str());
  std::fflush(out_);
}

void printBenchHeader(std::FILE* out, const std::string& bench, const std::string& device,
                      std::span<const Setting> settings) {
  std::fprintf(out, "boxcast bench %s\n  device: %s\n", bench.c_str(), device.c_str());
  for (const Setting& s : settings) std::fprintf(out, "  %s: %s\n", s.name.c_str(), s.value.c_str());
  std::fflush(out);
}

void checkOutputFolders(std::initializer_list<std::string> paths) {
  for (const std::string& path : paths)
    if (!path.empty()) {
      const fs::path parent = fs::path(path).parent_path();
      if (!parent.empty() && !fs::is_directory(parent))
        throw InputError(path, "folder '" + parent.string() + "' does not exist");
    }
}

void printTableAndCsv(const Table& table, const std::string& csv, std::span<const Setting> comments) {
  std::printf("\n%s", table.aligned().c_str());
  if (!csv.empty()) {
    writeCsv(csv, table, comments);
    std::printf("csv: %s\n", csv.c_str());
  }
}

int finishBench(const Progress& progress, bool validation_enabled, uint32_t validation_errors) {
  std::printf("took %s\n", formatDuration(progress.elapsedSeconds()).c_str());
  if (validation_enabled && validation_errors > 0) {
    std::fprintf(stderr, "boxcast: %u Vulkan validation errors (see above)\n", validation_errors);
    return 1;
  }
  return 0;
}

}  // namespace boxcast::cli
