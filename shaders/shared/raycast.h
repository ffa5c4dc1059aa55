// The impostor ray-cast, shared by the fragment shader and the CPU reference.
//
// Box entry is a slab test (Kay & Kajiya) that skips axes the ray is parallel to; the march is the
// linear-then-binary search of Policarpo & Oliveira's relief mapping, as used by Risser's True
// Impostors, over the planar layer pairs described in core/planar_layers.h.
#ifndef BOXCAST_RAYCAST_H
#define BOXCAST_RAYCAST_H

#include "glsl_cpp.h"

#ifdef __cplusplus
#include "cpu_layer_pyramid.h"
#include "cpu_layer_texture.h"
#define LAYER_TEXTURE const LayerTexture&
#define LAYER_PYRAMID const LayerPyramid&
namespace boxcast::shader {
inline int layerTextureWidth(const LayerTexture& tex) { return tex.width; }
}  // namespace boxcast::shader
#else
#define LAYER_TEXTURE sampler2D
#define sampleLayers(tex, uv) textureLod(tex, uv, 0.0)
#define layerTextureWidth(tex) textureSize(tex, 0).x
// The skip pyramid is mip levels 1.. of the depth image itself (cpu_layer_pyramid.h): the shader
// passes the same sampler twice and reads the bounds with texelFetch, which ignores the sampler's
// maxLod = 0 (that clamp keeps every filtered sample on level 0).
#define LAYER_PYRAMID sampler2D
#define pyramidLevels(tex) textureQueryLevels(tex)
#define pyramidSize(tex, level) textureSize(tex, level)
#define fetchPyramid(tex, c, level) texelFetch(tex, c, level)
#endif

BC_BEGIN

// Below this a direction component counts as parallel to its slabs. The ray then cannot leave
// through them inside the segment we march, so they do not bound it.
BC_CONST float kParallelEpsilon = 1e-20f;

// For the ray o + t*d, the t at which it enters the unit box [0,1]^3, never below 0 (an origin
// inside the box enters at once). Exact zeros and tiny components in d are skipped, not divided by.
BC_INLINE float boxEntryT(vec3 o, vec3 d) {
  float t_near = 0.0f;
  for (int i = 0; i < 3; ++i) {
    if (abs(d[i]) > kParallelEpsilon) {
      float t0 = (0.0f - o[i]) / d[i];
      float t1 = (1.0f - o[i]) / d[i];
      t_near = max(t_near, min(t0, t1));
    }
  }
  return t_near;
}

// The t at which o + t*d leaves the unit box (for rays that do not end on a back face).
BC_INLINE float boxExitT(vec3 o, vec3 d) {
  float t_far = 3.0e38f;
  for (int i = 0; i < 3; ++i) {
    if (abs(d[i]) > kParallelEpsilon) {
      float t0 = (0.0f - o[i]) / d[i];
      float t1 = (1.0f - o[i]) / d[i];
      t_far = min(t_far, max(t0, t1));
    }
  }
  return t_far;
}

// Box coordinates to layer space: xy = texture uv, z = depth along the bake axis.
BC_INLINE vec3 toLayerSpace(vec3 q, int axis) {
  if (axis == 0) return vec3(q.y, q.z, q.x);
  if (axis == 1) return vec3(q.z, q.x, q.y);
  return q;
}

// Layer space back to box coordinates.
BC_INLINE vec3 fromLayerSpace(vec3 s, int axis) {
  if (axis == 0) return vec3(s.z, s.x, s.y);
  if (axis == 1) return vec3(s.y, s.z, s.x);
  return s;
}

// Inside the volume: between the entry and exit of layer pair 0 (R,G) or pair 1 (B,A).
// Inverted (empty) pairs never contain d.
BC_INLINE bool insideLayerPairs(vec4 layers, float d) {
  return (d >= layers.x && d <= layers.y) || (d >= layers.z && d <= layers.w);
}

// The layer whose surface a hit at depth d lies on: the nearer face of the pair containing d.
BC_INLINE int hitLayer(vec4 layers, float d) {
  if (d >= layers.z && d <= layers.w) return (d - layers.z <= layers.w - d) ? 2 : 3;
  return (d - layers.x <= layers.y - d) ? 0 : 1;
}

struct PlanarHit {
  bool hit;
  float t;      // fraction of the segment a -> b at the hit
  vec3 point;   // layer-space hit point
  int layer;    // layer whose normal shades the hit
};

// Marches the layer-space segment a -> b (entry to exit): linear_steps + 1 samples from a to b,
// then refine_steps bisections between the last outside and the first inside sample. The hit
// returned is always a sample found inside, so depth written is never in empty space.
// `tile` maps the layer uv into an animation atlas (atlas_uv = tile.zw + uv * tile.xy, see
// animation.h); vec4(1, 1, 0, 0) for a still pack. result.point keeps the in-tile uv.
BC_INLINE PlanarHit marchPlanarLayersTiled(LAYER_TEXTURE depth_layers, vec4 tile, vec3 a, vec3 b,
                                           int linear_steps, int refine_steps) {
  PlanarHit result;
  result.hit = false;
  result.t = 1.0f;
  result.point = b;
  result.layer = 0;
  vec2 scale = vec2(tile.x, tile.y);
  vec2 offset = vec2(tile.z, tile.w);
  float t_out = 0.0f;
  float t_in = -1.0f;
  vec4 layers_in = vec4(0.0f);
  for (int i = 0; i <= linear_steps; ++i) {
    float t = float(i) / float(linear_steps);
    vec3 p = mix(a, b, t);
    vec4 layers = sampleLayers(depth_layers, offset + vec2(p.x, p.y) * scale);
    if (insideLayerPairs(layers, p.z)) {
      t_in = t;
      layers_in = layers;
      break;
    }
    t_out = t;
  }
  if (t_in < 0.0f) return result;
  if (t_in > 0.0f) {
    for (int k = 0; k < refine_steps; ++k) {
      float t_mid = 0.5f * (t_out + t_in);
      vec3 p = mix(a, b, t_mid);
      vec4 layers = sampleLayers(depth_layers, offset + vec2(p.x, p.y) * scale);
      if (insideLayerPairs(layers, p.z)) {
        t_in = t_mid;
        layers_in = layers;
      } else {
        t_out = t_mid;
      }
    }
  }
  result.hit = true;
  result.t = t_in;
  result.point = mix(a, b, t_in);
  result.layer = hitLayer(layers_in, result.point.z);
  return result;
}

