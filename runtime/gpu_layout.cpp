// The C++ side of the shared GPU structs must match std140/std430 exactly.
#include <cstddef>

#include "gpu_types.h"

namespace boxcast::shader {

static_assert(sizeof(InstanceData) == 64);
static_assert(offsetof(InstanceData, pose) == 48);
static_assert(offsetof(InstanceData, rotation) == 16);
static_assert(offsetof(InstanceData, scale_pack) == 32);
static_assert(sizeof(FrameUniforms) == 336);
static_assert(offsetof(FrameUniforms, light_view_proj) == 256);
static_assert(offsetof(FrameUniforms, shadow_map) == 320);
static_assert(offsetof(FrameUniforms, proj) == 64);
static_assert(offsetof(FrameUniforms, view_proj) == 128);
static_assert(offsetof(FrameUniforms, eye_world) == 192);
static_assert(offsetof(FrameUniforms, viewport) == 240);
static_assert(sizeof(PackConstants) == 112);
static_assert(offsetof(PackConstants, cube_centre) == 64);
static_assert(offsetof(PackConstants, tiles) == 96);
static_assert(offsetof(PackConstants, albedo) == 32);
static_assert(offsetof(PackConstants, layer_info) == 48);
static_assert(sizeof(MeshConstants) == 80);
static_assert(offsetof(MeshConstants, albedo) == 64);

}  // namespace boxcast::shader
