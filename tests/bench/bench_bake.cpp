// Bake speed: a ~50k-triangle sphere into a 4-layer 512^2 planar map plus a 6 x 256^2 x 4-layer
// cube map, with normals and albedo (no reprojection report). Prints rays per second. And what
// `bake` does by default (load, both representations, the report, the fit, the pack written) to
// real meshes: the 52k-triangle corpus armadillo (baker/mesh_corpus.h), and the elephant closed and
// with holes side by side (an open mesh's inside comes from the generalized winding number, its
// holes are capped); and a 50k-triangle rock written as exporters write UV spheres (a pole vertex
// per triangle, the seam column twice), baked from its OBJ file as `bake --representation both
// --resolution 512 --cube-resolution 256` does, and from memory unwelded (an open mesh of 50k
// triangles). And an animation: the closed elephant wobbling over 16 frames at the crowd's sizes,
// its frames baked in parallel (bake_pack.cpp) or, with one thread, in turn.
// docs/results/bake_speed.md has the figures.
#include <cmath>
#include <filesystem>
#include <numbers>

#include <benchmark/benchmark.h>

#include "baker/bake_pack.h"
#include "baker/cube_bake.h"
#include "baker/mesh_corpus.h"
#include "baker/planar_bake.h"
#include "core/mesh_writer.h"
#include "demo_scenes/shapes.h"
#include "runtime/gpu_assets.h"

namespace {

// A lumpy rock as a UV sphere written the way exporters write one: (rows + 1) x (segments + 1)
// vertices, one copy of the pole per pole triangle and the seam column twice (bit-identical
// copies). 224 segments x 112 rows: 49,728 triangles. The displacement is
// a smooth function of the direction (so every copy of a pole lies on the same point), within
// [0.7, 1.3]: star-shaped, closed once welded.
boxcast::TriangleMesh makeUnweldedRock() {
  constexpr int kSegments = 224, kRows = 112;
  constexpr float kPi = std::numbers::pi_v<float>;
  boxcast::TriangleMesh mesh;
  for (int row = 0; row <= kRows; ++row)
    for (int s = 0; s <= kSegments; ++s) {
      const float theta = kPi * float(row) / float(kRows), phi = 2.0f * kPi * float(s) / float(kSegments);
      const float r = row == 0 || row == kRows ? 0.0f : std::sin(theta);
      const glm::vec3 d(r * std::cos(phi), r * std::sin(phi), std::cos(theta));
      const float lump = 0.16f * std::sin(3.1f * d.x + 1.0f) * std::sin(2.3f * d.y + 2.0f) +
                         0.09f * std::sin(5.0f * d.z + 4.0f * d.x) + 0.05f * std::sin(9.0f * d.y - 7.0f * d.z);
      // The seam column copies phi = 0's position, as exporters copy a vertex they split.
      mesh.positions.push_back(s == kSegments ? mesh.positions[mesh.positions.size() - kSegments] : (1.0f + lump) * d);
    }
  const auto vertex = [&](int row, int s) { return static_cast<uint32_t>(row * (kSegments + 1) + s); };
  for (int row = 0; row < kRows; ++row)
    for (int s = 0; s < kSegments; ++s) {
      const uint32_t a = vertex(row, s), b = vertex(row + 1, s), c = vertex(row + 1, s + 1), d = vertex(row, s + 1);
      if (row > 0) mesh.triangles.emplace_back(a, b, d);  // counter-clockwise seen from outside
      if (row + 1 < kRows) mesh.triangles.emplace_back(d, b, c);
    }
  boxcast::computeCornerNormals(mesh);
  return mesh;
}

// The rock's OBJ, written once per process into the temp folder (and left there, for `bake` to
// be timed on the same file: docs/results/bake_speed.md).
const std::filesystem::path& unweldedRockObj() {
  static const std::filesystem::path path = [] {
    const std::filesystem::path p = std::filesystem::temp_directory_path() / "boxcast_bench_rock_unwelded.obj";
    boxcast::writeObj(makeUnweldedRock(), p);
    return p;
  }();
  return path;
}

void BM_BakePlanarAndCube(benchmark::State& state) {
  const boxcast::TriangleMesh mesh = boxcast::makeSphere(1.0f, 224);  // 2 * 224 * 111 = 49,728 triangles
  boxcast::PlanarBakeSettings planar;
  planar.resolution = 512;
  planar.axis = 2;  // fixed: the auto-axis search would add 3 x 64^2 rays
  boxcast::CubeBakeSettings cube;
  cube.resolution = 256;
  for (auto _ : state) {
    const boxcast::PlanarBakeResult p = boxcast::bakePlanar(mesh, planar);
    const boxcast::CubeBakeResult c = boxcast::bakeCube(mesh, cube, p.box);
    benchmark::DoNotOptimize(c.cube.faces[0].depth.data());
  }
  const double rays = 512.0 * 512.0 + 6.0 * 256.0 * 256.0;
  state.counters["triangles"] = static_cast<double>(mesh.triangles.size());
  state.counters["rays_per_s"] = benchmark::Counter(rays, benchmark::Counter::kIsIterationInvariantRate);
}
BENCHMARK(BM_BakePlanarAndCube)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(3);

// The counters every whole-bake benchmark reports: what the fit grew to, and the pack's size.
void packCounters(benchmark::State& state, const boxcast::Pack& pack, const std::filesystem::path& dir) {
  state.counters["triangles"] = 0;  // set by the caller
  state.counters["boundary_edges"] = double(pack.manifest.boundary_edges);
  state.counters["disk_bytes"] = double(boxcast::packDiskBytes(dir));
  state.counters["gpu_bytes_planar"] = double(boxcast::packGpuBytes(pack, false));
  state.counters["gpu_bytes_cube"] = double(boxcast::packGpuBytes(pack, true));
  state.counters["planar_layers"] = pack.planar.layer_count;
  state.counters["planar_resolution"] = pack.planar.resolution;
  state.counters["cube_resolution"] = pack.cube ? pack.cube->resolution : 0;
  state.counters["cube_layers"] = pack.cube ? pack.cube->layer_count : 0;
}

// `bake MESH` with the defaults, on a corpus mesh.
void bakeCorpusByDefault(benchmark::State& state, const char* name, double triangles) {
  const std::filesystem::path mesh = boxcast::corpusMeshPath(name, boxcast::defaultCorpusCache());
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / (std::string("boxcast_bench_bake_") + name);
  boxcast::Pack pack;
  for (auto _ : state) pack = boxcast::bakePackFromSource({mesh, ""}, dir, boxcast::BakeSettings{});
  packCounters(state, pack, dir);
  state.counters["triangles"] = triangles;
  std::filesystem::remove_all(dir);
}

void BM_BakeArmadilloByDefault(benchmark::State& state) { bakeCorpusByDefault(state, "armadillo", 52000); }
BENCHMARK(BM_BakeArmadilloByDefault)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(3);

// The same animal closed (5,558 triangles) and open (4,463 triangles, 106 holes), side by side.
void BM_BakeElephantClosedByDefault(benchmark::State& state) { bakeCorpusByDefault(state, "elephant", 5558); }
BENCHMARK(BM_BakeElephantClosedByDefault)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(3);
void BM_BakeElephantOpenByDefault(benchmark::State& state) { bakeCorpusByDefault(state, "elephant-with-holes", 4463); }
BENCHMARK(BM_BakeElephantOpenByDefault)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(3);

// `bake --representation both --resolution 512 --cube-resolution 256` (the fit off: the
// resolutions are the caller's), as the command line sets it.
boxcast::BakeSettings rockSettings() {
  boxcast::BakeSettings settings;
  settings.planar.resolution = 512;
  settings.cube_resolution = 256;
  settings.fit_to_mesh = false;
  return settings;
}

// The rock's OBJ through the loader: closed once loadMesh welds it (core/weld.h), open (1,116
// boundary edges) before.
void BM_BakeRockFromObj(benchmark::State& state) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / "boxcast_bench_bake_rock_obj";
  boxcast::Pack pack;
  for (auto _ : state) pack = boxcast::bakePackFromSource({unweldedRockObj(), ""}, dir, rockSettings());
  packCounters(state, pack, dir);
  state.counters["triangles"] = 49728;
  std::filesystem::remove_all(dir);
}
BENCHMARK(BM_BakeRockFromObj)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(3);