BC_INLINE PlanarHit marchPlanarLayers(LAYER_TEXTURE depth_layers, vec3 a, vec3 b, int linear_steps,
                                      int refine_steps) {
  return marchPlanarLayersTiled(depth_layers, vec4(1.0f, 1.0f, 0.0f, 0.0f), a, b, linear_steps,
                                refine_steps);
}

// Where marching starts on the eye -> back-face segment (t in [0,1]): the box entry, or the near
// plane (t_near) when that is later.
BC_INLINE float impostorEntryT(vec3 eye_box, vec3 back_box, float t_near) {
  return max(boxEntryT(eye_box, back_box - eye_box), t_near);
}

// The whole impostor ray-cast of one fragment, in box coordinates: the ray runs from the eye to
// the back-face point the rasteriser gave us (t = 0 at the eye, t = 1 on the back face). Marching
// starts where the ray enters the box, or at t_near (the near plane) if that is later, so a
// camera inside a box or a near plane cutting through one still sees what lies in front of it.
// On a hit, result.t is returned on the eye -> back-face parameter.
BC_INLINE PlanarHit castPlanarImpostorTiled(LAYER_TEXTURE depth_layers, vec4 tile, vec3 eye_box,
                                            vec3 back_box, float t_near, int axis,
                                            int linear_steps, int refine_steps) {
  vec3 d = back_box - eye_box;
  float t0 = impostorEntryT(eye_box, back_box, t_near);
  PlanarHit result;
  result.hit = false;
  result.t = 1.0f;
  result.point = vec3(0.0f);
  result.layer = 0;
  if (t0 >= 1.0f) return result;
  vec3 a = toLayerSpace(eye_box + t0 * d, axis);
  vec3 b = toLayerSpace(back_box, axis);
  result = marchPlanarLayersTiled(depth_layers, tile, a, b, linear_steps, refine_steps);
  result.t = t0 + (1.0f - t0) * result.t;
  return result;
}

BC_INLINE PlanarHit castPlanarImpostor(LAYER_TEXTURE depth_layers, vec3 eye_box, vec3 back_box,
                                       float t_near, int axis, int linear_steps,
                                       int refine_steps) {
  return castPlanarImpostorTiled(depth_layers, vec4(1.0f, 1.0f, 0.0f, 0.0f), eye_box, back_box,
                                 t_near, axis, linear_steps, refine_steps);
}

// ---- Search methods (issue 6) -----------------------------------------------------------------
//
// The values of SearchMethod (runtime/pipelines.h), passed as the specialization constant
// BC_SPEC_SEARCH; a pipeline holds exactly one.
BC_CONST int kSearchLinearBinary = 0;    // N linear samples, M bisections (marchPlanarLayersTiled)
BC_CONST int kSearchLinearSecant = 1;    // N linear samples, M false-position (secant) steps
BC_CONST int kSearchAdaptiveBinary = 2;  // N from the ray's length in texels, M bisections
BC_CONST int kSearchAdaptiveSecant = 3;  // N from the ray's length in texels, M secant steps
BC_CONST int kSearchMinMaxSkip = 4;      // min/max pyramid skip, exact cell solve; 4N walk steps
BC_CONST int kSearchTexelSecant = 5;     // samples a texel (or a pixel, if coarser) apart, M ITP steps
BC_CONST int kSearchMethodCount = 6;

// The default search (runtime/search_method.h names it for the runtime; the bake report casts with
// it): texel+secant, 10 samples per 10 resolved cells, 4 ITP steps.
BC_CONST int kDefaultSearchMethod = kSearchTexelSecant;
BC_CONST int kDefaultSearchLinearSteps = 10;
BC_CONST int kDefaultSearchRefineSteps = 4;

// The texel method's linear_steps are samples per kTexelStepUnit resolved cells: the default 10
// samples once per cell, 20 twice, 5 every other cell.
BC_CONST float kTexelStepUnit = 10.0f;
// Its sample count is capped here (a diagonal ray through a 1024-texel bake at the default).
BC_CONST int kTexelMaxSamples = 2048;

// The skip's walk budget per linear step: linear_steps = 10 (the shared default) gives 40 steps,
// which 99 % of rays need at most (tests/unit/test_search_property.cpp measures the tail).
BC_CONST int kSkipStepsPerLinearStep = 4;
// A skip that runs out of its step budget hands the rest of the ray to an adaptive secant march of
// kSkipFallbackSteps (adaptive: more on rays longer than a box side; see marchPlanarSkip).
BC_CONST int kSkipFallbackSteps = 16;
// Depth slack (box units) added to every bound: covers float rounding in the filtering, which is a
// convex combination of the texels but computed in float. Half a texel's worth of a 1-in-4096 depth
// step, far below any error the benches can see.
BC_CONST float kSkipSlack = 1e-5f;

BC_INLINE bool searchFollowsTexels(int method) { return method == kSearchTexelSecant; }
BC_INLINE bool searchIsAdaptive(int method) {
  return method == kSearchAdaptiveBinary || method == kSearchAdaptiveSecant;
}
BC_INLINE bool searchUsesSecant(int method) {
  return method == kSearchLinearSecant || method == kSearchAdaptiveSecant || method == kSearchMinMaxSkip ||
         method == kSearchTexelSecant;
}

// How far depth d lies inside the layer pairs (box depth units): >= 0 exactly where
// insideLayerPairs holds (for finite floats a - b >= 0 iff a >= b), negative outside, and
// continuous in d and in the sampled layers. It is the function the secant steps find a root of.
BC_INLINE float insideMargin(vec4 layers, float d) {
  return max(min(d - layers.x, layers.y - d), min(d - layers.z, layers.w - d));
}

// The adaptive step count: linear_steps for a ray up to one box side long (texels_across texels),
// and beyond that the same spacing in texels, texels_across / linear_steps, for the rest of it: a
// diagonal ray through the whole box gets up to 1.73x the steps (capped at 2x). The fixed count
// spreads the same steps over a 1.73x longer ray there, so its long rays step coarsest. Short rays
// keep the fixed count: spending fewer steps on them (one spacing for every ray) was tried and
// lost silhouettes, which are exactly where rays are short (IoU 0.95 for the cube, from 0.99).
BC_INLINE int adaptiveStepCount(float length_texels, float texels_across, int linear_steps) {
  float n = ceil(float(linear_steps) * length_texels / max(texels_across, 1.0f));
  return int(clamp(n, float(linear_steps), float(2 * linear_steps)));
}

