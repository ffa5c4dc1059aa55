#include "library_report.h"

#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "baker/asset_formats.h"
#include "baker/mesh_loader.h"
#include "cli_common.h"
#include "contact_sheet.h"
#include "core/accuracy_bar.h"
#include "core/input_error.h"
#include "core/pack.h"
#include "core/pack_index.h"
#include "runtime/image_files.h"
#include "runtime/image_metrics.h"

namespace boxcast::cli {
namespace {

namespace fs = std::filesystem;

std::string escapeHtml(const std::string& s) {
  std::string out;
  for (const char c : s) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      case '\'':
        out += "&#39;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

std::string base64(const std::string& bytes) {
  static constexpr char kDigits[] =
      "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((bytes.size() + 2) / 3 * 4);
  for (size_t i = 0; i < bytes.size(); i += 3) {
    const size_t n = std::min<size_t>(3, bytes.size() - i);
    uint32_t v = 0;
    for (size_t k = 0; k < 3; ++k) v = v << 8 | (k < n ? uint8_t(bytes[i + k]) : 0u);
    for (size_t k = 0; k < 4; ++k) out += k <= n ? kDigits[(v >> (18 - 6 * k)) & 63] : '=';
  }
  return out;
}

// The image as a data: URI of its PNG, encoded by the project's writer through a file in `scratch`.
std::string pngDataUri(const ColorImage& image, const fs::path& scratch) {
  const fs::path file = scratch / "view.png";
  writeColorImage(file, image);
  std::ifstream in(file, std::ios::binary);
  std::stringstream bytes;
  bytes << in.rdbuf();
  return "data:image/png;base64," + base64(bytes.str());
}

// A temporary folder for the PNGs, removed however the page generation ends.
struct ScratchFolder {
  fs::path path;
  explicit ScratchFolder(const fs::path& near_out)
      : path(fs::temp_directory_path() / ("boxcast_report_" + std::to_string(::getpid()) + "_" +
                                          near_out.filename().string())) {
    fs::create_directories(path);
  }
  ~ScratchFolder() {
    std::error_code ignored;
    fs::remove_all(path, ignored);
  }
};

// One figure of the report as a table cell, marked where it falls short of its bar.
std::string figureCell(const std::string& text, bool ok) {
  return ok ? "<td>" + text + "</td>" : "<td class=\"warn\">" + text + " &#9888;</td>";
}

std::string reportRows(const std::vector<RepresentationReport>& report, const std::string& drawn,
                       int& warnings) {
  std::string rows;
  for (const RepresentationReport& r : report) {
    const std::string name =
        escapeHtml(r.representation) + (r.representation == drawn ? " (auto)" : "");
    if (r.view_count == 0) {
      rows += "<tr><th>" + name + "</th><td colspan=\"4\">not checked</td></tr>";
      continue;
    }
    const bool iou_ok = r.silhouette_iou >= kIouBar, holes_ok = r.hole_fraction <= kHoleBar,
               depth_ok = r.median_depth_error <= kDepthErrorBar, colour_ok = meetsColorBar(r);
    warnings += !iou_ok + !holes_ok + !depth_ok + !colour_ok;
    rows += "<tr><th>" + name + "</th>" + figureCell(format("%.4f", r.silhouette_iou), iou_ok) +
            figureCell(format("%.2f%%", 100.0 * r.hole_fraction), holes_ok) +
            figureCell(format("%.4f", r.median_depth_error), depth_ok) +
            figureCell(format("%.1f", r.color_error), colour_ok) + "</tr>";
  }
  return rows;
}

std::string clipsText(const PackManifest& m) {
  if (!m.animation) return "none";
  std::string clips;
  for (const ClipEntry& c : m.animation->clips)
    clips += (clips.empty() ? "" : ", ") + format("%s (%d frames at %g fps)", c.name.c_str(), c.frame_count, c.frames_per_second);
  return escapeHtml(format("%d frames (%s): %s", m.animation->frame_count, m.animation->source.c_str(), clips.c_str()));
}

struct Card {
  std::string html;
  bool warned = false;  // a figure falls short of its bar
};

Card packCard(VulkanContext& ctx, const fs::path& library, const PackIndexEntry& entry,
              const fs::path& scratch) {
  const fs::path pack_dir = library / entry.folder;
  const Pack pack = readPack(pack_dir);
  const fs::path source(pack.manifest.source_mesh);
  std::error_code error;
  if (!fs::is_regular_file(source, error))
    throw InputError(pack_dir / "manifest.json",
                     "the pack's source mesh " + source.string() +
                         " is not there (run inspect where the bake ran)");
  const TriangleMesh mesh = loadMesh(source);
  const AssetFormat* asset_format = assetFormatOf(source);

  Renderer renderer(ctx, kReportImage, kReportImage);
  const bool drew_cube =
      renderer.pack(renderer.addPack(pack, glm::vec3(1.0f), Representation::automatic)).cube;
  const uint32_t mesh_index = renderer.addMesh(mesh);
  const std::string drawn = drew_cube ? "cube" : "planar";

  std::string views;
  for (const glm::vec3 direction :
       {glm::vec3(1, 0, 0), glm::vec3(0, 1, 0), glm::normalize(glm::vec3(1, 1, 1))}) {
    const ViewPair pair = renderViewPair(renderer, cameraFor(pack.manifest.box, direction), 0, 1,
                                         mesh_index, groundTruthTint(mesh));
    views += "<figure><div class=\"trio\">";
    for (const ColorImage& image : {onBackground(pair.impostor), onBackground(pair.mesh),
                                    differenceImage(pair.impostor, pair.mesh)})
      views += "<img width=\"" + std::to_string(kReportImage) + "\" height=\"" +
               std::to_string(kReportImage) + "\" src=\"" + pngDataUri(image, scratch) + "\">";
    views += "</div><figcaption>" + directionLabel(direction) +
             format(": IoU %.4f, colour %.1f", pair.iou, pair.color_error) +
             "</figcaption></figure>";
  }

  // What the sort reads: the worst of the representations the bake checked.
  double worst_iou = 1.0, worst_colour = 0.0;
  for (const RepresentationReport& r : pack.manifest.report)
    if (r.view_count > 0) {
      worst_iou = std::min(worst_iou, r.silhouette_iou);
      worst_colour = std::max(worst_colour, r.color_error);
    }
  int warnings = 0;
  const std::string rows = reportRows(pack.manifest.report, drawn, warnings);
  const std::string name = escapeHtml(entry.name);
  const std::string badge = warnings ? format("<span class=\"badge\">%d warning%s</span>", warnings,
                                              warnings == 1 ? "" : "s")
                                     : std::string("<span class=\"okbadge\">meets the bar</span>");
  std::string facts;
  auto fact = [&facts](const char* term, const std::string& html) {
    facts += std::string("<dt>") + term + "</dt><dd>" + html + "</dd>";
  };
  fact("source", escapeHtml(source.string()));
  fact("format", escapeHtml(asset_format ? asset_format->name : "unknown"));
  fact("triangles", std::to_string(mesh.triangles.size()));
  fact("materials", std::to_string(mesh.materials.size()));
  fact("clips", clipsText(pack.manifest));
  fact("settings", escapeHtml(pack.manifest.settings));
  Card card;
  card.warned = warnings > 0;
  card.html = "<section class=\"card" + std::string(card.warned ? " warned" : "") +
              "\" data-name=\"" + name + "\" data-iou=\"" + format("%.6f", worst_iou) +
              "\" data-color=\"" + format("%.6f", worst_colour) + "\">\n<h2>" + name + " " + badge +
              "</h2>\n<div class=\"views\">" + views +
              "</div>\n<table><tr><th></th><th>IoU</th><th>holes</th><th>depth error</th>"
              "<th>colour error</th></tr>" +
              rows + "</table>\n<dl>" + facts + "</dl>\n</section>\n";
  return card;
}

constexpr const char* kStyle = R"(
body { font: 14px sans-serif; background: #1c1c20; color: #e8e8e8; margin: 16px; }
h1 { font-size: 20px; } h2 { font-size: 16px; margin: 0 0 8px 0; }
.card { background: #2a2a30; border: 2px solid #3a3a42; border-radius: 6px; padding: 10px; margin: 0 0 14px 0; }
.card.warned { border-color: #d04040; }
.badge { background: #d04040; color: #fff; border-radius: 4px; padding: 1px 6px; font-size: 12px; }
.okbadge { background: #2f8a3e; color: #fff; border-radius: 4px; padding: 1px 6px; font-size: 12px; }
.views { display: flex; flex-wrap: wrap; gap: 10px; }
figure { margin: 0; } .trio { display: flex; gap: 2px; } figcaption { font-size: 12px; color: #bbb; }
table { border-collapse: collapse; margin: 8px 0; } td, th { padding: 2px 10px; text-align: right; }
td.warn { color: #ff6060; font-weight: bold; }
dl { display: grid; grid-template-columns: max-content auto; gap: 2px 12px; margin: 0; }
dt { color: #aaa; } dd { margin: 0; }
button { margin-right: 6px; }
)";

// Sorts the cards by data-iou ascending or data-color descending (worst first, ties by name), or by
// name; reads the order from the URL's #sort= so that a headless browser (and a bookmark) can ask
// for one.
constexpr const char* kScript = R"(
function sortCards(key) {
  const list = document.getElementById('cards');
  const cards = Array.from(list.querySelectorAll('.card'));
  const byName = (a, b) => a.dataset.name.localeCompare(b.dataset.name);
  const by = {
    iou: (a, b) => parseFloat(a.dataset.iou) - parseFloat(b.dataset.iou) || byName(a, b),
    color: (a, b) => parseFloat(b.dataset.color) - parseFloat(a.dataset.color) || byName(a, b),
  }[key] || byName;
  cards.sort(by).forEach(c => list.appendChild(c));
  document.body.dataset.sorted = key;
}
function sortFromHash() {
  const m = /sort=(\w+)/.exec(location.hash);
  sortCards(m ? m[1] : 'name');
}
window.addEventListener('hashchange', sortFromHash);
sortFromHash();
)";

}  // namespace

int writeLibraryReport(const fs::path& library, const fs::path& out) {
  std::error_code error;
  if (!fs::is_regular_file(library / kPackIndexName, error))
    throw InputError(
        library / kPackIndexName,
        "not there: --html takes a library folder (`bake LIB/ -o FOLDER/` writes its index)");
  const std::vector<PackIndexEntry> entries = readPackIndex(library);
  const ScratchFolder scratch(out);
  VulkanContext ctx(ContextOptions{});
  std::string cards;
  int warned = 0;
  for (const PackIndexEntry& entry : entries) {
    const Card card = packCard(ctx, library, entry, scratch.path);
    warned += card.warned;
    cards += card.html;
  }
  if (const int status = validationStatus(ctx))
    return status;  // nothing written from a misused device

  const std::string title = escapeHtml(fs::absolute(library).lexically_normal().string());
  const std::string page =
      "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><title>boxcast library " +
      title + "</title>\n<style>" + kStyle + "</style></head>\n<body>\n<h1>boxcast library " +
      title + "</h1>\n<p>" + std::to_string(entries.size()) + " packs, " + std::to_string(warned) +
      " short of the bar (IoU &ge; " + format("%.2f", kIouBar) + ", holes &le; " +
      format("%.0f%%", 100 * kHoleBar) + ", depth error &le; " + format("%.3f", kDepthErrorBar) +
      ", colour error &le; " + format("%.1f", kColorErrorBar) +
      " levels). Each view: impostor, mesh, difference (red: missing, green: extra)."
      "</p>\n<p>Sort: <button onclick=\"location.hash='sort=iou'\">worst IoU</button>"
      "<button onclick=\"location.hash='sort=color'\">worst colour error</button>"
      "<button onclick=\"location.hash='sort=name'\">name</button></p>\n<main id=\"cards\">\n" +
      cards + "</main>\n<script>" + kScript + "</script>\n</body></html>\n";

  const fs::path tmp =
      out.parent_path() / (out.filename().string() + ".tmp-" + std::to_string(::getpid()));
  {
    std::ofstream file(tmp, std::ios::binary);
    file << page;
    file.close();
    if (!file) {
      fs::remove(tmp, error);
      throw InputError(out, "cannot write the report");
    }
  }
  fs::rename(tmp, out, error);
  if (error) {
    fs::remove(tmp, error);
    throw InputError(out, "cannot write the report (rename failed)");
  }
  std::fprintf(stderr, "library report written to %s (%zu packs, %d short of the bar)\n",
               out.string().c_str(), entries.size(), warned);
  return 0;
}

}  // namespace boxcast::cli
