#version 460
#extension GL_GOOGLE_include_directive : require
#include "bindings.h"
#include "gpu_types.h"
#include "shading.h"

layout(std140, set = 0, binding = BC_BINDING_FRAME) uniform FrameBlock { FrameUniforms frame; };
layout(push_constant) uniform MeshBlock { MeshConstants mesh; };
// With shadows (the `shadows` effect) a SPIR-V of its own, as it declares the shadow map's
// bindings: the mesh passes without them (runtime/instanced_meshes.h) keep a layout that lacks them.
#ifndef BC_MESH_SHADOWS
#define BC_MESH_SHADOWS 0
#endif
#if BC_MESH_SHADOWS
#include "shadow_map.glsl"
#endif

// BC_MESH_PLAIN: the polygon peer of `bench instances` (runtime/instanced_meshes.h), whose meshes
// carry no materials: the draw's colour alone, without the material set or its inputs.
#ifndef BC_MESH_PLAIN
#define BC_MESH_PLAIN 0
#endif
#if !BC_MESH_PLAIN
layout(set = BC_SET_MESH_MATERIAL, binding = BC_BINDING_MESH_ALBEDO) uniform sampler2D mesh_albedo;
#endif

layout(location = 0) in vec3 in_world;
layout(location = 1) in vec3 in_normal;
#if !BC_MESH_PLAIN
layout(location = 2) in vec3 in_factor;
layout(location = 3) in vec2 in_uv;
#endif
layout(location = 0) out vec4 out_color;

// IEC 61966-2-1's encoding, as core/surface_material.h's linearToSrgb.
vec3 encodeSrgb(vec3 linear) {
  vec3 low = linear * 12.92;
  vec3 high = 1.055 * pow(linear, vec3(1.0 / 2.4)) - 0.055;
  return mix(high, low, lessThanEqual(linear, vec3(0.0031308)));
}

void main() {
  vec3 to_eye = normalize(frame.eye_world.xyz - in_world);
  vec3 light_color = frame.light_color.rgb;
  // The other objects' shadows (shadow_map.glsl); a mesh's shadow on itself is not drawn, as in
  // the ray tracer.
#if BC_MESH_SHADOWS
  light_color *= shadowMapVisibility(in_world, in_normal, meshObjectId(mesh.albedo.w));
#endif
  // The albedo the baker bakes (TriangleMesh::albedoAt): the corner factors interpolated, times
  // the texture (decoded by its sRGB format before filtering), encoded; times the draw's tint.
#if BC_MESH_PLAIN
  vec3 albedo = mesh.albedo.rgb;
#else
  vec3 linear = clamp(in_factor * texture(mesh_albedo, in_uv).rgb, 0.0, 1.0);
  vec3 albedo = mesh.albedo.rgb * encodeSrgb(linear);
#endif
  vec3 color = shadeBlinnPhong(in_normal, to_eye, frame.light_dir.xyz, albedo, light_color,
                               frame.light_color.w);
  out_color = vec4(color, 1.0);
}