// ---- The texel method: nothing a texel of the bake and a pixel of the screen wide is stepped over.
//
// A fixed count of samples spread over the box (Risser's 10) steps over every part thinner than a
// step, and on real meshes legs, ears and horns are (on an elongated box a step is twice a leg).
// The texel method spaces its samples by the finer of what can still be told apart: a texel of the
// bake (in every layer-space axis, the depth axis counted at the same density) or, when coarser, a
// pixel of the screen where the ray enters the box. The count then follows the ray's length in those
// cells, so a 4-pixel asteroid takes a few samples and a hero object as many as its texels
// (Risser's "per-pixel level of detail"); the bracket it leaves is one cell wide, which few ITP steps
// close.

// The world size of one pixel where the ray enters the box: pixel_angle is the image plane's world
// units per pixel at unit distance (2 tan(fov_y / 2) / height; 0 turns the pixel bound off), box_world
// the box's world extent per box axis. The entry is the nearest point the march samples, so the
// finest footprint it meets.
BC_INLINE float pixelFootprint(float pixel_angle, vec3 eye_box, vec3 entry_box, vec3 box_world) {
  return pixel_angle * length((entry_box - eye_box) * box_world);
}

// Samples for a segment of extent `span` (|b - a| per axis) with cells of size `cell` per axis:
// linear_steps per kTexelStepUnit cells along the axis the segment crosses the most cells of.
BC_INLINE int texelStepCount(vec3 span, vec3 cell, int linear_steps) {
  vec3 cells = span / cell;
  float n = ceil(max(max(cells.x, cells.y), cells.z) * float(linear_steps) / kTexelStepUnit);
  return int(clamp(n, 1.0f, float(kTexelMaxSamples)));
}

// The part of a pixel that counts as the screen's resolved cell. A whole pixel is too coarse: a part
// one pixel wide is crossed by chords about that long and shorter, which samples a pixel apart (up
// to 1.7 pixels along a diagonal, the cell being measured per axis) step over. In a crowd of
// 30-pixel objects a whole pixel took the worst view's IoU to 0.93 and half a pixel to 0.963; a
// quarter gives what texel spacing alone gives (tests/gpu/test_real_meshes.cpp).
BC_CONST float kPixelCellFraction = 0.25f;

// The resolved cell of a planar pack in layer space: a texel (1 / texels_across) or the pixel's
// resolved part (kPixelCellFraction of the footprint, world) over the box's world extent along each
// layer-space axis, whichever is larger.
BC_INLINE vec3 planarResolvedCell(float texels_across, float footprint, vec3 box_world_layer) {
  return max(vec3(1.0f / texels_across), vec3(kPixelCellFraction * footprint) / box_world_layer);
}

// The planar layers at layer-space point p through the animation tile transform.
BC_INLINE vec4 planarLayersAt(LAYER_TEXTURE depth_layers, vec4 tile, vec3 p) {
  return sampleLayers(depth_layers, vec2(tile.z, tile.w) + vec2(p.x, p.y) * vec2(tile.x, tile.y));
}

// The next point of a bracket [t_out (margin g_out < 0), t_in (g_in >= 0)]: the midpoint for
// bisection, or with `secant` the ITP step (interpolate, truncate, project; Oliveira & Takahashi,
// "An Enhancement of the Bisection Method Average Performance Preserving Minmax Optimality", ACM
// TOMS 2021): the false-position root, nudged towards the midpoint by delta = 0.1 len^2 / len0 and
// kept within `radius` of the midpoint. With radius = len0 2^-j - len / 2 at step j the bracket
// after j steps is at most 2 len0 2^-j (one bisection behind the worst case), while smooth margins
// converge superlinearly. Plain false position (also Illinois) stalls on the margin's kinks at a
// silhouette, where the outside end reads a deep inverted pair and the inside end a flat one: it
// left 1 % of the cube's rays over a texel from the surface after 8 steps; ITP stays within 0.1.
BC_INLINE float bracketStep(float t_out, float g_out, float t_in, float g_in, bool secant, float radius,
                            float len0) {
  float half_t = 0.5f * (t_out + t_in);
  if (!secant) return half_t;
  float len = t_in - t_out;
  float r = radius - 0.5f * len;
  float delta = 0.1f * len * len / max(len0, 1e-30f);
  float t_f = (t_in * g_out - t_out * g_in) / min(g_out - g_in, -1e-30f);
  float sigma = half_t >= t_f ? 1.0f : -1.0f;
  float t_t = delta <= abs(half_t - t_f) ? t_f + sigma * delta : half_t;
  return abs(t_t - half_t) <= r ? t_t : half_t - sigma * r;
}

// Shrinks the bracket [t_out, t_in] on a -> b by `steps` bisections or, with `secant`, ITP steps.
// Returns the last inside t; layers_in is the sample there (the hit is always a sample found
// inside, as in marchPlanarLayersTiled).
BC_INLINE float refinePlanar(LAYER_TEXTURE depth_layers, vec4 tile, vec3 a, vec3 b, float t_out,
                             float g_out, float t_in, float g_in, int steps, bool secant,
                             BC_INOUT(vec4) layers_in) {
  float len0 = t_in - t_out;
  float radius = len0;
  for (int k = 0; k < steps; ++k) {
    float t_mid = bracketStep(t_out, g_out, t_in, g_in, secant, radius, len0);
    radius *= 0.5f;
    vec3 p = mix(a, b, t_mid);
    vec4 layers = planarLayersAt(depth_layers, tile, p);
    float g = insideMargin(layers, p.z);
    if (g >= 0.0f) {
      t_in = t_mid;
      g_in = g;
      layers_in = layers;
    } else {
      t_out = t_mid;
      g_out = g;
    }
  }
  return t_in;
}

