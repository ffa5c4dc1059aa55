// Quake II's MD2 models (id Software, 1997): a header of counts and offsets, then skins, texture
// coordinates, triangles, and frames of vertices quantised to a byte per coordinate (each frame
// with its own scale, translation and 16-character name). assimp reads one frame per import; this
// reads them all, in the vertex order of assimp's mesh, so that the frames become a rig's keys.
#pragma once

#include <cstdint>
#include <filesystem>
#include <glm/glm.hpp>
#include <string>
#include <vector>

#include "core/rig.h"

namespace boxcast {

// Quake II's server runs at 10 ticks a second and its models step one frame a tick, so an MD2's
// frames are keys 0.1 s apart.
inline constexpr double kMd2FramesPerSecond = 10.0;

struct Md2Model {
  std::vector<std::string> frame_names;  // as the file spells them ("run1", "stand01")
  // Per frame, three positions per triangle in the file's triangle order: assimp's mesh layout
  // (its MD2 reader shares no vertices), in Quake's axes (z up; assimp 5.2.5 turns them to y up
  // in its root node, not in the mesh).
  std::vector<std::vector<glm::vec3>> frames;
};

// Reads `path`, every count and offset of its header checked against the file (InputError naming
// the file and the field), and every triangle's vertices and texture coordinates against their
// counts. assimp's MD2 reader checks its tables with 32-bit sums that a hostile header can wrap
// around, and clamps a bad index with a log line nobody sees, so both imports call this before
// they hand an MD2 to assimp.
Md2Model readMd2(const std::filesystem::path& path);

// A run of frames whose names differ only in their trailing digits ("run1" .. "run6"): what Quake
// plays as one animation.
struct Md2Animation {
  std::string name;  // the frames' name without its trailing digits ("run")
  uint32_t first_frame = 0;
  uint32_t frame_count = 0;
};

// The runs of `frame_names`, in file order (a name that comes back after another run is a run of
// its own; a name of digits only is called "frames").
std::vector<Md2Animation> md2Animations(const std::vector<std::string>& frame_names);

// One clip of vertex keys per animation, named as md2Animations names it, its keys
// kMd2FramesPerSecond apart from 0 (a clip of one frame lasts 0 s), each key a frame's positions.
std::vector<Clip> md2Clips(Md2Model model);

}  // namespace boxcast
