#version 460
// The polygon peer of the impostor pass (runtime/instanced_meshes.h): one instanced draw of a
// triangle mesh per mesh and LOD, each instance placed by the same InstanceData as an impostor
// (position, rotation, non-uniform scale), so both draw exactly the same objects.
#extension GL_GOOGLE_include_directive : require
#include "bindings.h"
#include "gpu_types.h"
#include "transform.h"

layout(std140, set = 0, binding = BC_BINDING_FRAME) uniform FrameBlock { FrameUniforms frame; };
layout(std430, set = 0, binding = BC_BINDING_INSTANCES) readonly buffer InstanceBlock {
  InstanceData instances[];
};

layout(location = 0) in vec3 in_position;  // model units
layout(location = 1) in vec3 in_normal;    // model space
layout(location = 0) out vec3 out_world;
layout(location = 1) out vec3 out_normal;

void main() {
  InstanceData inst = instances[gl_InstanceIndex];  // includes the draw's firstInstance
  vec3 world = inst.position_phase.xyz + rotateByQuat(inst.rotation, inst.scale_pack.xyz * in_position);
  out_world = world;
  out_normal = normalToWorld(in_normal, inst.rotation, inst.scale_pack.xyz);
  gl_Position = frame.view_proj * vec4(world, 1.0);
}