#ifdef __cplusplus
// CPU only (the bake report's march; the GPU marches every sample): after sample i of n on a -> b,
// found outside, skips the samples after it that are sure to be outside too, and returns the last
// one skipped (i when none), with t_out and g_out set to what the march computes there (one fetch).
// Sure means: in a cell closer than LayerTexture::empty_distance (all empty), or still in sample i's
// block of cells, or cell, with the depth still outside each layer pair's bounds there
// (LayerTexture::block_bounds, depth_bounds). So the search takes the same steps to the same hit,
// bit for bit, with fewer fetches (docs/results/real_meshes.md, point 6, counts them).
inline int skipEmptyPlanarSamples(const LayerTexture& tex, vec4 tile, vec3 a, vec3 b, int i, int n, float& t_out,
                                  float& g_out) {
  if (!tex.empty_distance || !tex.depth_bounds || i >= n) return i;
  const vec3 p = mix(a, b, float(i) / float(n));
  const vec2 texel = (vec2(tile.z, tile.w) + vec2(p.x, p.y) * vec2(tile.x, tile.y)) *
                         vec2(float(tex.width), float(tex.height)) - 0.5f;
  const int ci = int(std::floor(texel.x)), cj = int(std::floor(texel.y));
  if (ci < -1 || ci >= tex.width || cj < -1 || cj >= tex.height) return i;
  const size_t cell = size_t(cj + 1) * size_t(tex.width + 1) + size_t(ci + 1);
  // Per sample: texels moved along each axis, depth moved. Positions come from mix, which rounds;
  // every bound below keeps a margin far above that rounding (1e-7 of the box).
  const vec2 step = vec2(b.x - a.x, b.y - a.y) * vec2(tile.x, tile.y) * vec2(float(tex.width), float(tex.height)) /
                    float(n);
  const float dz = (b.z - a.z) / float(n);
  constexpr float kTexelMargin = 1e-2f, kDepthMargin = 1e-5f;
  float steps = float(n - i);  // how many more samples are sure to be outside
  if (tex.empty_distance[cell] >= 2) {
    // Samples m steps on lie within m * step texels per axis, so in a cell within ceil of that.
    const float largest = max(abs(step.x), abs(step.y));
    if (largest > 0.0f) steps = min(steps, (float(tex.empty_distance[cell]) - 1.0f - kTexelMargin) / largest);
  } else {
    // The steps for which the depth stays outside both pairs' bounds and the samples stay in the
    // square of cells [x0, x0 + side) x [y0, y0 + side); 0 when sample i is not sure to be outside.
    const auto within = [&](const vec4& bounds, int x0, int y0, int side) {
      float s = float(n - i);
      for (int pair = 0; pair < 2; ++pair) {
        const float lo = bounds[2 * pair] - kDepthMargin, hi = bounds[2 * pair + 1] + kDepthMargin;
        if (p.z < lo) {
          if (dz > 0.0f) s = min(s, (lo - p.z) / dz);
        } else if (p.z > hi) {
          if (dz < 0.0f) s = min(s, (p.z - hi) / -dz);
        } else {
          return 0.0f;
        }
      }
      for (int axis = 0; axis < 2; ++axis) {
        const float x = texel[axis], lo = float(axis == 0 ? x0 : y0);
        if (step[axis] > 0.0f) s = min(s, (lo + float(side) - kTexelMargin - x) / step[axis]);
        if (step[axis] < 0.0f) s = min(s, (x - lo - kTexelMargin) / -step[axis]);
      }
      return s;
    };
    // A block of cells first (it may hold the ray for several samples), else the cell itself.
    const int side = LayerTexture::kBoundsBlock, bi = (ci + 1) / side, bj = (cj + 1) / side;
    float s = tex.block_bounds ? within(tex.block_bounds[size_t(bj) * size_t(tex.blocksAcross()) + size_t(bi)],
                                        bi * side - 1, bj * side - 1, side)
                               : 0.0f;
    if (s < 2.0f) s = within(tex.depth_bounds[cell], ci, cj, 1);
    steps = min(steps, s);
  }
  const int m = steps >= 1.0f ? int(steps) : 0;
  if (m <= 0) return i;
  i += m;
  t_out = float(i) / float(n);
  const vec3 q = mix(a, b, t_out);
  g_out = insideMargin(planarLayersAt(tex, tile, q), q.z);
  return i;
}
#endif

// One texel of a layer texture, unfiltered (c within the image).
#ifdef __cplusplus
inline vec4 fetchLayers(const LayerTexture& tex, ivec2 c) { return tex.fetch(c.x, c.y); }
#else
#define fetchLayers(tex, c) texelFetch(tex, c, 0)
#endif

// ---- Caps (open meshes) ------------------------------------------------------------------------
//
// An open mesh's volume (inside by the generalized winding number, baker/ray_scene.h) closes each
// hole with a cap: a layer boundary that lies on no mesh surface. Through a hole the mesh shows
// what lies behind it (the inner side of the far wall, or the background where a second hole lines
// up), so a search with caps passes through them: where the ray enters the volume, the boundary is
// the hit if it is a surface; if it is a cap, the ray goes on inside, and where it leaves the volume
// the boundary is the hit if that is a surface (seen from inside, as the mesh's raster shows a far
// wall through a hole), or the ray goes on outside if that is a cap too. The flags are a texture
// laid out like the depth layers (channel c = layer c: 1 a cap, 0 a surface), filtered like them
// and read only at the boundaries found. Without caps (`caps` false: every closed mesh) the
// searches are exactly the first-inside searches above.

// Whether the boundary of `layer` at layer-space point p is a cap: its filtered flag is at least
// half. Beside a texel whose pair is empty (inverted: the mirror dilateEmptyPairs writes) the
// boundary is a side of the interval, which filtering closes on a slant from the covered texel's
// entry to its exit, so near the entry or the exit it runs close to the covered texel's column,
// where the filtered flag is that of the entry or exit itself. A side stands for a surface of its
// own (flagSides gives the empty texel the side's flags), so there the flags of the empty texels
// among the four filtered decide.
BC_INLINE bool planarCapAt(LAYER_TEXTURE depth_layers, LAYER_TEXTURE cap_layers, vec4 tile, vec3 p, int layer) {
  int size = layerTextureWidth(depth_layers);  // square: the pack's images and atlases are
  vec2 x = (vec2(tile.z, tile.w) + vec2(p.x, p.y) * vec2(tile.x, tile.y)) * float(size) - 0.5f;
  ivec2 c0 = ivec2(floor(x));
  int entry = layer - layer % 2;
  float side = 0.0f;
  int sides = 0;
  for (int k = 0; k < 4; ++k) {
    ivec2 c = clamp(c0 + ivec2(k % 2, k / 2), ivec2(0), ivec2(size - 1));
    vec4 d = fetchLayers(depth_layers, c);
    if (d[entry] > d[entry + 1]) {
      vec4 f = fetchLayers(cap_layers, c);
      side += f[layer];
      ++sides;
    }
  }
  if (sides > 0) return side >= 0.5f * float(sides);
  vec4 flags = planarLayersAt(cap_layers, tile, p);
  return flags[layer] >= 0.5f;
}

// An interval thinner than this many depth cells is never passed through, whatever its flags: it
// stands for a surface (a surface shell is kSurfaceShellCells = 2 cells thick, baker/ray_scene.h,
// and a cap close to a surface shows where that surface is). Filtered across a steep slope, a thin
// interval's faces stray from the surface by more than its thickness, and a ray that met its cap
// face first went through without meeting the surface it stands for.
BC_CONST float kCapMinThicknessCells = 3.0f;

