#version 460
// The impostor ray-cast: entry by slab test, linear + binary search through the baked layers
// (shared/raycast.h for planar packs, shared/cube_raycast.h for cube maps), true depth out,
// Blinn-Phong with the baked normal and albedo. Representation and animation are specialization
// constants: a pipeline is built per combination a scene draws, and pays for nothing else.
//
// Writing gl_FragDepth turns off early depth testing, so hidden fragments would all march. With
// the occlusion test the renderer draws the front-to-back sorted instances in batches and hands
// each batch the depth buffer as it stood before it (occluder_depth); a fragment whose box entry
// lies behind that depth leaves after one fetch. BC_WRITE_DEPTH=0 builds the baseline without
// depth output (box-face depth, early-z on).
#extension GL_GOOGLE_include_directive : require
#include "animation.h"
#include "bindings.h"
#include "cube_raycast.h"
#include "gpu_types.h"
#include "raycast.h"
#include "shading.h"
#include "transform.h"

#ifndef BC_WRITE_DEPTH
#define BC_WRITE_DEPTH 1
#endif

layout(constant_id = BC_SPEC_LINEAR_STEPS) const int kLinearSteps = 10;
layout(constant_id = BC_SPEC_REFINE_STEPS) const int kRefineSteps = 8;
layout(constant_id = BC_SPEC_OCCLUSION_TEST) const bool kOcclusionTest = false;
layout(constant_id = BC_SPEC_COUNT_FRAGMENTS) const bool kCountFragments = false;
layout(constant_id = BC_SPEC_CUBE) const bool kCube = false;
layout(constant_id = BC_SPEC_ANIMATED) const bool kAnimated = false;

layout(std140, set = 0, binding = BC_BINDING_FRAME) uniform FrameBlock { FrameUniforms frame; };
layout(set = 0, binding = BC_BINDING_OCCLUDER_DEPTH) uniform sampler2D occluder_depth;
layout(std430, set = 0, binding = BC_BINDING_COUNTERS) buffer CounterBlock { uint shaded_fragments; };
layout(set = 1, binding = BC_BINDING_DEPTH_LAYERS) uniform sampler2D depth_layers;
layout(set = 1, binding = BC_BINDING_NORMALS) uniform sampler2DArray layer_normals;
layout(set = 1, binding = BC_BINDING_CUBE_LAYERS) uniform sampler2DArray cube_layers;
layout(set = 1, binding = BC_BINDING_ALBEDO) uniform sampler2DArray layer_albedo;
layout(push_constant) uniform PackBlock { PackConstants pack; };

layout(location = 0) in vec3 in_box;
layout(location = 1) in vec3 in_world;
layout(location = 2) flat in vec3 in_eye_box;
layout(location = 3) flat in vec4 in_rotation;
layout(location = 4) flat in vec3 in_scale;
layout(location = 5) flat in float in_phase;

layout(location = 0) out vec4 out_color;

#if !BC_WRITE_DEPTH
// Depth comes from the rasteriser, so the test may run before the shader even though the debug
// counter writes memory (which would otherwise force late tests).
layout(early_fragment_tests) in;
#endif

// Reversed-Z depth of a point at fraction t of the eye -> back-face segment.
float depthAt(float t) {
  vec4 clip = frame.view_proj * vec4(mix(frame.eye_world.xyz, in_world, t), 1.0);
  return clip.z / clip.w;
}

void main() {
  // The near plane as a fraction of the eye -> back-face segment (view depth is linear in t).
  float back_depth = -(frame.view * vec4(in_world, 1.0)).z;
  float t_near = frame.viewport.z / max(back_depth, 1e-30);
  if (kOcclusionTest) {
    // Reversed-Z: larger is nearer. Something drawn earlier is nearer than the box's nearest
    // point on this ray, so nothing in the box can show here.
    float entry_t = impostorEntryT(in_eye_box, in_box, t_near);
    if (entry_t >= 1.0 || texelFetch(occluder_depth, ivec2(gl_FragCoord.xy), 0).r > depthAt(entry_t))
      discard;
  }
  if (kCountFragments) atomicAdd(shaded_fragments, 1u);

  vec4 tile = vec4(1.0, 1.0, 0.0, 0.0);
  if (kAnimated) {
    int f = animationFrame(int(frame.time.x), frame.time.y, in_phase, pack.layer_info.z,
                           int(pack.cube_centre.w));
    tile = animationTileTransform(f, int(pack.tiles.x), pack.tiles.y, pack.tiles.z);
  }

  float hit_t;
  vec3 texel;  // uv and array layer of the hit's normal and albedo
  if (kCube) {
    CubeHit hit = castCubeImpostor(cube_layers, tile, pack.cube_centre.xyz, pack.cube_scale.xyz,
                                   in_eye_box, in_box, t_near, kLinearSteps, kRefineSteps);
    if (!hit.hit) discard;
    hit_t = hit.t;
    CubeCoord c = cubeFaceUv((hit.point - pack.cube_centre.xyz) * pack.cube_scale.xyz);
    texel = vec3(tile.zw + c.uv * tile.xy, float(c.face * pack.layer_info.y + hit.layer));
  } else {
    PlanarHit hit = castPlanarImpostorTiled(depth_layers, tile, in_eye_box, in_box, t_near,
                                            pack.layer_info.x, kLinearSteps, kRefineSteps);
    if (!hit.hit) discard;
    hit_t = hit.t;
    texel = vec3(tile.zw + hit.point.xy * tile.xy, float(hit.layer));
  }

  vec3 world_hit = mix(frame.eye_world.xyz, in_world, hit_t);
#if BC_WRITE_DEPTH
  gl_FragDepth = depthAt(hit_t);
#endif

  vec3 n_model = textureLod(layer_normals, texel, 0.0).xyz * 2.0 - 1.0;
  vec3 albedo = textureLod(layer_albedo, texel, 0.0).rgb * pack.albedo.rgb;
  vec3 n_world = normalToWorld(n_model, in_rotation, in_scale);
  vec3 to_eye = normalize(frame.eye_world.xyz - world_hit);
  vec3 color = shadeBlinnPhong(n_world, to_eye, frame.light_dir.xyz, albedo,
                               frame.light_color.rgb, frame.light_color.w);
  out_color = vec4(color, 1.0);
}
