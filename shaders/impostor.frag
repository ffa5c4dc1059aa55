#version 460
// The impostor ray-cast: entry by slab test, linear + binary search through the baked layers
// (shared/raycast.h for planar packs, shared/cube_raycast.h for cube maps), true depth out,
// Blinn-Phong with the baked normal and albedo. Representation and animation are specialization
// constants: a pipeline is built per combination a scene draws, and pays for nothing else.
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
#if BC_WRITE_DEPTH == 2
#extension GL_EXT_shader_explicit_arithmetic_types_int64 : require
#extension GL_EXT_shader_atomic_int64 : require
#include "nearest_word.h"
#endif

layout(constant_id = BC_SPEC_LINEAR_STEPS) const int kLinearSteps = 10;
layout(constant_id = BC_SPEC_REFINE_STEPS) const int kRefineSteps = 8;
layout(constant_id = BC_SPEC_OCCLUSION_TEST) const bool kOcclusionTest = false;
layout(constant_id = BC_SPEC_COUNT_FRAGMENTS) const bool kCountFragments = false;
layout(constant_id = BC_SPEC_CUBE) const bool kCube = false;
layout(constant_id = BC_SPEC_ANIMATED) const bool kAnimated = false;
layout(constant_id = BC_SPEC_FRONT_FACES) const bool kFrontFaces = false;
layout(constant_id = BC_SPEC_SEARCH) const int kSearch = kSearchLinearBinary;  // SearchMethod
layout(constant_id = BC_SPEC_EIGHT_LAYERS) const bool kEightLayers = false;
// An open mesh's pack with caps: the search passes through them (raycast.h, "Caps").
layout(constant_id = BC_SPEC_CAPS) const bool kCaps = false;

layout(std140, set = 0, binding = BC_BINDING_FRAME) uniform FrameBlock { FrameUniforms frame; };
layout(set = 0, binding = BC_BINDING_OCCLUDER_DEPTH) uniform sampler2D occluder_depth;
layout(std430, set = 0, binding = BC_BINDING_COUNTERS) buffer CounterBlock { uint shaded_fragments; };
layout(set = 1, binding = BC_BINDING_DEPTH_LAYERS) uniform sampler2D depth_layers;
layout(set = 1, binding = BC_BINDING_NORMALS) uniform sampler2DArray layer_normals;
layout(set = 1, binding = BC_BINDING_CUBE_LAYERS) uniform sampler2DArray cube_layers;
layout(set = 1, binding = BC_BINDING_ALBEDO) uniform sampler2DArray layer_albedo;
layout(set = 1, binding = BC_BINDING_DEPTH_LAYERS_HIGH) uniform sampler2D depth_layers_high;
layout(set = 1, binding = BC_BINDING_CUBE_LAYERS_HIGH) uniform sampler2DArray cube_layers_high;
layout(set = 1, binding = BC_BINDING_CAP_LAYERS) uniform sampler2D cap_layers;
layout(set = 1, binding = BC_BINDING_CAP_LAYERS_HIGH) uniform sampler2D cap_layers_high;
layout(set = 1, binding = BC_BINDING_CUBE_CAPS) uniform sampler2DArray cube_caps;
layout(set = 1, binding = BC_BINDING_CUBE_CAPS_HIGH) uniform sampler2DArray cube_caps_high;
layout(push_constant) uniform PackBlock { PackConstants pack; };

layout(location = 0) in vec3 in_box;
layout(location = 1) in vec3 in_world;
layout(location = 2) flat in vec3 in_eye_box;
layout(location = 3) flat in vec4 in_rotation;
layout(location = 4) flat in vec3 in_scale;
layout(location = 5) flat in float in_phase;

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

// The eye -> back-face segment the march runs along, in box and world coordinates. The rasteriser
// gives the back-face point, or, with front faces (the nearest-hit pass: their depth is a bound
// that early depth tests can reject on), the entry point, from which the exit is found.
vec3 g_back_box;
vec3 g_back_world;
int g_linear_steps = kLinearSteps;  // fewer where the nearest-hit pass cuts the segment