// Whether a cap on `layer` (sampled pairs `layers` at the boundary) may be passed: its pair is at
// least kCapMinThicknessCells deep, `cell` being a depth cell.
BC_INLINE bool capPassable(vec4 layers, int layer, float cell) {
  int entry = layer - layer % 2;
  return layers[entry + 1] - layers[entry] >= kCapMinThicknessCells * cell;
}

// The linear search's step count on a -> b for `method`: the fixed count, the adaptive count, or
// the texel method's count (footprint and box_world_layer its pixel bound).
BC_INLINE int planarSearchSteps(LAYER_TEXTURE depth_layers, vec4 tile, vec3 a, vec3 b, int method, int linear_steps,
                                float footprint, vec3 box_world_layer) {
  int n = linear_steps;
  // Texels across the box (one tile of an atlas); depth counts at the same density.
  float across = float(layerTextureWidth(depth_layers)) * tile.x;
  if (searchIsAdaptive(method)) n = adaptiveStepCount(length(b - a) * across, across, linear_steps);
  if (searchFollowsTexels(method))
    n = texelStepCount(abs(b - a), planarResolvedCell(across, footprint, box_world_layer), linear_steps);
  return n;
}

// The search of a pack without caps (every closed mesh): the first sample inside ends the linear
// search, and the refinement runs once after the loop. A GPU runs pixels in SIMD lanes that find
// their brackets at different steps; refined inside the loop (as the search through caps must, to
// go on past a cap), a group of lanes runs the refinement once for every step at which one of them
// stopped (docs/results/fill_reference.md measured 1.3-1.6x on one object, more on the ring).
BC_INLINE PlanarHit marchPlanarSearchClosed(LAYER_TEXTURE depth_layers, vec4 tile, vec3 a, vec3 b, int method,
                                            int linear_steps, int refine_steps, float footprint,
                                            vec3 box_world_layer) {
  PlanarHit result;
  result.hit = false;
  result.t = 1.0f;
  result.point = b;
  result.layer = 0;
  int n = planarSearchSteps(depth_layers, tile, a, b, method, linear_steps, footprint, box_world_layer);
  float t_out = 0.0f;
  float g_out = -1.0f;
  float t_in = -1.0f;
  float g_in = 0.0f;
  vec4 layers_in = vec4(0.0f);
  for (int i = 0; i <= n; ++i) {
    float t = float(i) / float(n);
    vec3 p = mix(a, b, t);
    vec4 layers = planarLayersAt(depth_layers, tile, p);
    float g = insideMargin(layers, p.z);
    if (g >= 0.0f) {
      t_in = t;
      g_in = g;
      layers_in = layers;
      break;
    }
    t_out = t;
    g_out = g;
#ifdef __cplusplus
    i = skipEmptyPlanarSamples(depth_layers, tile, a, b, i, n, t_out, g_out);
#endif
  }
  if (t_in < 0.0f) return result;
  if (t_in > 0.0f)
    t_in = refinePlanar(depth_layers, tile, a, b, t_out, g_out, t_in, g_in, refine_steps, searchUsesSecant(method),
                        layers_in);
  result.hit = true;
  result.t = t_in;
  result.point = mix(a, b, t_in);
  result.layer = hitLayer(layers_in, result.point.z);
  return result;
}

// The linear methods on a -> b: linear_steps + 1 samples (or the adaptive count), then the
// refinement between the last outside and the first inside sample. linear_binary gives exactly
// what marchPlanarLayersTiled gives (the same samples and decisions).
// `footprint` (world units) and box_world_layer (the box's world extent per layer-space axis) are
// the texel method's pixel bound; the other methods ignore them.
// With `caps`, a boundary found on a cap is passed through (above): the search goes on from there
// for the point where the ray leaves the volume, refined the same way between the last inside and
// the first outside sample, and so on. `from_inside`: a starts just past a cap, inside the volume.
BC_INLINE PlanarHit marchPlanarSearchCaps(LAYER_TEXTURE depth_layers, LAYER_TEXTURE cap_layers, bool caps,
                                          vec4 tile, vec3 a, vec3 b, int method, int linear_steps,
                                          int refine_steps, float footprint, vec3 box_world_layer,
                                          bool from_inside) {
  if (!caps && !from_inside)
    return marchPlanarSearchClosed(depth_layers, tile, a, b, method, linear_steps, refine_steps, footprint,
                                   box_world_layer);
  PlanarHit result;
  result.hit = false;
  result.t = 1.0f;
  result.point = b;
  result.layer = 0;
  int n = planarSearchSteps(depth_layers, tile, a, b, method, linear_steps, footprint, box_world_layer);
  // Texels across the box (one tile of an atlas): a depth cell for capPassable.
  float across = float(layerTextureWidth(depth_layers)) * tile.x;
  bool secant = searchUsesSecant(method);
  bool seek_inside = !from_inside;  // looking for where the ray enters the volume (else leaves it)
  // The previous sample: outside while seeking the volume, inside while leaving it.
  float t_prev = 0.0f;
  float g_prev = -1.0f;
  vec4 layers_prev = vec4(0.0f);
  for (int i = 0; i <= n; ++i) {
    float t = float(i) / float(n);
    vec3 p = mix(a, b, t);
    vec4 layers = planarLayersAt(depth_layers, tile, p);
    float g = insideMargin(layers, p.z);
    if ((g >= 0.0f) == seek_inside) {
      float t_in = t;
      vec4 layers_in = layers;
      if (seek_inside) {
        if (t_in > 0.0f)
          t_in = refinePlanar(depth_layers, tile, a, b, t_prev, g_prev, t, g, refine_steps, secant, layers_in);
      } else if (i > 0) {
        // Leaving: the bracket runs inside -> outside, so it is refined on the segment reversed.
        layers_in = layers_prev;
        t_in = 1.0f - refinePlanar(depth_layers, tile, b, a, 1.0f - t, g, 1.0f - t_prev, g_prev, refine_steps,
                                   secant, layers_in);
      }
      vec3 q = mix(a, b, t_in);
      int layer = hitLayer(layers_in, q.z);
      // (A segment that starts past a cap and already outside has left a volume too thin to sample.)
      bool passed = !seek_inside && i == 0;
      if (!passed && (!caps || !capPassable(layers_in, layer, 1.0f / across) ||
                      !planarCapAt(depth_layers, cap_layers, tile, q, layer))) {
        result.hit = true;
        result.t = t_in;
        result.point = q;
        result.layer = layer;
        return result;
      }
      seek_inside = !seek_inside;
    }
    t_prev = t;
    g_prev = g;
    layers_prev = layers;
#ifdef __cplusplus
    // Only while seeking the volume: the samples skipped are outside, which is what it seeks past.
    if (seek_inside) i = skipEmptyPlanarSamples(depth_layers, tile, a, b, i, n, t_prev, g_prev);
#endif
  }
  return result;
}