// The rock from memory as written, never welded: 50k triangles baked as an open mesh (its pole
// fans and seam are 1,116 boundary edges), the winding number's worst case here.
void BM_BakeRockUnweldedOpen(benchmark::State& state) {
  const boxcast::TriangleMesh mesh = makeUnweldedRock();
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / "boxcast_bench_bake_rock_open";
  boxcast::Pack pack;
  for (auto _ : state) pack = boxcast::bakePackFromMesh(mesh, "rock_unwelded", dir, rockSettings());
  packCounters(state, pack, dir);
  state.counters["triangles"] = double(mesh.triangles.size());
  std::filesystem::remove_all(dir);
}
BENCHMARK(BM_BakeRockUnweldedOpen)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(3);

// 16 frames of the elephant wobbling, planar 128 and cube 64 (the crowd's sizes, no growth: an
// animation does not grow), with the report; state.range(0) threads (0: every core, the frames
// shared among them; 1: frame after frame).
void BM_BakeAnimatedElephant(benchmark::State& state) {
  const std::filesystem::path mesh = boxcast::corpusMeshPath("elephant", boxcast::defaultCorpusCache());
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / "boxcast_bench_bake_animated";
  boxcast::BakeSettings settings;
  settings.planar.resolution = 128;
  settings.cube_resolution = 64;
  settings.deform = boxcast::Deformation::kWobble;
  settings.frame_count = 16;
  settings.threads = int(state.range(0));
  boxcast::Pack pack;
  for (auto _ : state) pack = boxcast::bakePackFromSource({mesh, ""}, dir, settings);
  packCounters(state, pack, dir);
  state.counters["triangles"] = 5558;
  state.counters["frames"] = settings.frame_count;
  std::filesystem::remove_all(dir);
}
BENCHMARK(BM_BakeAnimatedElephant)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(3);

}  // namespace
