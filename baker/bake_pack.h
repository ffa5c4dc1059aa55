// The whole bake of one source (a mesh file, a mesh sequence, or a mesh plus a deformation) into
// one pack folder: every representation asked for, the animation atlas, the bake report.
#pragma once

#include <atomic>
#include <chrono>
#include <filesystem>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "baker/deform.h"
#include "baker/planar_bake.h"
#include "core/pack.h"

namespace boxcast {

// One clip of a procedural animation of several (BakeSettings::deform_clips): the rest mesh
// deformed over frame_count frames, a loop.
struct DeformClip {
  std::string name;
  Deformation deformation = Deformation::kSwim;
  int frame_count = 8;
};

struct BakeSettings {
  PlanarBakeSettings planar;      // resolution, layers (planar), axis
  bool bake_planar = true;
  bool bake_cube = true;
  int cube_resolution = 128;
  int cube_layers = 4;            // 4 or 8: one RGBA texel per face texel, or two
  std::optional<Deformation> deform;  // with frame_count frames
  std::vector<DeformClip> deform_clips;  // or several clips, in this order (bakePackFromMesh only)
  int frame_count = 1;
  int frames_per_second = 24;     // a deformation's or a sequence's; about that, a rig's clips (rig_frames.h)
  // A rigged asset's clips (core/rig.h): every one by default, or those named; bake_clips false
  // bakes its rest pose alone (the command line's --still).
  std::vector<std::string> clips;
  std::vector<std::string> once_clips;  // of those, the ones that play once (the others loop)
  bool bake_clips = true;
  // A rig's clips at frames_per_second even where they key whole meshes (MD2), which otherwise
  // bake one frame a key (the command line's --fps sets it).
  bool clip_rate_given = false;
  // A still pack whose report falls short of the accuracy bar (bake_report.h) is baked once more
  // where the mesh needs it: 8 layers where 4 lose surface (planar, and the cube map), then a cube
  // map of twice the resolution; each larger bake is kept only where it measures better. Needs
  // `report`. The command line turns it off when --layers, --cube-layers or --cube-resolution is given.
  bool fit_to_mesh = true;
  // With fit_to_mesh: the planar resolution grows too (kGrownPlanarResolutions), unless the caller
  // chose it (the command line's --resolution): then only the layers grow.
  bool grow_planar_resolution = true;
  // Not part of the canonical text:
  bool report = true;             // run the reprojection check
  int threads = 0;                // per bake; 0 = every core
  bool strict = false;            // an OBJ's missing texture is an error, not a warning (loadMesh)

  std::string canonical() const;  // planar-only still bakes: PlanarBakeSettings::canonical() (+ " fit")
};

inline constexpr int kCubeLayers = 4;
// What BakeSettings::fit_to_mesh grows to: the most layers the runtime draws (planar and cube), and
// the cube map's resolutions tried in turn above the default 128, while each measures better and
// the bar is still not met.
inline constexpr int kMaxPlanarLayers = 8;
inline constexpr int kMaxCubeLayers = 8;
// 384 is tried only where 256 still falls short: an open mesh's rims, placed to a texel
// (docs/results/real_meshes.md, point 6).
inline constexpr int kGrownCubeResolutions[] = {256, 384};
// The planar resolutions tried in turn above the one asked for, once the layers have grown, with the
// same rule.
inline constexpr int kGrownPlanarResolutions[] = {512};

// A mesh file, or (frames_pattern set) a printf-pattern mesh sequence (mesh_sequence.h).
struct BakeSource {
  std::filesystem::path mesh;
  std::string frames_pattern;
  std::string name() const { return frames_pattern.empty() ? mesh.string() : frames_pattern; }
};

struct BakeProgress {
  std::atomic<int> rows_done{0};
  std::atomic<int> rows_total{0};
  // "loading", "baking" (the rays), "checking" (the reprojection report), "writing" (mips and
  // images); the last two take a while at high resolution with every row already done.
  std::atomic<const char*> phase{""};
  // Each phase's wall time, in order (written by the baking thread; read once the bake returns).
  std::vector<std::pair<const char*, double>> phase_seconds;

  // Ends the current phase (if any) and starts `next` (nullptr: none).
  void enter(const char* next);

 private:
  std::chrono::steady_clock::time_point phase_start_;
};

// Enters `phase` on `progress` when there is one.
inline void enterPhase(BakeProgress* progress, const char* phase) {
  if (progress) progress->enter(phase);
}

// Loads and bakes `source` and writes the pack at `pack_dir` atomically. On any InputError nothing
// is written.
Pack bakePackFromSource(const BakeSource& source, const std::filesystem::path& pack_dir, const BakeSettings& settings,
                        BakeProgress* progress = nullptr);

// FNV-1a of the source's bytes (every frame of a sequence, in order); InputError if unreadable.
std::string sourceHash(const BakeSource& source);

// FNV-1a of an in-memory mesh's positions and triangles: the source hash bakePackFromMesh records.
std::string meshHash(const TriangleMesh& mesh);

// True when `pack_dir` loads and was baked from these very bytes with these settings.
bool packUpToDate(const BakeSource& source, const std::filesystem::path& pack_dir, const BakeSettings& settings);

// Compatibility (demo, GPU tests): planar only, with the bake report.
Pack bakePackFromFile(const std::filesystem::path& mesh_path, const std::filesystem::path& pack_dir,
                      const PlanarBakeSettings& settings);

// The pack in `pack_dir` if it loads and was baked by bakePackFromMesh from this very mesh (by its
// hash: a change to a generator rebakes), source name and settings; nullopt otherwise (not baked
// yet, baked from something else, or by an older build). For procedural packs cached between runs.
std::optional<Pack> cachedPackFromMesh(const TriangleMesh& mesh, const std::string& source_name,
                                       const std::filesystem::path& pack_dir, const BakeSettings& settings);

// Bakes an in-memory mesh (procedural asteroids, tests); `source_name` and the hash of the mesh's
// own arrays stand in for the source file.
Pack bakePackFromMesh(const TriangleMesh& mesh, const std::string& source_name,
                      const std::filesystem::path& pack_dir, const PlanarBakeSettings& settings);
Pack bakePackFromMesh(const TriangleMesh& mesh, const std::string& source_name,
                      const std::filesystem::path& pack_dir, const BakeSettings& settings);

}  // namespace boxcast