BC_INLINE PlanarHit marchPlanarSearch(LAYER_TEXTURE depth_layers, vec4 tile, vec3 a, vec3 b,
                                      int method, int linear_steps, int refine_steps, float footprint,
                                      vec3 box_world_layer) {
  return marchPlanarSearchCaps(depth_layers, depth_layers, false, tile, a, b, method, linear_steps,
                               refine_steps, footprint, box_world_layer, false);
}

// The size of pyramid level `level` of a level-0 size res0 (levels exist while both sides stay
// even, so this is exact). Not textureSize(tex, level): on lavapipe a level that differs between
// the lanes of a SIMD group (it does: each ray walks its own levels) gave some lanes another
// lane's size, which sent the walk into cells off the ray.
BC_INLINE ivec2 levelSize(ivec2 res0, int level) { return ivec2(res0.x >> level, res0.y >> level); }

// The part of [t0, t1] where the depth za + t dz lies in [lo, hi] (widened by kSkipSlack), as
// (start, end); start > end when there is none (an empty pair, lo > hi, has none).
BC_INLINE vec2 depthSpan(float za, float dz, float lo, float hi, float t0, float t1) {
  if (!(lo <= hi)) return vec2(2.0f, -1.0f);
  lo -= kSkipSlack;
  hi += kSkipSlack;
  if (abs(dz) < 1e-12f) {
    float z = za + t0 * dz;
    return (z >= lo && z <= hi) ? vec2(t0, t1) : vec2(2.0f, -1.0f);
  }
  float ta = (lo - za) / dz;
  float tb = (hi - za) / dz;
  return vec2(max(t0, min(ta, tb)), min(t1, max(ta, tb)));
}

// The roots in [0, s_end] of the quadratic c.x + c.y s + c.z s^2, smaller first; a missing root is
// 2 s_end + 1 (past the end). Stable form (no cancellation between -b and the square root).
BC_INLINE vec2 quadraticRoots(vec3 c, float s_end) {
  float none = 2.0f * s_end + 1.0f;
  float r0 = none;
  float r1 = none;
  if (abs(c.z) <= 1e-7f * (abs(c.y) + abs(c.x))) {
    if (abs(c.y) > 1e-30f) r0 = -c.x / c.y;
  } else {
    float disc = c.y * c.y - 4.0f * c.z * c.x;
    if (disc >= 0.0f) {
      float q = -0.5f * (c.y + (c.y >= 0.0f ? sqrt(disc) : -sqrt(disc)));
      r0 = q / c.z;
      r1 = abs(q) > 1e-30f ? c.x / q : none;
    }
  }
  if (!(r0 >= 0.0f && r0 <= s_end)) r0 = none;
  if (!(r1 >= 0.0f && r1 <= s_end)) r1 = none;
  return vec2(min(r0, r1), max(r0, r1));
}

BC_INLINE float evalQuadratic(vec3 c, float s) { return c.x + s * (c.y + s * c.z); }

// Along a ray inside one bilinear cell, a bilinearly filtered value is a quadratic in the ray
// parameter. With f = (fx, fy) the cell-local sample position at s = 0 and q its rate per unit s:
// v(s) = v00 (1-fx)(1-fy) + v10 fx (1-fy) + v01 (1-fx) fy + v11 fx fy.
BC_INLINE vec3 bilinearAlongRay(float v00, float v10, float v01, float v11, vec2 f, vec2 q) {
  float b = v10 - v00;
  float c = v01 - v00;
  float d = v00 - v10 - v01 + v11;
  return vec3(v00 + b * f.x + c * f.y + d * f.x * f.y, b * q.x + c * q.y + d * (f.x * q.y + f.y * q.x),
              d * q.x * q.y);
}

// The exact first point of [0, s_end] (local parameter s = t - t0 of the layer-space ray a -> b)
// inside pair `k` of one bilinear cell, whose four texels are t00..t11: entry e(s) <= z(s) <=
// exit x(s), with e and x the bilinear quadratics and z linear. Inside is bounded by roots of
// z - e and x - z, so the first inside point is the earliest of s = 0 and those roots at which
// both hold (within 1e-6: a root sits on its boundary). Returns s, or a value > s_end; `layer`
// is 2k (entered through the entry surface, or inside from the start) or 2k+1 (the exit surface).
BC_INLINE float firstInsideInCell(vec4 t00, vec4 t10, vec4 t01, vec4 t11, int k, vec2 f, vec2 q, float z0,
                                  float dz, float s_end, BC_OUT(int) layer) {
  int e = 2 * k;
  vec2 p00 = k == 0 ? vec2(t00.x, t00.y) : vec2(t00.z, t00.w);
  vec2 p10 = k == 0 ? vec2(t10.x, t10.y) : vec2(t10.z, t10.w);
  vec2 p01 = k == 0 ? vec2(t01.x, t01.y) : vec2(t01.z, t01.w);
  vec2 p11 = k == 0 ? vec2(t11.x, t11.y) : vec2(t11.z, t11.w);
  vec3 ce = bilinearAlongRay(p00.x, p10.x, p01.x, p11.x, f, q);
  vec3 cx = bilinearAlongRay(p00.y, p10.y, p01.y, p11.y, f, q);
  vec3 f1 = vec3(z0, dz, 0.0f) - ce;  // >= 0: past the entry
  vec3 f2 = cx - vec3(z0, dz, 0.0f);  // >= 0: before the exit
  float best = 2.0f * s_end + 1.0f;
  layer = e;
  const float tol = 1e-6f;
  if (evalQuadratic(f1, 0.0f) >= 0.0f && evalQuadratic(f2, 0.0f) >= 0.0f) return 0.0f;
  vec2 r1 = quadraticRoots(f1, s_end);
  vec2 r2 = quadraticRoots(f2, s_end);
  for (int i = 0; i < 4; ++i) {
    float r = i == 0 ? r1.x : (i == 1 ? r1.y : (i == 2 ? r2.x : r2.y));
    if (r > s_end || r >= best) continue;
    if (evalQuadratic(f1, r) >= -tol && evalQuadratic(f2, r) >= -tol) {
      best = r;
      layer = i < 2 ? e : e + 1;
    }
  }
  return best;
}

