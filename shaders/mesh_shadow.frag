#version 460
// A polygon mesh as a shadow caster (runtime/shadow_pass.h): its depth comes from the rasteriser;
// the texel gets the draw's object id (meshObjectId, shadow_map.glsl).
#extension GL_GOOGLE_include_directive : require
#include "bindings.h"
#include "gpu_types.h"

layout(push_constant) uniform MeshBlock { MeshConstants mesh; };
layout(location = 0) out uint out_object;

void main() { out_object = meshObjectId(mesh.albedo.w); }