// Reversed-Z depth of a point at fraction t of the eye -> back-face segment.
float depthAt(float t) {
  vec4 clip = frame.view_proj * vec4(mix(frame.eye_world.xyz, g_back_world, t), 1.0);
  return clip.z / clip.w;
}

void main() {
  g_back_box = in_box;
  g_back_world = in_world;
  if (kFrontFaces) {
    vec3 d = in_box - in_eye_box;
    float t_exit = max(boxExitT(in_eye_box, d), 1.0);
    g_back_box = in_eye_box + t_exit * d;
    g_back_world = frame.eye_world.xyz + t_exit * (in_world - frame.eye_world.xyz);
  }
  // The near plane as a fraction of the eye -> back-face segment (view depth is linear in t).
  float back_depth = -(frame.view * vec4(g_back_world, 1.0)).z;
  float t_near = frame.viewport.z / max(back_depth, 1e-30);
  // On lavapipe this test saves marches but hardly any time: a fragment costs about as much
  // whether it marches or leaves here (bench_overdraw: 2.6 instead of 29 marches per pixel, the
  // same frame time). What saves time is the early depth test, which rejects a fragment before
  // the shader runs; hence the nearest-hit pass's batches. On a GPU the test saves the march.
  bool live = true;
#if BC_WRITE_DEPTH == 2
  {
    // Reversed-Z: larger is nearer. The nearest hit so far (a mesh seeded it, or an impostor drawn
    // before this one) is nearer than the box's nearest point on this ray: nothing here can show.
    // A stale read only lets more fragments through, never hides one: the value only grows.
    float entry_t = impostorEntryT(in_eye_box, g_back_box, t_near);
    float nearest_depth = uintBitsToFloat(uint(nearest[pixelIndex()] >> 32));
    live = entry_t < 1.0 && nearest_depth <= depthAt(entry_t);
    // A hit behind the nearest so far cannot show, so the linear search may stop at the first of
    // its samples past that depth: the segment is cut there and the step count with it, which
    // keeps every sample where the whole segment would have put it (view depth is linear in t,
    // so the nearest hit is at t_near / depth). Adaptive counts depend on the segment's length
    // and the skip walks its own way: those march the whole segment.
    bool fixed_count = kSearch == kSearchLinearBinary || kSearch == kSearchLinearSecant;
    float t_limit = nearest_depth > 0.0 ? t_near / nearest_depth : 2.0;
    if (fixed_count && live && t_limit < 1.0) {
      float s_limit = (t_limit - entry_t) / (1.0 - entry_t);
      int k = clamp(int(ceil(s_limit * float(kLinearSteps))), 1, kLinearSteps);
      if (k < kLinearSteps) {
        float t_cut = entry_t + (1.0 - entry_t) * float(k) / float(kLinearSteps);
        g_back_box = mix(in_eye_box, g_back_box, t_cut);
        g_back_world = mix(frame.eye_world.xyz, g_back_world, t_cut);
        t_near /= t_cut;
        g_linear_steps = k;
      }
    }
  }
#endif
  if (kOcclusionTest) {
    // Reversed-Z: larger is nearer. Something drawn earlier is nearer than the box's nearest
    // point on this ray, so nothing in the box can show here.
    float entry_t = impostorEntryT(in_eye_box, g_back_box, t_near);
    live = live && entry_t < 1.0 &&
           texelFetch(occluder_depth, ivec2(gl_FragCoord.xy), 0).r <= depthAt(entry_t);
  }

  bool hit = false;
  float hit_t = 1.0;
  vec3 texel = vec3(0.0);  // uv and array layer of the hit's normal and albedo
  if (live) {
    if (kCountFragments) atomicAdd(shaded_fragments, 1u);
    vec4 tile = vec4(1.0, 1.0, 0.0, 0.0);
    if (kAnimated) {
      int seconds = wholeSecondsModulo(int(frame.time.z), int(frame.time.x), max(pack.layer_info.z, 1));
      int f = animationFrame(seconds, frame.time.y, in_phase, pack.layer_info.z,
                             int(pack.cube_centre.w));
      tile = animationTileTransform(f, int(pack.tiles.x), pack.tiles.y, pack.tiles.z);
    }
    // The box's world extent (per box axis) and the pixel's world size per unit distance: the
    // texel method's screen bound.
    vec3 box_world = pack.box_size.xyz * abs(in_scale);
    if (kCube) {
      CubeHit c_hit = castCubeImpostorSearchCaps(cube_layers, cube_caps, kCaps, tile, pack.cube_centre.xyz,
                                                 pack.cube_scale.xyz, in_eye_box, g_back_box, t_near,
                                                 kSearch, g_linear_steps, kRefineSteps, frame.viewport.w,
                                                 box_world);
      if (kEightLayers) {
        // Layers 4..7, as for planar packs below: the nearer hit of two marches over the same samples.
        CubeHit high = castCubeImpostorSearchCaps(cube_layers_high, cube_caps_high, kCaps, tile,
                                                  pack.cube_centre.xyz, pack.cube_scale.xyz, in_eye_box,
                                                  g_back_box, t_near, kSearch, g_linear_steps, kRefineSteps,
                                                  frame.viewport.w, box_world);
        if (high.hit && (!c_hit.hit || high.t < c_hit.t)) {
          c_hit = high;
          c_hit.layer += 4;
        }
      }
      hit = c_hit.hit;
      hit_t = c_hit.t;
      CubeCoord c = cubeFaceUv((c_hit.point - pack.cube_centre.xyz) * pack.cube_scale.xyz);
      texel = vec3(tile.zw + c.uv * tile.xy, float(c.face * pack.layer_info.y + c_hit.layer));
    } else {
      // depth_layers twice: its mip levels 1.. are the skip pyramid (raycast.h).
      PlanarHit p_hit = castPlanarImpostorSearchCaps(depth_layers, depth_layers, cap_layers, kCaps, tile,
                                                     in_eye_box, g_back_box, t_near, pack.layer_info.x,
                                                     kSearch, g_linear_steps, kRefineSteps,
                                                     frame.viewport.w, box_world);
      if (kEightLayers) {
        // Layers 4..7 marched the same way: inside is the union of every pair, and both marches
        // sample the same points, so the nearer hit is the first inside sample of the union.
        PlanarHit high = castPlanarImpostorSearchCaps(depth_layers_high, depth_layers_high, cap_layers_high,
                                                      kCaps, tile, in_eye_box, g_back_box, t_near,
                                                      pack.layer_info.x, kSearch, g_linear_steps,
                                                      kRefineSteps, frame.viewport.w, box_world);
        if (high.hit && (!p_hit.hit || high.t < p_hit.t)) {
          p_hit = high;
          p_hit.layer += 4;
        }
      }
      hit = p_hit.hit;
      hit_t = p_hit.t;
      texel = vec3(tile.zw + p_hit.point.xy * tile.xy, float(p_hit.layer));
    }
  }
  if (!hit || !live) discard;

  vec3 world_hit = mix(frame.eye_world.xyz, g_back_world, hit_t);
#if BC_WRITE_DEPTH == 1
  gl_FragDepth = depthAt(hit_t);
#endif

  vec3 n_model = textureLod(layer_normals, texel, 0.0).xyz * 2.0 - 1.0;
  vec3 albedo = textureLod(layer_albedo, texel, 0.0).rgb * pack.albedo.rgb;
  vec3 n_world = normalToWorld(n_model, in_rotation, in_scale);
  vec3 to_eye = normalize(frame.eye_world.xyz - world_hit);
  vec3 color = shadeBlinnPhong(n_world, to_eye, frame.light_dir.xyz, albedo,
                               frame.light_color.rgb, frame.light_color.w);
#if BC_WRITE_DEPTH == 2
  // Depth bits above colour: the largest value is the nearest hit, and its colour comes with it
  // (a NaN depth never wins). Opaque alpha keeps the colour word non-zero, which marks the pixel
  // as an impostor's.
  atomicMax(nearest[pixelIndex()], nearestHitWord(depthAt(hit_t), packUnorm4x8(vec4(color, 1.0))));
#else
  out_color = vec4(color, 1.0);
#endif
}
