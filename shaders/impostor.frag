#version 460
// Planar multi-layer impostor: entry by slab test, linear + binary search through the depth
// layers (shared/raycast.h), true depth out, Blinn-Phong with the baked normal.
#extension GL_GOOGLE_include_directive : require
#include "bindings.h"
#include "gpu_types.h"
#include "raycast.h"
#include "shading.h"
#include "transform.h"

layout(constant_id = BC_SPEC_LINEAR_STEPS) const int kLinearSteps = 10;
layout(constant_id = BC_SPEC_REFINE_STEPS) const int kRefineSteps = 8;

layout(std140, set = 0, binding = BC_BINDING_FRAME) uniform FrameBlock { FrameUniforms frame; };
layout(set = 1, binding = BC_BINDING_DEPTH_LAYERS) uniform sampler2D depth_layers;
layout(set = 1, binding = BC_BINDING_NORMALS) uniform sampler2DArray layer_normals;
layout(push_constant) uniform PackBlock { PackConstants pack; };

layout(location = 0) in vec3 in_box;
layout(location = 1) in vec3 in_world;
layout(location = 2) flat in vec3 in_eye_box;
layout(location = 3) flat in vec4 in_rotation;
layout(location = 4) flat in vec3 in_scale;

layout(location = 0) out vec4 out_color;

void main() {
  // The near plane as a fraction of the eye -> back-face segment (view depth is linear in t).
  float back_depth = -(frame.view * vec4(in_world, 1.0)).z;
  float t_near = frame.viewport.z / max(back_depth, 1e-30);
  PlanarHit hit = castPlanarImpostor(depth_layers, in_eye_box, in_box, t_near, pack.layer_info.x,
                                     kLinearSteps, kRefineSteps);
  if (!hit.hit) discard;

  vec3 world_hit = mix(frame.eye_world.xyz, in_world, hit.t);
  vec4 clip = frame.view_proj * vec4(world_hit, 1.0);
  gl_FragDepth = clip.z / clip.w;

  vec3 n_model = textureLod(layer_normals, vec3(hit.point.xy, float(hit.layer)), 0.0).xyz * 2.0 - 1.0;
  vec3 n_world = normalToWorld(n_model, in_rotation, in_scale);
  vec3 to_eye = normalize(frame.eye_world.xyz - world_hit);
  vec3 color = shadeBlinnPhong(n_world, to_eye, frame.light_dir.xyz, pack.albedo.rgb,
                               frame.light_color.rgb, frame.light_color.w);
  out_color = vec4(color, 1.0);
}
