// boxcast inspect PACK [--dump DIR]: what a pack holds and how good its bake was; --dump writes
// every layer of mip 0 as viewable PNGs (depth as grey, normals, albedo; per representation).
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>

#include <OpenImageIO/imageio.h>

#include "baker/bake_report.h"
#include "cli_common.h"
#include "core/input_error.h"
#include "core/pack.h"
#include "runtime/gpu_assets.h"

namespace boxcast::cli {
namespace {

void writePng(const std::filesystem::path& path, int width, int height, const std::vector<uint8_t>& rgb) {
  auto out = OIIO::ImageOutput::create(path.string());
  const OIIO::ImageSpec spec(width, height, 3, OIIO::TypeDesc::UINT8);
  if (!out || !out->open(path.string(), spec) || !out->write_image(OIIO::TypeDesc::UINT8, rgb.data()) || !out->close())
    throw InputError(path, "cannot write image");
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

}  // namespace

Runner addInspectCommand(CLI::App& app) {
  auto pack_dir = std::make_shared<std::string>();
  auto dump = std::make_shared<std::string>();
  CLI::App* cmd = app.add_subcommand("inspect", "print a pack's manifest and bake report");
  cmd->add_option("pack", *pack_dir, "pack folder")->required();
  cmd->add_option("--dump", *dump, "write every layer (mip 0) as PNG into this folder");
  return [pack_dir, dump] {
    const Pack pack = readPack(*pack_dir);
    std::ifstream manifest(std::filesystem::path(*pack_dir) / "manifest.json");
    std::printf("pack %s\n%s\n", pack_dir->c_str(), std::string(std::istreambuf_iterator<char>(manifest), {}).c_str());
    std::printf("bake report:\n  surface %s\n%s", surfaceDescription(pack.manifest.boundary_edges).c_str(),
                formatReport(pack.manifest.report).c_str());
    std::printf("bytes: %llu on disk", static_cast<unsigned long long>(packDiskBytes(*pack_dir)));
    for (const bool cube : {false, true})
      if (const uint64_t gpu = packGpuBytes(pack, cube); gpu > 0)
        std::printf(", %llu on the GPU drawn as %s", static_cast<unsigned long long>(gpu), cube ? "a cube map" : "planar layers");
    std::printf("\n");
    if (!dump->empty()) {
      std::filesystem::create_directories(*dump);
      const PlanarLayers& planar = pack.manifest.animation ? pack.planar_atlas : pack.planar;
      if (planar.resolution > 0) dumpGrids(*dump, "planar", {&planar});
      if (pack.cube) {
        std::vector<const PlanarLayers*> faces;
        for (const PlanarLayers& f : pack.cube->faces) faces.push_back(&f);
        dumpGrids(*dump, "cube", faces);
      }
      std::printf("layers written to %s\n", dump->c_str());
    }
    return 0;
  };
}

}  // namespace boxcast::cli
