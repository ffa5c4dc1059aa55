// boxcast inspect PACK [--json] [--dump DIR]: what a pack holds and how good its bake was, for a
// person (pack_summary.h), or its manifest as JSON; a folder of packs as a table. --dump writes
// every layer of mip 0 as viewable PNGs (depth as grey, normals, albedo; per representation).
// LIBRARY/ --html FILE writes a page to review a library by (library_report.h).
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>


#include "baker/bake_report.h"
#include "cli_common.h"
#include "core/image_codec.h"
#include "core/input_error.h"
#include "core/pack.h"
#include "contact_sheet.h"
#include "library_report.h"
#include "pack_summary.h"
#include "baker/mesh_loader.h"
#include "runtime/image_files.h"
#include "runtime/gpu_assets.h"

namespace boxcast::cli {
namespace {

void writePng(const std::filesystem::path& path, int width, int height, const std::vector<uint8_t>& rgb) {
  try {
    imageCodec().write(path, path, ImageFormat{width, height, 3, SampleType::UInt8, {}}, SampleType::UInt8, rgb.data());
  } catch (const ImageCodecError& e) {
    throw InputError(path, std::string("cannot write image: ") + e.what());
  }
}

// The grids of one representation stacked vertically (cube: 6 faces) as grey depth, normal, albedo.
void dumpGrids(const std::filesystem::path& dir, const std::string& prefix, const std::vector<const PlanarLayers*>& grids) {
  const int r = grids[0]->resolution, layers = grids[0]->layer_count, h = r * static_cast<int>(grids.size());
  const size_t texels = static_cast<size_t>(r) * r;
  std::vector<uint8_t> rgb(texels * grids.size() * 3);
  for (int l = 0; l < layers; ++l)
    for (int kind = 0; kind < 3; ++kind) {
      for (size_t s = 0; s < grids.size(); ++s)
        for (size_t t = 0; t < texels; ++t) {
          const size_t at = t * layers + l;
          glm::vec3 c;
          if (kind == 0) {
            const int pair = l / 2;
            const bool empty = grids[s]->depth[t * layers + 2 * pair] > grids[s]->depth[t * layers + 2 * pair + 1];
            c = empty ? glm::vec3(0.0f) : glm::vec3(1.0f - grids[s]->depth[at]);  // near = bright, empty = black
          } else if (kind == 1) {
            c = grids[s]->normal[at] * 0.5f + 0.5f;
          } else {
            c = grids[s]->albedo[at];
          }
          for (int k = 0; k < 3; ++k)
            rgb[(s * texels + t) * 3 + k] = static_cast<uint8_t>(std::lround(glm::clamp(c[k], 0.0f, 1.0f) * 255.0f));
        }
      static constexpr const char* kKinds[] = {"depth", "normal", "albedo"};
      writePng(dir / (prefix + "_" + kKinds[kind] + "_" + std::to_string(l) + ".png"), r, h, rgb);
    }
}

int writeSheet(const std::filesystem::path& dir, const Pack& pack, const std::filesystem::path& out,
               const std::string& mesh_flag, const std::string& representation) {
  const Representation chosen = representationFromName("--representation", representation);
  const std::filesystem::path mesh_path(mesh_flag.empty() ? pack.manifest.source_mesh : mesh_flag);
  std::error_code error;
  if (mesh_flag.empty() && !std::filesystem::is_regular_file(mesh_path, error))
    throw InputError("--sheet", "the pack's source mesh " + mesh_path.string() + " is not there (give --mesh)");
  const TriangleMesh mesh = loadMesh(mesh_path);
  VulkanContext ctx(ContextOptions{});
  const ContactSheet sheet = renderContactSheet(ctx, pack, mesh, chosen, dir.filename().string());
  if (const int status = validationStatus(ctx)) return status;  // nothing written from a misused device
  writeColorImage(out, sheet.image);
  std::fprintf(stderr, "contact sheet written to %s (worst view IoU %.4f)\n", out.string().c_str(),
               *std::min_element(sheet.iou.begin(), sheet.iou.end()));
  return 0;
}

}  // namespace

Runner addInspectCommand(CLI::App& app) {
  auto pack_dir = std::make_shared<std::string>();
  auto dump = std::make_shared<std::string>();
  auto json = std::make_shared<bool>(false);
  auto sheet = std::make_shared<std::string>();
  auto mesh = std::make_shared<std::string>();
  auto representation = std::make_shared<std::string>("auto");
  auto html = std::make_shared<std::string>();
  CLI::App* cmd = app.add_subcommand("inspect", "summarise a pack (or a folder of packs) and its bake report");
  cmd->add_option("pack", *pack_dir, "pack folder, or a folder of packs (a batch bake's)")->required();
  cmd->add_option("--dump", *dump, "write every layer (mip 0) as PNG into this folder");
  cmd->add_flag("--json", *json, "print the manifest as JSON instead of the summary");
  cmd->add_option("--sheet", *sheet, "write a contact sheet (PNG): the 14 views, impostor beside mesh and their difference");
  cmd->add_option("--mesh", *mesh, "with --sheet: the mesh to compare with (default: the pack's source)");
  cmd->add_option("--representation", *representation, "with --sheet: auto, planar or cube");
  cmd->add_option("--html", *html, "of a library folder (with index.json): write a page to review it, one card per pack");
  return [pack_dir, dump, json, sheet, mesh, representation, html] {
    if ((!mesh->empty() || *representation != "auto") && sheet->empty())
      throw InputError(mesh->empty() ? "--representation" : "--mesh", "only used with --sheet");
    if (!html->empty()) {
      if (*json || !dump->empty() || !sheet->empty())
        throw InputError(*json ? "--json" : !dump->empty() ? "--dump" : "--sheet", "not used with --html");
      return writeLibraryReport(*pack_dir, *html);
    }
    if (isFolderOfPacks(*pack_dir)) {
      if (*json || !dump->empty() || !sheet->empty())
        throw InputError(*json ? "--json" : !dump->empty() ? "--dump" : "--sheet", "takes one pack, not a folder of packs");
      std::printf("%s", folderTable(*pack_dir).c_str());
      return 0;
    }
    const Pack pack = readPack(*pack_dir);
    if (*json) {
      std::ifstream manifest(std::filesystem::path(*pack_dir) / "manifest.json");
      std::printf("%s", std::string(std::istreambuf_iterator<char>(manifest), {}).c_str());
    } else {
      std::printf("%s", packSummary(*pack_dir, pack).c_str());
    }
    if (!dump->empty()) {
      std::filesystem::create_directories(*dump);
      const PlanarLayers& planar = pack.manifest.animation ? pack.planar_atlas : pack.planar;
      if (planar.resolution > 0) dumpGrids(*dump, "planar", {&planar});
      if (pack.cube) {
        std::vector<const PlanarLayers*> faces;
        for (const PlanarLayers& f : pack.cube->faces) faces.push_back(&f);
        dumpGrids(*dump, "cube", faces);
      }
      std::fprintf(stderr, "layers written to %s\n", dump->c_str());
    }
    if (!sheet->empty()) return writeSheet(*pack_dir, pack, *sheet, *mesh, *representation);
    return 0;
  };
}

}  // namespace boxcast::cli
