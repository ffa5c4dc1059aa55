// The CPU reference and the GPU run the same ray-cast (shaders/shared/raycast.h). Here the CPU
// casts every pixel's ray through that header and the lavapipe image must agree with it
// (expectVariantsMatchCpu, render_compare.h), for Risser's linear + binary 10 + 8 through the
// header's own entry points (castPlanarImpostor, castCubeImpostor). Every search method, the default
// among them, is held to the CPU the same way in test_search_methods.cpp.
#include <gtest/gtest.h>

#include "cube_raycast.h"
#include "raycast.h"
#include "render_compare.h"

namespace boxcast::test {
namespace {

// What castPlanarImpostor and castCubeImpostor march: 10 linear samples, 8 bisections.
ImpostorVariant risserVariant() {
  ImpostorVariant v;
  v.search = SearchMethod::linear_binary;
  v.linear_steps = 10;
  v.refine_steps = 8;
  return v;
}

TEST(CpuReference, GpuImpostorAgreesWithTheSharedRaycastOnTheCpu) {
  const auto dir = scratchFolder("cpu_reference");
  const Pack pack = bakeReferenceTorus(dir, Representation::planar);
  const std::vector<glm::vec4> texels = halfTexels(pack.planar);
  const shader::LayerTexture tex{pack.planar.resolution, pack.planar.resolution, texels.data()};
  expectVariantsMatchCpu(pack, Representation::planar, {risserVariant()},
                         [&](const ImpostorVariant&, glm::vec3 eye, glm::vec3 back, float t_near) {
                           return shader::castPlanarImpostor(tex, eye, back, t_near, pack.planar.axis, 10, 8);
                         });
}

TEST(CpuReference, GpuCubeMapImpostorAgreesWithTheSharedRaycastOnTheCpu) {
  const auto dir = scratchFolder("cpu_reference_cube");
  const Pack pack = bakeReferenceTorus(dir, Representation::cube);
  ASSERT_TRUE(pack.cube.has_value());
  const CubeReference ref = cubeReference(pack);
  expectVariantsMatchCpu(pack, Representation::cube, {risserVariant()},
                         [&](const ImpostorVariant&, glm::vec3 eye, glm::vec3 back, float t_near) {
                           return shader::castCubeImpostor(ref.texture, glm::vec4(1, 1, 0, 0), ref.centre,
                                                           ref.scale, eye, back, t_near, 10, 8);
                         });
}

}  // namespace
}  // namespace boxcast::test