// Where x0 + t d leaves the cell [c size, (c+1) size) of a row of cells lo..hi, or 2 (never, for
// t <= 1) when it moves away from that boundary or the cell is the row's first or last, which
// reach past the image (the sampler clamps there).
BC_INLINE float cellExitT(float x0, float d, int c, int lo, int hi, float size) {
  if (d > 0.0f && c < hi) return (float(c + 1) * size - x0) / d;
  if (d < 0.0f && c > lo) return (float(c) * size - x0) / d;
  return 2.0f;
}

// The cell of a row lo..hi that x0 + t d is in just after t: by position, then moved past the
// boundary if the ray has reached it by t in the exit-time arithmetic of cellExitT, so rounding at
// a boundary never hands the walk back a cell it has just left.
BC_INLINE int cellAt(float x0, float d, float t, float size, int lo, int hi) {
  int c = clamp(int(floor((x0 + t * d) / size)), lo, hi);
  if (d > 0.0f && c < hi && (float(c + 1) * size - x0) / d <= t) c += 1;
  if (d < 0.0f && c > lo && (float(c) * size - x0) / d <= t) c -= 1;
  return c;
}

// Empty-space skipping over the min/max pyramid (cpu_layer_pyramid.h), after the maximum-mipmap
// traversal of Tevs, Ihrke & Seidel ("Maximum Mipmaps for Fast, Accurate, and Scalable Dynamic
// Height Field Rendering", I3D 2008), generalised to layer pairs with a lower and an upper bound,
// and ending in an exact intersection with the bilinear reconstruction instead of a search.
//
// The ray a -> b is walked cell by cell in bilinear-cell units (x = atlas uv * R - 0.5) from a
// coarse level down. Per cell: the ray's t range inside the cell [t, t_exit], and the part of it
// whose depth lies in either pair's bound (depthSpan). None: the cell holds no inside point
// (exactly, see cpu_layer_pyramid.h), so the walk steps into the neighbour it exits into and goes
// up a level. Some: t moves to where that part starts and the walk goes down a level. In a level-1
// cell (2 x 2 bilinear cells) the candidate part is crossed bilinear cell by bilinear cell, and in
// each the first inside point is solved for exactly (firstInsideInCell): a ray never steps over
// an interval, however thin, and its hit is on the reconstructed surface to float precision.
//
// `steps` caps the walk (one pyramid fetch or one bilinear cell a step); a ray that runs out, or a
// pyramid without level 1 (an odd resolution), marches the rest of the ray with adaptive secant,
// kSkipFallbackSteps steps (adaptive) and `refine_steps` ITP steps. A camera inside the solid
// gets t = 0.
BC_INLINE PlanarHit marchPlanarSkip(LAYER_TEXTURE depth_layers, LAYER_PYRAMID pyramid, vec4 tile,
                                    vec3 a, vec3 b, int steps, int refine_steps) {
  PlanarHit result;
  result.hit = false;
  result.t = 1.0f;
  result.point = b;
  result.layer = 0;
  int top = pyramidLevels(pyramid) - 1;
  float t = 0.0f;
  if (top >= 1) {
    ivec2 res0 = pyramidSize(pyramid, 0);
    vec2 xa = (vec2(tile.z, tile.w) + vec2(a.x, a.y) * vec2(tile.x, tile.y)) * vec2(res0) - 0.5f;
    vec2 dx = (vec2(b.x, b.y) - vec2(a.x, a.y)) * vec2(tile.x, tile.y) * vec2(res0);
    float za = a.z;
    float dz = b.z - a.z;
    // Start where cells are about as large as the ray's travel across the image.
    float travel = max(abs(dx.x), abs(dx.y));
    // (ceil(log2(travel)) in exact integer arithmetic.)
    int level = 1;
    while (level < top && float(1 << level) < travel) ++level;
    ivec2 n = levelSize(res0, level);
    float size = float(1 << level);
    ivec2 cell = clamp(ivec2(floor(xa / size)), ivec2(0), n - ivec2(1));
    // One loop, each pass a walk step and/or one bilinear cell: on a SIMD machine every lane runs
    // each pass's code, so a nested cell loop would cost the worst lane's count twice over.
    bool fine = false;             // crossing the bilinear cells of a level-1 cell
    float tc = 0.0f;               // ... from here
    float t_stop = 0.0f;           // ... to here (end of its candidate part)
    ivec2 bc = ivec2(0);           // ... now in this bilinear cell
    ivec2 lo = ivec2(0);           // ... of these (lo..hi per axis)
    ivec2 hi = ivec2(0);
    float cell_exit = 1.0f;        // where the ray leaves the level-1 cell, and through which axis
    int cell_exit_axis = -1;
    ivec2 last = res0 - ivec2(1);
    int used = 0;
    while (used < steps) {
      ++used;
      float t_exit = cell_exit;
      int exit_axis = cell_exit_axis;
      bool leave = false;
      if (!fine) {
        // Where the ray leaves the cell. The first and last cells of a row reach past the image
        // (the sampler clamps there), so they have no exit on that side.
        float tx = cellExitT(xa.x, dx.x, cell.x, 0, n.x - 1, size);
        float ty = cellExitT(xa.y, dx.y, cell.y, 0, n.y - 1, size);
        exit_axis = min(tx, ty) < 1.0f ? (tx <= ty ? 0 : 1) : -1;
        t_exit = max(min(min(tx, ty), 1.0f), t);
        vec4 bound = fetchPyramid(pyramid, cell, level);
        vec2 s0 = depthSpan(za, dz, bound.x, bound.y, t, t_exit);
        vec2 s1 = depthSpan(za, dz, bound.z, bound.w, t, t_exit);
        bool empty0 = s0.x > s0.y;
        bool empty1 = s1.x > s1.y;
        leave = empty0 && empty1;
        if (!leave) {
          float t_start = max(t, min(empty0 ? 2.0f : s0.x, empty1 ? 2.0f : s1.x));
          if (level > 1) {
            // Down a level, at the start of the candidate part, into the child the ray is in.
            t = t_start;
            --level;
            size *= 0.5f;
            n = levelSize(res0, level);
            cell = ivec2(cellAt(xa.x, dx.x, t, size, 2 * cell.x, 2 * cell.x + 1),
                         cellAt(xa.y, dx.y, t, size, 2 * cell.y, 2 * cell.y + 1));
            continue;
          }
          // Level 1: cross its bilinear cells from t_start to the candidate part's end. The first
          // bilinear cell of the image reaches back to x = -0.5 (cell -1: texel 0 clamped).
          fine = true;
          t_stop = max(empty0 ? -1.0f : s0.y, empty1 ? -1.0f : s1.y);
          lo = ivec2(cell.x == 0 ? -1 : 2 * cell.x, cell.y == 0 ? -1 : 2 * cell.y);
          hi = 2 * cell + ivec2(1);
          tc = t_start;
          bc = ivec2(cellAt(xa.x, dx.x, tc, 1.0f, lo.x, hi.x), cellAt(xa.y, dx.y, tc, 1.0f, lo.y, hi.y));
          cell_exit = t_exit;
          cell_exit_axis = exit_axis;
        }
      }
      if (fine) {
        float bx = cellExitT(xa.x, dx.x, bc.x, lo.x, hi.x, 1.0f);
        float by = cellExitT(xa.y, dx.y, bc.y, lo.y, hi.y, 1.0f);
        int axis = min(bx, by) < t_stop ? (bx <= by ? 0 : 1) : -1;
        float te = max(min(min(bx, by), t_stop), tc);
        vec4 t00 = fetchLayers(depth_layers, clamp(bc, ivec2(0), last));
        vec4 t10 = fetchLayers(depth_layers, clamp(bc + ivec2(1, 0), ivec2(0), last));
        vec4 t01 = fetchLayers(depth_layers, clamp(bc + ivec2(0, 1), ivec2(0), last));
        vec4 t11 = fetchLayers(depth_layers, clamp(bc + ivec2(1, 1), ivec2(0), last));
        vec2 f = xa + tc * dx - vec2(bc);
        float s_end = te - tc;
        float z0 = za + tc * dz;
        int layer0;
        int layer1;
        float h0 = firstInsideInCell(t00, t10, t01, t11, 0, f, dx, z0, dz, s_end, layer0);
        float h1 = firstInsideInCell(t00, t10, t01, t11, 1, f, dx, z0, dz, s_end, layer1);
        if (min(h0, h1) <= s_end) {
          result.hit = true;
          result.t = tc + min(h0, h1);
          result.point = mix(a, b, result.t);
          result.layer = h0 <= h1 ? layer0 : layer1;
          return result;
        }
        if (axis >= 0) {
          tc = te;
          if (axis == 0) bc.x += dx.x > 0.0f ? 1 : -1;
          else bc.y += dx.y > 0.0f ? 1 : -1;
          continue;
        }
        // Nothing in this level-1 cell.
        fine = false;
        leave = true;
      }
      if (leave) {
        // Nothing in this cell: into the neighbour the ray exits into, and up a level.
        if (exit_axis < 0) return result;  // the ray ends in this cell
        t = t_exit;
        if (exit_axis == 0) cell.x += dx.x > 0.0f ? 1 : -1;
        else cell.y += dx.y > 0.0f ? 1 : -1;
        if (level < top) {
          ++level;
          size *= 2.0f;
          n = levelSize(res0, level);
          cell = ivec2(cell.x >> 1, cell.y >> 1);
        }
      }
    }
    if (fine) t = tc;  // out of steps among the bilinear cells: march on from there
  }
  // Out of traversal steps (or no pyramid): march the rest of the ray.
  vec3 rest = mix(a, b, t);
  PlanarHit tail = marchPlanarSearch(depth_layers, tile, rest, b, kSearchAdaptiveSecant,
                                     kSkipFallbackSteps, refine_steps, 0.0f, vec3(1.0f));
  tail.t = t + (1.0f - t) * tail.t;
  return tail;
}

