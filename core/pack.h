// The asset pack: a folder with manifest.json and the images of each representation. The image
// layout (file names, channels, row order, mips, tiles) is documented in pack_images.h; the
// manifest keys in pack_manifest.cpp.
//
// Packs are written under a temporary name beside the target and renamed when complete, so an
// interrupted bake never leaves a pack that loads. readPack refuses anything that does not match
// the manifest, with an InputError naming the file and the field, and checks every size against
// hard limits before it allocates anything (hostile packs).
//
// Which members are filled:
//   still planar pack:  planar (resolution > 0); planar_atlas empty; cube optional.
//   --representation cube: planar.resolution == 0 (nothing planar in the pack), cube set.
//   animated pack:      animation set; planar stays EMPTY (resolution 0) and the planar frames are
//                       in planar_atlas; cube (if any) holds the cube atlas, every face an atlas.
#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "core/box.h"
#include "core/cube_layers.h"
#include "core/planar_layers.h"

namespace boxcast {

// 2: albedo images, mip files, cube map, animation atlases, per-representation bake report.
// 4: cap flags of an open mesh's layers (<rep>_cap.png, pack_images.h).
// 5: an animated pack's clip table (Animation::clips) in place of one frame rate.
inline constexpr int kPackFormatVersion = 5;

// Hard limits for packs from unknown sources, checked before anything is allocated.
inline constexpr int kMaxImageSide = 8192;
inline constexpr uint64_t kMaxPackBytes = 1ull << 30;  // all images decoded as float

// How the frames of an animation lie in an atlas (shaders/shared/animation.h maps uvs). Frame f is
// tile (f % columns, f / columns); tile (c, r) covers texels [c*pitch + gutter, c*pitch + gutter +
// tile_resolution) along u (v likewise with r) where pitch = tile_resolution + 2*gutter. The
// atlas is square: resolution = columns * pitch, and rows == columns (spare tiles are empty).
struct TileGrid {
  int columns = 1;
  int rows = 1;
  int tile_resolution = 0;  // texels along each side of one frame's tile
  int gutter = 0;           // texels of replicated tile edge on each side of every tile
  int pitch() const { return tile_resolution + 2 * gutter; }
};

// One clip of an animated pack: atlas frames [first_frame, first_frame + frame_count), frame k
// showing the clip at time k / frames_per_second. A looping clip's frame after its last is its
// first (frame_count frames span the whole loop); one that does not loop holds its last.
struct ClipEntry {
  std::string name;
  int first_frame = 0;
  int frame_count = 1;
  double frames_per_second = 24.0;
  bool loop = true;
  double duration_s() const { return (loop ? frame_count : frame_count - 1) / frames_per_second; }
};

// The part of a pack's box (box coordinates, [0,1] per axis) that one frame holds
// (core/frame_bounds.h); lo > hi on some axis where it holds nothing.
struct FrameBounds {
  glm::vec3 lo{0.0f};
  glm::vec3 hi{1.0f};
};

struct Animation {
  int frame_count = 1;  // every clip's frames, in the atlas
  std::string source;   // "sequence PATTERN", "deform NAME" or "rig" (core/rig.h clips)
  std::vector<ClipEntry> clips;  // at least one; their frames in order, covering all frame_count
  TileGrid planar_tiles;  // meaningful when planar_atlas is set
  TileGrid cube_tiles;    // meaningful when cube is set (per face)
  // Not in the manifest: per frame, the part of the box its planar tile holds
  // (core/frame_bounds.h), which readPack derives from the atlas; empty without one (a ray then
  // searches the whole box).
  std::vector<FrameBounds> planar_frame_bounds;
};

// The bake report of one representation (baker/bake_report.h computes it).
struct RepresentationReport {
  std::string representation;          // "planar" or "cube"
  double lost_surface_fraction = 0.0;  // crossings dropped by the layer budget / all crossings
  int max_depth_complexity = 0;        // most crossings on one bake ray
  int view_count = 0;                  // reprojection views (0: not checked)
  double silhouette_iou = 1.0;         // baked volume vs mesh, the worst view
  double hole_fraction = 0.0;          // the worst view's holes / mesh pixels (core/coverage.h)
  double median_depth_error = 0.0;     // |depth difference| / box diagonal, pixels hit by both
  double p99_depth_error = 0.0;
  // The worst view's mean colour error (8-bit levels) over pixels hit by both: the baked albedo and
  // normal where the impostor's search lands against the mesh's material and normal at its own hit,
  // lit by the default light (baker/bake_report.h).
  double color_error = 0.0;
};

struct PackManifest {
  int format_version = kPackFormatVersion;
  std::string source_mesh;       // path of the mesh as given to the baker
  std::string source_hash;       // FNV-1a 64 of the mesh file's bytes, 16 hex digits
  std::string settings_hash;     // FNV-1a 64 of the canonical bake settings string
  std::string settings;          // the canonical bake settings string, e.g. "planar r=256 l=4 axis=auto"
  // The source surface's boundary edges (0: closed). An open mesh is baked with the generalized
  // winding number as its inside rule (baker/winding_number.h); surfaceDescription says so.
  uint64_t boundary_edges = 0;
  Box box;                       // the impostor box in model units (mesh bounds plus padding)
  double lost_surface_fraction = 0.0;  // share of surface crossings dropped by the layer budget
  int max_depth_complexity = 0;        // most surface crossings seen on one bake ray
  std::vector<RepresentationReport> report;  // per representation, in bake order
  std::optional<Animation> animation;
};

struct Pack {
  PackManifest manifest;
  PlanarLayers planar;                // still planar bake (resolution 0 when not baked)
  PlanarLayers planar_atlas;          // animated planar bake (resolution 0 when not animated)
  std::optional<CubeLayers> cube;     // cube map (an atlas per face when animated)
};

// Writes `pack` as the folder `dir` atomically (temporary folder, then rename; an existing pack
// at `dir` is replaced only once the new one is complete). Mips missing from the grids are built.
void writePack(const std::filesystem::path& dir, const Pack& pack);

// Reads and validates a pack folder. Throws InputError("<file>: <field/problem>") on any mismatch.
Pack readPack(const std::filesystem::path& dir);
// Its manifest only, validated as readPack validates it, without reading a pixel.
PackManifest readPackManifest(const std::filesystem::path& dir);

// The clip named `name`, or -1.
int findClip(const Animation& animation, const std::string& name);

// The bytes of every file in the pack folder.
uint64_t packDiskBytes(const std::filesystem::path& dir);

// FNV-1a 64-bit, as 16 lower-case hex digits. Used for the source and settings hashes.
std::string fnv1a64Hex(const void* data, size_t size);

}  // namespace boxcast
