#version 460
// The counting variant of the instanced polygon peer (runtime/instanced_meshes.h): mesh.frag's
// shading plus a count of its invocations, for "shaded fragments per covered pixel". Early
// fragment tests are forced: a shader that writes memory would otherwise be run before the depth
// test and count fragments that the plain variant (mesh.frag, early depth) never shades.
#extension GL_GOOGLE_include_directive : require
#include "bindings.h"
#include "gpu_types.h"
#include "shading.h"

layout(early_fragment_tests) in;
layout(std140, set = 0, binding = BC_BINDING_FRAME) uniform FrameBlock { FrameUniforms frame; };
layout(push_constant) uniform MeshBlock { MeshConstants mesh; };
layout(std430, set = 0, binding = BC_BINDING_COUNTERS) buffer CounterBlock { uint shaded_fragments; };

layout(location = 0) in vec3 in_world;
layout(location = 1) in vec3 in_normal;
layout(location = 0) out vec4 out_color;

void main() {
  atomicAdd(shaded_fragments, 1u);
  vec3 to_eye = normalize(frame.eye_world.xyz - in_world);
  vec3 color = shadeBlinnPhong(in_normal, to_eye, frame.light_dir.xyz, mesh.albedo.rgb,
                               frame.light_color.rgb, frame.light_color.w);
  out_color = vec4(color, 1.0);
}