// castPlanarImpostorTiled with the search method chosen: `pyramid` is the skip pyramid of
// depth_layers (in GLSL the same sampler again; only kSearchMinMaxSkip reads it). pixel_angle and
// box_world give the texel method its pixel bound (pixelFootprint); 0 and any extent leave it the
// texel bound alone. With `caps`, cap_layers flags depth_layers' caps and the search passes through
// them ("Caps" above); the skip finds where the ray enters the volume, and past a cap the rest of
// the ray is searched as the skip's own fallback searches it.
BC_INLINE PlanarHit castPlanarImpostorSearchCaps(LAYER_TEXTURE depth_layers, LAYER_PYRAMID pyramid,
                                                 LAYER_TEXTURE cap_layers, bool caps, vec4 tile,
                                                 vec3 eye_box, vec3 back_box, float t_near, int axis,
                                                 int method, int linear_steps, int refine_steps,
                                                 float pixel_angle, vec3 box_world) {
  vec3 d = back_box - eye_box;
  float t0 = impostorEntryT(eye_box, back_box, t_near);
  PlanarHit result;
  result.hit = false;
  result.t = 1.0f;
  result.point = vec3(0.0f);
  result.layer = 0;
  if (t0 >= 1.0f) return result;
  vec3 a = toLayerSpace(eye_box + t0 * d, axis);
  vec3 b = toLayerSpace(back_box, axis);
  if (method == kSearchMinMaxSkip) {
    result = marchPlanarSkip(depth_layers, pyramid, tile, a, b, kSkipStepsPerLinearStep * linear_steps,
                             refine_steps);
    float across = float(layerTextureWidth(depth_layers)) * tile.x;
    if (caps && result.hit &&
        capPassable(planarLayersAt(depth_layers, tile, result.point), result.layer, 1.0f / across) &&
        planarCapAt(depth_layers, cap_layers, tile, result.point, result.layer)) {
      float t_cap = result.t;
      result = marchPlanarSearchCaps(depth_layers, cap_layers, true, tile, result.point, b,
                                     kSearchAdaptiveSecant, kSkipFallbackSteps, refine_steps, 0.0f,
                                     vec3(1.0f), true);
      result.t = t_cap + (1.0f - t_cap) * result.t;
    }
  } else {
    result = marchPlanarSearchCaps(depth_layers, cap_layers, caps, tile, a, b, method, linear_steps,
                                   refine_steps, pixelFootprint(pixel_angle, eye_box, eye_box + t0 * d, box_world),
                                   toLayerSpace(box_world, axis), false);
  }
  result.t = t0 + (1.0f - t0) * result.t;
  return result;
}

BC_INLINE PlanarHit castPlanarImpostorSearch(LAYER_TEXTURE depth_layers, LAYER_PYRAMID pyramid,
                                             vec4 tile, vec3 eye_box, vec3 back_box, float t_near,
                                             int axis, int method, int linear_steps,
                                             int refine_steps, float pixel_angle, vec3 box_world) {
  return castPlanarImpostorSearchCaps(depth_layers, pyramid, depth_layers, false, tile, eye_box, back_box,
                                      t_near, axis, method, linear_steps, refine_steps, pixel_angle,
                                      box_world);
}

BC_END



#endif
