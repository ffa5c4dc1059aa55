#include "pack_summary.h"

#include <algorithm>
#include <cstdio>
#include <vector>

#include "baker/bake_report.h"
#include "baker/mesh_loader.h"
#include "core/accuracy_bar.h"
#include "cli_common.h"
#include "core/input_error.h"
#include "runtime/gpu_assets.h"

namespace boxcast::cli {
namespace {

namespace fs = std::filesystem;

// The files of one representation ("planar_..." or "cube_...") in the pack folder.
uint64_t representationDiskBytes(const fs::path& dir, const std::string& prefix) {
  uint64_t bytes = 0;
  std::error_code error;
  for (const fs::directory_entry& e : fs::directory_iterator(dir, error))
    if (e.is_regular_file(error) && e.path().filename().string().rfind(prefix + "_", 0) == 0)
      bytes += e.file_size(error);
  return bytes;
}

const char* mark(bool ok) { return ok ? "ok" : "warn"; }

std::string reportLine(const RepresentationReport& r) {
  if (r.view_count == 0) return r.representation + ": not checked";
  return format("%-7s IoU %.4f %s, holes %.2f %% %s, depth %.5f %s, colour %.2f levels %s, surface lost %.3f %%",
                (r.representation + ":").c_str(), r.silhouette_iou, mark(r.silhouette_iou >= kIouBar),
                100.0 * r.hole_fraction, mark(r.hole_fraction <= kHoleBar), r.median_depth_error,
                mark(r.median_depth_error <= kDepthErrorBar), r.color_error, mark(meetsColorBar(r)),
                100.0 * r.lost_surface_fraction);
}

const PlanarLayers& planarOf(const Pack& pack) { return pack.manifest.animation ? pack.planar_atlas : pack.planar; }

// "256^2 x 4 z" / "6 x 128^2 x 4": per frame for an animation.
std::string gridText(const Pack& pack, bool cube) {
  const std::optional<Animation>& a = pack.manifest.animation;
  if (cube) return format("6 x %d^2 x %d", a ? a->cube_tiles.tile_resolution : pack.cube->resolution, pack.cube->layer_count);
  const PlanarLayers& p = planarOf(pack);
  return format("%d^2 x %d %c", a ? a->planar_tiles.tile_resolution : p.resolution, p.layer_count, "xyz"[p.axis]);
}

}  // namespace

std::string humanBytes(uint64_t bytes) {
  if (bytes < 1024) return std::to_string(bytes) + " B";
  if (bytes < 1024 * 1024) return format("%.1f KiB", double(bytes) / 1024.0);
  return format("%.2f MiB", double(bytes) / (1024.0 * 1024.0));
}

std::string packSummary(const fs::path& dir, const Pack& pack) {
  const PackManifest& m = pack.manifest;
  const bool has_planar = planarOf(pack).resolution > 0, has_cube = pack.cube && pack.cube->resolution > 0;
  std::string text = "pack " + dir.string() + " (format " + std::to_string(m.format_version) + ")\n";
  const auto row = [&](const char* label, const std::string& value) { text += format("  %-12s ", label) + value + "\n"; };
  if (has_planar)
    row("planar", format("%d x %d texels, %d layers, axis %c; %s on disk, %s on the GPU", planarOf(pack).resolution,
                         planarOf(pack).resolution, planarOf(pack).layer_count, "xyz"[planarOf(pack).axis],
                         humanBytes(representationDiskBytes(dir, "planar")).c_str(),
                         humanBytes(packGpuBytes(pack, false)).c_str()));
  if (has_cube)
    row("cube", format("6 faces of %d x %d texels, %d layers, centre (%.3g, %.3g, %.3g); %s on disk, %s on the GPU",
                       pack.cube->resolution, pack.cube->resolution, pack.cube->layer_count, pack.cube->centre.x,
                       pack.cube->centre.y, pack.cube->centre.z, humanBytes(representationDiskBytes(dir, "cube")).c_str(),
                       humanBytes(packGpuBytes(pack, true)).c_str()));
  if (const std::optional<Animation>& a = m.animation) {
    row("animation", format("%d frames in %zu clip%s (%s)", a->frame_count, a->clips.size(),
                            a->clips.size() == 1 ? "" : "s", a->source.c_str()));
    // A clip's share of the GPU bytes is its share of the atlas's frames (every tile the same size).
    const uint64_t gpu = (has_planar ? packGpuBytes(pack, false) : 0) + (has_cube ? packGpuBytes(pack, true) : 0);
    for (const ClipEntry& c : a->clips)
      row("  clip", format("%-16s frames %d..%d, %g fps, %.3g s, %s; %s on the GPU", c.name.c_str(), c.first_frame,
                           c.first_frame + c.frame_count - 1, c.frames_per_second, c.duration_s(),
                           c.loop ? "loops" : "once", humanBytes(gpu * uint64_t(c.frame_count) / uint64_t(a->frame_count)).c_str()));
  } else
    row("animation", "none");
  const uint64_t pack_bytes = packDiskBytes(dir);
  std::string source = m.source_mesh + ": ";
  std::error_code error;
  if (fs::is_regular_file(m.source_mesh, error)) {
    setMeshWarningHandler([](const std::string&) {});  // the surface row below says what the bake found
    try {
      const uint64_t source_bytes = fs::file_size(m.source_mesh, error);
      source += format("%zu triangles, %s; the pack: %s on disk (%.1fx the source)", loadMesh(m.source_mesh).triangles.size(),
                       humanBytes(source_bytes).c_str(), humanBytes(pack_bytes).c_str(),
                       double(pack_bytes) / double(std::max<uint64_t>(source_bytes, 1)));
    } catch (const InputError& e) {
      source += std::string("cannot load (") + e.what() + ")";
    }
    setMeshWarningHandler(nullptr);
  } else {
    source += "not found; the pack: " + humanBytes(pack_bytes) + " on disk";
  }
  row("source", source);
  row("surface", surfaceDescription(m.boundary_edges));
  for (size_t k = 0; k < m.report.size(); ++k) row(k == 0 ? "accuracy" : "", reportLine(m.report[k]));
  if (m.report.empty()) row("accuracy", "no bake report");
  row("", format("(the bar: worst-view IoU >= %.2f, holes <= %.0f %%, median depth error <= %.3f of the diagonal, "
                 "colour error <= %.0f levels)",
                 kIouBar, 100.0 * kHoleBar, kDepthErrorBar, kColorErrorBar));
  if (has_planar && has_cube) row("auto draws", automaticRepresentation(m.report, true, true));
  row("settings", m.settings);
  text += "  bytes: " + std::to_string(pack_bytes) + " on disk";
  for (const bool cube : {false, true})
    if (const uint64_t gpu = packGpuBytes(pack, cube); gpu > 0)
      text += ", " + std::to_string(gpu) + " on the GPU drawn as " + (cube ? "a cube map" : "planar layers");
  return text + "\n";
}

bool isFolderOfPacks(const fs::path& dir) {
  std::error_code error;
  if (fs::exists(dir / "manifest.json", error) || !fs::is_directory(dir, error)) return false;
  for (const fs::directory_entry& e : fs::directory_iterator(dir, error))
    if (e.is_directory(error) && fs::is_regular_file(e.path() / "manifest.json", error)) return true;
  return false;
}

std::string folderTable(const fs::path& dir) {
  std::vector<fs::path> packs;
  std::error_code error;
  for (const fs::directory_entry& e : fs::directory_iterator(dir, error))
    if (e.is_directory(error) && fs::is_regular_file(e.path() / "manifest.json", error)) packs.push_back(e.path());
  std::sort(packs.begin(), packs.end());
  std::string text = format("%-20s %-13s %-15s %-15s %-6s %-7s %-7s %-10s %-10s %s\n", "pack", "baked", "planar", "cube",
                            "auto", "IoU", "holes", "disk", "GPU", "bar");
  for (const fs::path& p : packs) {
    const std::string name = p.filename().string();
    try {
      const Pack pack = readPack(p);
      const bool has_planar = planarOf(pack).resolution > 0, has_cube = pack.cube && pack.cube->resolution > 0;
      const std::string drawn = automaticRepresentation(pack.manifest.report, has_planar, has_cube);
      const RepresentationReport* r = reportFor(pack.manifest.report, drawn);
      const bool checked = r && r->view_count > 0;
      text += format("%-20s %-13s %-15s %-15s %-6s %-7s %-7s %-10s %-10s %s\n", name.c_str(),
                     has_planar && has_cube ? "planar+cube" : has_cube ? "cube" : "planar",
                     has_planar ? gridText(pack, false).c_str() : "-", has_cube ? gridText(pack, true).c_str() : "-",
                     drawn.c_str(), checked ? format("%.4f", r->silhouette_iou).c_str() : "-",
                     checked ? format("%.2f%%", 100.0 * r->hole_fraction).c_str() : "-",
                     humanBytes(packDiskBytes(p)).c_str(), humanBytes(packGpuBytes(pack, drawn == "cube")).c_str(),
                     !checked ? "unchecked" : mark(meetsAccuracyBar(*r)));
    } catch (const InputError& e) {
      text += format("%-20s cannot read: %s\n", name.c_str(), e.what());
    }
  }
  return text;
}

}  // namespace boxcast::cli
