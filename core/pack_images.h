// The images of one representation in a pack folder. Binding for the runtime loader:
//
//   <rep>_depth.exr      RGBA, HALF: channel c of texel (i, j) = layer c. Scanline y = v index j
//                        (written j = 0 first, no vertical flip). Layers 4..7 go the same way to
//                        <rep>_depth_1.exr. Channels beyond layer_count hold 1.
//   <rep>_normal_L.png   RGB8 per layer L: round(n * 127.5 + 127.5); an empty normal (0,0,0) is
//                        (128,128,128) and reads back as (0,0,0) (anything shorter than 0.5).
//   <rep>_albedo_L.png   RGB8 per layer L: round(albedo * 255), as stored in the source (sRGB).
//   <rep>_cap_L.png      Grey 8-bit per layer L, only where the grids hold cap flags
//                        (PlanarLayers::cap, an open mesh's): the flag as it is, 0..255. Level 0
//                        only: no search reads a mip.
//   <name>.mipK.<ext>    mip level K >= 1 of every image above, e.g. planar_depth.mip1.exr, half
//                        the side of level K-1 (layer_mips.h gives the rule). The manifest's
//                        <rep>.mip_levels counts level 0 too.
//
// <rep> is "planar" or "cube". A cube image stacks the six faces vertically in face order
// (+X, -X, +Y, -Y, +Z, -Z): width R, height 6R, face f in scanlines [f*R, (f+1)*R); uploaded as
// a 2D array texture with 6 layers, one face per layer. An animation atlas is just a larger grid
// (pack.h, TileGrid), stored the same way.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "core/planar_layers.h"

namespace boxcast {

struct LayerImageNames {
  std::string key;                  // manifest object holding the names: "planar" or "cube"
  std::vector<std::string> depth;   // one per 4 layers
  std::vector<std::string> normal;  // one per layer
  std::vector<std::string> albedo;  // one per layer
  std::vector<std::string> cap;     // one per layer where the grids hold cap flags, else none
};

// Level-0 file names for a representation prefix ("planar", "cube"); `caps`: the grids hold cap flags.
LayerImageNames layerImageNames(const std::string& prefix, int layer_count, bool caps = false);

// "planar_depth.exr", 2 -> "planar_depth.mip2.exr"; level 0 is the name itself.
std::string mipFileName(const std::string& level0, int level);

// Writes every image of `stack` (grids of one resolution and layer count, stacked vertically) and
// of their mips (each grid must carry the same number of mips); the cap files if `names` has them
// (each grid must then hold cap flags).
void writeLayerImages(const std::filesystem::path& dir, const LayerImageNames& names,
                      const std::vector<const PlanarLayers*>& stack);

// Reads level `level` of every image into `stack` (grids already given resolution and layer count;
// their arrays are filled). `field` names the manifest field of the expected resolution, for errors.
void readLayerImages(const std::filesystem::path& dir, const LayerImageNames& names, int level,
                     const std::string& field, const std::vector<PlanarLayers*>& stack);

// Refuses a manifest image name that could leave the pack folder: empty, '/', '\\', "..", an
// absolute path, or (once it exists) a symlink resolving outside `dir`. Returns the path.
std::filesystem::path packImagePath(const std::filesystem::path& dir, const std::string& name);

}  // namespace boxcast
