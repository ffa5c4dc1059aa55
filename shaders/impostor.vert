#version 460
// One instanced box per impostor. Front faces are culled, so each covered pixel gets the
// back-face point; the fragment shader ray-casts from the eye to it.
#extension GL_GOOGLE_include_directive : require
#include "bindings.h"
#include "gpu_types.h"
#include "transform.h"

layout(std140, set = 0, binding = BC_BINDING_FRAME) uniform FrameBlock { FrameUniforms frame; };
layout(std430, set = 0, binding = BC_BINDING_INSTANCES) readonly buffer InstanceBlock {
  InstanceData instances[];
};
// The draw order (front to back, grouped by pack): box i of the draws is instance draw_order[i],
// so the CPU sorts 4-byte indices and never gathers the 64-byte instances (runtime/renderer.h).
layout(std430, set = 0, binding = BC_BINDING_DRAW_ORDER) readonly buffer DrawOrderBlock {
  uint draw_order[];
};
layout(push_constant) uniform PackBlock { PackConstants pack; };

layout(location = 0) out vec3 out_box;            // box coordinates of the back-face point
layout(location = 1) out vec3 out_world;          // world position of the back-face point
layout(location = 2) flat out vec3 out_eye_box;   // the eye in this instance's box coordinates
layout(location = 3) flat out vec4 out_rotation;  // instance rotation (for normals)
layout(location = 4) flat out vec3 out_scale;     // instance scale (for normals)
layout(location = 5) flat out uvec4 out_pose;     // animation pose (InstanceData::pose)
layout(location = 6) flat out uint out_object;     // the shadow map's id of the instance (gpu_types.h)

void main() {
  uint index = draw_order[gl_InstanceIndex];
  InstanceData inst = instances[index];
  // An indexed draw of the box's 12 triangles (runtime/renderer.cpp, kBoxCornerIndices): the
  // vertex is corner c, at (c & 1, (c >> 1) & 1, (c >> 2) & 1).
  int c = gl_VertexIndex;
  vec3 q = vec3(float(c & 1), float((c >> 1) & 1), float((c >> 2) & 1));
  vec3 model = pack.box_min.xyz + q * pack.box_size.xyz;
  vec3 world = inst.position_phase.xyz + rotateByQuat(inst.rotation, inst.scale_pack.xyz * model);
  out_box = q;
  out_world = world;
  out_eye_box = worldToBox(frame.eye_world.xyz, inst.position_phase.xyz, inst.rotation,
                           inst.scale_pack.xyz, pack.box_min.xyz, pack.box_size.xyz);
  out_rotation = inst.rotation;
  out_scale = inst.scale_pack.xyz;
  out_pose = inst.pose;
  out_object = index + 1u;
  gl_Position = frame.view_proj * vec4(world, 1.0);
}
