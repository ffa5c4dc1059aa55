// boxcast inspect PACK: what a pack holds and how good its bake was.
#include <cstdio>
#include <memory>

#include "cli_common.h"
#include "core/pack.h"

namespace boxcast::cli {

Runner addInspectCommand(CLI::App& app) {
  auto pack_dir = std::make_shared<std::string>();
  CLI::App* cmd = app.add_subcommand("inspect", "print a pack's manifest and bake report");
  cmd->add_option("pack", *pack_dir, "pack folder")->required();
  return [pack_dir] {
    const Pack pack = readPack(*pack_dir);
    const PackManifest& m = pack.manifest;
    std::printf("pack %s\n  format version %d\n  source %s (hash %s)\n  settings %s (hash %s)\n",
                pack_dir->c_str(), m.format_version, m.source_mesh.c_str(), m.source_hash.c_str(),
                m.settings.c_str(), m.settings_hash.c_str());
    std::printf("  box min (%g, %g, %g) max (%g, %g, %g)\n", m.box.min.x, m.box.min.y, m.box.min.z,
                m.box.max.x, m.box.max.y, m.box.max.z);
    std::printf("  planar: %d^2 texels, %d layers, axis %c\n", pack.planar.resolution,
                pack.planar.layer_count, "xyz"[pack.planar.axis]);
    std::printf("  bake report: surface lost %.4f %%, max depth complexity %d\n",
                100.0 * m.lost_surface_fraction, m.max_depth_complexity);
    return 0;
  };
}

}  // namespace boxcast::cli
