#version 460
// Polygon meshes: the planet, and the source mesh as ground truth for the impostor.
#extension GL_GOOGLE_include_directive : require
#include "bindings.h"
#include "gpu_types.h"

layout(std140, set = 0, binding = BC_BINDING_FRAME) uniform FrameBlock { FrameUniforms frame; };
layout(push_constant) uniform MeshBlock { MeshConstants mesh; };

// runtime/gpu_mesh.h, MeshVertex.
layout(location = 0) in vec3 in_position;
layout(location = 1) in vec3 in_normal;
layout(location = 2) in vec3 in_factor;
layout(location = 3) in vec2 in_uv;
layout(location = 0) out vec3 out_world;
layout(location = 1) out vec3 out_normal;
layout(location = 2) out vec3 out_factor;
layout(location = 3) out vec2 out_uv;

void main() {
  vec4 world = mesh.model * vec4(in_position, 1.0);
  out_world = world.xyz;
  out_normal = transpose(inverse(mat3(mesh.model))) * in_normal;
  out_factor = in_factor;
  out_uv = in_uv;
  gl_Position = frame.view_proj * world;
}
