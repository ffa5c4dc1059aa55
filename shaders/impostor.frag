#version 460
// The impostor ray-cast of the box pass: the rasteriser hands each covered pixel its back-face
// point (or, with front faces, its entry point); impostor_common.glsl marches the pack's layers
// (shared/raycast.h for planar packs, shared/cube_raycast.h for cube maps) and shades the hit.
//
// How the true depth gets out (BC_WRITE_DEPTH, one SPIR-V each):
//   2  nearest-hit buffer (the default where 64-bit atomics exist, runtime/nearest_hit.h): the hit
//      goes into a per-pixel uint64 (depth bits high, colour low) by atomicMax, and a compute pass
//      resolves it into the colour and depth targets. The shader writes no gl_FragDepth, so it
//      keeps lavapipe's fast early-test path, and a fragment whose box entry lies behind the
//      nearest hit so far (instances come front to back) skips the march.
//   1  gl_FragDepth: exact, but every fragment runs late-tested; with the occlusion test the
//      instances come in batches, each tested against the depth before it (occluder_depth).
//   0  no depth output: the box-face baseline with early-z, for the overdraw benchmark.
#extension GL_GOOGLE_include_directive : require

#ifndef BC_WRITE_DEPTH
#define BC_WRITE_DEPTH 1
#endif
#if BC_WRITE_DEPTH == 2
#extension GL_EXT_shader_explicit_arithmetic_types_int64 : require
#extension GL_EXT_shader_atomic_int64 : require
#endif
#include "impostor_common.glsl"
#if BC_WRITE_DEPTH == 2
#include "nearest_word.h"
#endif

layout(set = 0, binding = BC_BINDING_OCCLUDER_DEPTH) uniform sampler2D occluder_depth;

layout(location = 0) in vec3 in_box;
layout(location = 1) in vec3 in_world;
layout(location = 2) flat in vec3 in_eye_box;
layout(location = 3) flat in vec4 in_rotation;
layout(location = 4) flat in vec3 in_scale;
layout(location = 5) flat in uvec4 in_pose;
layout(location = 6) flat in uint in_object;

layout(location = 0) out vec4 out_color;

#if BC_WRITE_DEPTH == 0 || BC_WRITE_DEPTH == 2
// Depth comes from the rasteriser (or not from this pass at all), so the tests may run before the
// shader even though it writes memory (which would otherwise force late tests). On lavapipe a
// late-tested fragment was measured about 7x dearer even when it only discards.
layout(early_fragment_tests) in;
#endif
#if BC_WRITE_DEPTH == 2
layout(std430, set = 0, binding = BC_BINDING_NEAREST_HIT) buffer NearestBlock { uint64_t nearest[]; };
uint pixelIndex() { return uint(gl_FragCoord.y) * uint(frame.viewport.x) + uint(gl_FragCoord.x); }
#endif

void main() {
  vec3 back_box = in_box;
  vec3 back_world = in_world;
  if (kFrontFaces) {
    // The rasteriser gave the entry point (the nearest-hit pass: front faces' depth is a bound
    // that early depth tests can reject on); the exit is found from it.
    vec3 d = in_box - in_eye_box;
    float t_exit = max(boxExitT(in_eye_box, d), 1.0);
    back_box = in_eye_box + t_exit * d;
    back_world = frame.eye_world.xyz + t_exit * (in_world - frame.eye_world.xyz);
  }
  ImpostorRay ray = impostorRay(in_eye_box, back_box, back_world);
  // Marched within the volume's sphere only, as the compute passes march their rays
  // (impostorRayInSphere), so that every pass samples a ray alike; a ray that misses it leaves here.
  if (!confineToVolumeSphere(ray, volumeSphereSpan(ray.eye_box, ray.back_box - ray.eye_box))) discard;
  // On lavapipe this test saves marches but hardly any time: a fragment costs about as much
  // whether it marches or leaves here (bench_overdraw: 2.6 instead of 29 marches per pixel, the
  // same frame time). What saves time is the early depth test, which rejects a fragment before
  // the shader runs; hence the nearest-hit pass's batches. On a GPU the test saves the march.
  bool live = true;
#if BC_WRITE_DEPTH == 2
  live = liveBeforeNearest(ray, uintBitsToFloat(uint(nearest[pixelIndex()] >> 32)));
#endif
  if (kOcclusionTest) {
    // Reversed-Z: larger is nearer. Something drawn earlier is nearer than the box's nearest
    // point on this ray, so nothing in the box can show here.
    float entry_t = impostorEntryT(ray.eye_box, ray.back_box, ray.t_near);
    live = live && entry_t < 1.0 && texelFetch(occluder_depth, ivec2(gl_FragCoord.xy), 0).r <= depthAt(ray, entry_t);
  }
  if (!live) discard;
  ImpostorHit hit = castImpostor(ray, in_scale, in_pose, gl_FragCoord.xy);
  if (!hit.hit) discard;

#if BC_WRITE_DEPTH == 1
  gl_FragDepth = depthAt(ray, hit.surface_t);
#endif
  vec3 color = shadeImpostor(ray, hit, in_rotation, in_scale, in_object);
#if BC_WRITE_DEPTH == 2
  // Depth bits above colour: the largest value is the nearest hit, and its colour comes with it
  // (a NaN depth never wins). Opaque alpha keeps the colour word non-zero, which marks the pixel
  // as an impostor's.
  atomicMax(nearest[pixelIndex()], nearestHitWord(depthAt(ray, hit.surface_t), packUnorm4x8(vec4(color, 1.0))));
#else
  out_color = vec4(color, 1.0);
#endif
}
