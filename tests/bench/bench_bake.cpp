// Bake speed: a ~50k-triangle sphere into a 4-layer 512^2 planar map plus a 6 x 256^2 x 4-layer
// cube map, with normals and albedo (no reprojection report). Prints rays per second.
#include <benchmark/benchmark.h>

#include "baker/cube_bake.h"
#include "baker/planar_bake.h"
#include "demo_scenes/shapes.h"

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

}  // namespace
