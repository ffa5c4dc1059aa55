// boxcast bake MESH... -o PACK: one mesh into one pack folder; several into PACK/<name>/ each.
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <memory>

#include "baker/bake_pack.h"
#include "cli_common.h"
#include "core/input_error.h"

namespace boxcast::cli {
namespace {

struct BakeOptions {
  std::vector<std::string> meshes;
  std::string out;
  int layers = 4;
  int resolution = 256;
  std::string axis = "auto";
};

int axisFromName(const std::string& name) {
  if (name == "auto") return -1;
  if (name == "x") return 0;
  if (name == "y") return 1;
  if (name == "z") return 2;
  throw InputError("--axis", "expected auto, x, y or z, got '" + name + "'");
}

int runBake(const BakeOptions& o) {
  PlanarBakeSettings settings;
  settings.resolution = o.resolution;
  settings.layers = o.layers;
  settings.axis = axisFromName(o.axis);
  if (o.layers != 4) throw InputError("--layers", "only 4 layers are baked so far");
  if (o.resolution < 8 || o.resolution > 4096)
    throw InputError("--resolution", "expected 8..4096, got " + std::to_string(o.resolution));

  const bool many = o.meshes.size() > 1;
  for (const std::string& mesh : o.meshes) {
    const auto start = std::chrono::steady_clock::now();
    std::filesystem::path pack_dir = o.out;
    if (many) pack_dir /= std::filesystem::path(mesh).stem();
    const Pack pack = bakePackFromFile(mesh, pack_dir, settings);
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    std::printf("baked %s -> %s (axis %c, %d^2 x %d layers, surface lost %.3f %%, max depth "
                "complexity %d, %.2f s)\n",
                mesh.c_str(), pack_dir.string().c_str(), "xyz"[pack.planar.axis],
                pack.planar.resolution, pack.planar.layer_count,
                100.0 * pack.manifest.lost_surface_fraction, pack.manifest.max_depth_complexity,
                seconds);
  }
  return 0;
}

}  // namespace

Runner addBakeCommand(CLI::App& app) {
  auto o = std::make_shared<BakeOptions>();
  CLI::App* cmd = app.add_subcommand("bake", "bake meshes (OBJ, PLY, OFF, STL) into impostor packs");
  cmd->add_option("meshes", o->meshes, "mesh files")->required();
  cmd->add_option("-o,--out", o->out, "pack folder (several meshes: a folder of packs)")->required();
  cmd->add_option("--layers", o->layers, "depth layers per texel");
  cmd->add_option("--resolution", o->resolution, "planar texels along each side");
  cmd->add_option("--axis", o->axis, "bake axis: auto, x, y or z");
  return [o] { return runBake(*o); };
}

}  // namespace boxcast::cli
