// Bake speed: a ~50k-triangle sphere into a 4-layer 512^2 planar map plus a 6 x 256^2 x 4-layer
// cube map, with normals and albedo (no reprojection report). Prints rays per second. And what
// `bake` does by default to a real 52k-triangle mesh (the corpus armadillo, baker/mesh_corpus.h):
// load, both representations, the report, the fit, the pack written; with its bytes on disk and
// on the GPU.
#include <filesystem>

#include <benchmark/benchmark.h>

#include "baker/bake_pack.h"
#include "baker/cube_bake.h"
#include "baker/mesh_corpus.h"
#include "baker/planar_bake.h"
#include "demo_scenes/shapes.h"
#include "runtime/gpu_assets.h"

namespace {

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

void BM_BakeArmadilloByDefault(benchmark::State& state) {
  const std::filesystem::path mesh = boxcast::corpusMeshPath("armadillo", boxcast::defaultCorpusCache());
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / "boxcast_bench_bake_armadillo";
  boxcast::Pack pack;
  for (auto _ : state) pack = boxcast::bakePackFromSource({mesh, ""}, dir, boxcast::BakeSettings{});
  state.counters["disk_bytes"] = double(boxcast::packDiskBytes(dir));
  state.counters["gpu_bytes_planar"] = double(boxcast::packGpuBytes(pack, false));
  state.counters["gpu_bytes_cube"] = double(boxcast::packGpuBytes(pack, true));
  state.counters["planar_layers"] = pack.planar.layer_count;
  state.counters["cube_resolution"] = pack.cube ? pack.cube->resolution : 0;
  std::filesystem::remove_all(dir);
}
BENCHMARK(BM_BakeArmadilloByDefault)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(3);

}  // namespace
