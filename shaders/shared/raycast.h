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
#define sampleLayersPosed(tex, uv) sampleLayers(tex, uv)
#define fetchPyramidPosed(tex, c, level) fetchPyramid(tex, c, level)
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
// A pose between two frames drawn with blended depths (impostor_common.glsl, castImpostor): the
// planar layers a search reads are frame a's (the tile it is given) mixed with frame b's at the
// same in-tile point by b's share, and a pyramid cell's bounds are both frames' cells' union.
// Set per pixel before the search; share 0 reads the one tile.
vec2 g_pose_blend_offset = vec2(0.0);  // frame b's tile origin less frame a's, atlas uv
float g_pose_blend_share = 0.0;
vec4 sampleLayersPosed(sampler2D tex, vec2 uv) {
  vec4 a = textureLod(tex, uv, 0.0);
  if (g_pose_blend_share <= 0.0) return a;
  return mix(a, textureLod(tex, uv + g_pose_blend_offset, 0.0), g_pose_blend_share);
}
vec4 fetchPyramidPosed(sampler2D tex, ivec2 c, int level) {
  vec4 a = texelFetch(tex, c, level);
  if (g_pose_blend_share <= 0.0) return a;
  ivec2 offset = ivec2(round(g_pose_blend_offset * vec2(textureSize(tex, 0)))) >> level;
  vec4 b = texelFetch(tex, c + offset, level);
  return vec4(min(a.x, b.x), max(a.y, b.y), min(a.z, b.z), max(a.w, b.w));
}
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
  float t;          // fraction of the segment a -> b at the hit: a sample found inside
  float surface_t;  // where the surface lies, as the search estimates it: the depth written
  vec3 point;       // layer-space hit point (at t)
  int layer;        // layer whose normal shades the hit
};

// What a search reads at one point of a volume: the layer pairs along the point's ray of the bake
// (a planar texel's column, a cube map's direction) and the point's depth along them, in the
// layers' units. It is inside where insideLayerPairs(layers, depth) holds.
struct LayerSample {
  vec4 layers;
  float depth;
};

BC_INLINE LayerSample noLayerSample() {
  LayerSample s;
  s.layers = vec4(0.0f);
  s.depth = 0.0f;
  return s;
}

// Where marching starts on the eye -> back-face segment (t in [0,1]): the box entry, or the near
// plane (t_near) when that is later.
BC_INLINE float impostorEntryT(vec3 eye_box, vec3 back_box, float t_near) {
  return max(boxEntryT(eye_box, back_box - eye_box), t_near);
}

// ---- Search methods (issue 6) -----------------------------------------------------------------
//
// The values of SearchMethod (runtime/pipelines.h), passed as the specialization constant
// BC_SPEC_SEARCH; a pipeline holds exactly one.
BC_CONST int kSearchLinearBinary = 0;    // N linear samples, M bisections (marchPlanarLayers)
BC_CONST int kSearchLinearSecant = 1;    // N linear samples, M false-position (secant) steps
BC_CONST int kSearchAdaptiveBinary = 2;  // N from the ray's length in texels, M bisections
BC_CONST int kSearchAdaptiveSecant = 3;  // N from the ray's length in texels, M secant steps
BC_CONST int kSearchMinMaxSkip = 4;      // min/max pyramid skip, exact cell solve; 4N walk steps
BC_CONST int kSearchTexelSecant = 5;     // samples a texel (or a pixel, if coarser) apart, M ITP steps
BC_CONST int kSearchMethodCount = 6;

// The default search (runtime/search_method.h names it for the runtime; the bake report casts with
// it): texel+secant, 10 samples per 10 resolved cells, 2 ITP steps (and the bracket's root).
BC_CONST int kDefaultSearchMethod = kSearchTexelSecant;
BC_CONST int kDefaultSearchLinearSteps = 10;
BC_CONST int kDefaultSearchRefineSteps = 2;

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

// The last sample of n on a segment that a search with `span` (volume_search.h: the fractions of
// the segment outside which nothing is inside) takes: the first one past the span, which is sure
// to be outside (so that a search leaving the volume meets its way out), or n.
BC_INLINE int spanLastSample(vec2 span, int n) {
  return span.y >= 1.0f ? n : max(min(int(floor(span.y * float(n))) + 1, n), 0);
}

// The span of a whole segment: nothing is known to be outside.
BC_INLINE vec2 wholeSpan() { return vec2(0.0f, 2.0f); }

// Where the ray eye_box + s d_box (box coordinates of a box at box_min, box_size) crosses the
// sphere (xyz centre, w radius; model units: core/volume_sphere.h), as (s_enter, s_exit);
// s_enter > s_exit when it misses. From the ray's closest approach to the centre, not from
// b^2 - ac: far from the eye (a tiny instance) that difference of two large numbers loses every
// digit ("Precision Improvements for Ray/Sphere Intersection", Ray Tracing Gems, ch. 7).
BC_INLINE vec2 sphereSpan(vec3 eye_box, vec3 d_box, vec3 box_min, vec3 box_size, vec4 sphere) {
  vec3 o = box_min + eye_box * box_size - vec3(sphere.x, sphere.y, sphere.z);
  vec3 d = d_box * box_size;
  float a = dot(d, d), s_mid = -dot(o, d) / a;
  vec3 closest = o + s_mid * d;
  float h = sphere.w * sphere.w - dot(closest, closest);
  float half_chord = sqrt(max(h, 0.0f) / a);
  return h >= 0.0f ? vec2(s_mid - half_chord, s_mid + half_chord) : vec2(1.0f, -1.0f);
}

// A march confined to the volume's sphere, whose chord on the segment is `span` (fractions): what
// lies outside holds nothing to hit, and a ray that misses the volume would take every sample to
// the segment's end. The texel method's segment ends where the ray leaves the sphere, if it does
// before the segment ends (its samples are a cell apart wherever the segment ends; on lavapipe a
// shorter segment marched faster than skipping past the same samples on a longer one); the
// fixed-count methods spread their steps over the segment, so theirs stays whole. The samples
// before the sphere are skipped either way (the search's `span`, volume_search.h). Returns false
// when nothing is left to march; else `end` is where the segment now ends (a fraction of it) and
// span is the search's span on that segment.
BC_INLINE bool confineToSphere(int method, BC_INOUT(vec2) span, BC_OUT(float) end) {
  const bool meets = span.x <= span.y && span.y > 0.0f && span.x < 1.0f;
  end = 1.0f;
  if (searchFollowsTexels(method)) {
    // Nothing lies past the segment's end either way: the span ends with it, on every path, which
    // leaves the search no end of its own to test (a constant a shader compiler folds: testing it
    // made lavapipe's tiled pass markedly slower, docs/results/tiled_pass.md).
    end = meets ? min(span.y, 1.0f) : 1.0f;
    span = vec2(span.x / end, 2.0f);
  }
  return meets;
}

// A span on the eye -> back-face segment as fractions of the part of it from t0 on, which a search
// marches.
BC_INLINE vec2 spanFrom(vec2 span, float t0) {
  return span.y >= 1.0f && span.x <= t0 ? wholeSpan() : (span - vec2(t0)) / (1.0f - t0);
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
  return sampleLayersPosed(depth_layers, vec2(tile.z, tile.w) + vec2(p.x, p.y) * vec2(tile.x, tile.y));
}

// The next point of a bracket [t_out (margin g_out < 0), t_in (g_in >= 0)]: the midpoint for
// bisection, or with `secant` the ITP step (interpolate, truncate, project; Oliveira & Takahashi,
// "An Enhancement of the Bisection Method Average Performance Preserving Minmax Optimality", ACM
// TOMS 2021): the false-position root, nudged towards the midpoint by delta = 0.3 len^2 / len0 and
// kept within `radius` of the midpoint. With radius = len0 2^-j - len / 2 at step j the bracket
// after j steps is at most 2 len0 2^-j (one bisection behind the worst case), while smooth margins
// converge superlinearly. Plain false position (also Illinois) stalls on the margin's kinks at a
// silhouette, where the outside end reads a deep inverted pair and the inside end a flat one: it
// left 1 % of the cube's rays over a texel from the surface after 8 steps; ITP stays within 0.1.
// The nudge puts the step across the root often enough that the bracket closes from both ends,
// which is what bracketRoot, written as the depth, needs: 0.3 rather than 0.1 halved the worst
// shape's (the cube's) 99th percentile of that root's error after 1 and 2 steps; the smooth
// shapes' rose, staying below it (test_search_property.cpp, docs/results/search_root.md).
BC_INLINE float bracketStep(float t_out, float g_out, float t_in, float g_in, bool secant, float radius,
                            float len0) {
  float half_t = 0.5f * (t_out + t_in);
  if (!secant) return half_t;
  float len = t_in - t_out;
  float r = radius - 0.5f * len;
  float delta = 0.3f * len * len / max(len0, 1e-30f);
  float t_f = (t_in * g_out - t_out * g_in) / min(g_out - g_in, -1e-30f);
  float sigma = half_t >= t_f ? 1.0f : -1.0f;
  float t_t = delta <= abs(half_t - t_f) ? t_f + sigma * delta : half_t;
  return abs(t_t - half_t) <= r ? t_t : half_t - sigma * r;
}

// Where the surface lies in the bracket [t_out (margin g_out < 0), t_in (g_in >= 0)] that a
// search's refinement leaves: the false-position root of the margin, within the bracket. Written
// as the hit's depth (surface_t) instead of t_in, the inside end, it costs no fetch and is far
// nearer: after 2 ITP steps, the median error on the texel method's brackets was 5e-6 texels
// against 3e-2 for t_in (tests/unit/test_search_property.cpp); the inside end needed 4 steps for
// 7e-5. The hit's point stays the inside sample, which the normal, albedo and effects read.
BC_INLINE float bracketRoot(float t_out, float g_out, float t_in, float g_in) {
  float t_f = (t_in * g_out - t_out * g_in) / min(g_out - g_in, -1e-30f);
  return clamp(t_f, t_out, t_in);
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

// The planar layers at layer-space point p, through the animation tile transform, with p's depth.
BC_INLINE LayerSample planarSampleAt(LAYER_TEXTURE depth_layers, vec4 tile, vec3 p) {
  LayerSample s;
  s.layers = planarLayersAt(depth_layers, tile, p);
  s.depth = p.z;
  return s;
}

#include "planar_leap.h"

// ---- The planar searches: volume_search.h over planar layers ----------------------------------

// marchPlanarLayers, refinePlanarBracket, marchPlanarSearchClosed and marchPlanarSearchCaps, on
// layer-space segments. `tile` maps the layer uv into an animation atlas (atlas_uv = tile.zw + uv *
// tile.xy, see animation.h; vec4(1, 1, 0, 0) for a still pack); a hit's point keeps the in-tile uv.
#define VS_HIT PlanarHit
#define VS_NAME(pre, post) pre##Planar##post
#define VS_TEXTURE LAYER_TEXTURE
#define VS_PARAMS LAYER_TEXTURE depth_layers, vec4 tile
#define VS_ARGS depth_layers, tile
#define VS_SAMPLE(p) planarSampleAt(depth_layers, tile, p)
#define VS_STEPS(a, b, method, linear_steps, footprint, box_world) \
  planarSearchSteps(depth_layers, tile, a, b, method, linear_steps, footprint, box_world)
// Texels across the box (one tile of an atlas); depth counts at the same density.
#define VS_DEPTH_CELL (1.0f / (float(layerTextureWidth(depth_layers)) * tile.x))
#define VS_CAP_AT(p_in, p_out, layer) planarCapAt(depth_layers, cap_layers, tile, p_in, layer)
// Samples sure to be outside are skipped: on the CPU by the texture's own bounds, on the GPU by a
// leap over the bound pyramid before the search (planar_leap.h; depth_layers is its own pyramid).
// A shader that defines BC_NO_LEAP goes without: the small-instance pass, whose rays are a few
// pixels long, where the leap's code alone (never run) cost its frame 13 %.
#ifdef __cplusplus
#define VS_SKIP_OUTSIDE(a, b, i, n, t, g) skipEmptyPlanarSamples(depth_layers, tile, a, b, i, n, t, g)
#elif !defined(BC_NO_LEAP)
#define VS_FIRST_SAMPLE(a, b, n, span, t, g) leapPlanarSamples(depth_layers, depth_layers, tile, a, b, n, span, t, g)
#endif
#include "volume_search.h"

#include "planar_skip.h"

// The layer-space segment a -> b a cast marches: from where the ray eye -> back enters the box
// (or from t_near, when that is later; impostorEntryT) to the back-face point. Returns its start
// on the eye -> back-face parameter; 1 or more leaves nothing to march.
BC_INLINE float planarSegment(vec3 eye_box, vec3 back_box, float t_near, int axis, BC_OUT(vec3) a, BC_OUT(vec3) b) {
  float t0 = impostorEntryT(eye_box, back_box, t_near);
  a = toLayerSpace(eye_box + t0 * (back_box - eye_box), axis);
  b = toLayerSpace(back_box, axis);
  return t0;
}

// The whole impostor ray-cast of one fragment, in box coordinates: the ray runs from the eye to
// the back-face point the rasteriser gave us (t = 0 at the eye, t = 1 on the back face). Marching
// starts where the ray enters the box, or at t_near (the near plane) if that is later, so a
// camera inside a box or a near plane cutting through one still sees what lies in front of it.
// On a hit, result.t is returned on the eye -> back-face parameter.
BC_INLINE PlanarHit castPlanarImpostorTiled(LAYER_TEXTURE depth_layers, vec4 tile, vec3 eye_box,
                                            vec3 back_box, float t_near, int axis,
                                            int linear_steps, int refine_steps) {
  vec3 a;
  vec3 b;
  float t0 = planarSegment(eye_box, back_box, t_near, axis, a, b);
  if (t0 >= 1.0f) return noPlanarHit(vec3(0.0f));
  PlanarHit result = marchPlanarLayers(depth_layers, tile, a, b, linear_steps, refine_steps);
  result.t = t0 + (1.0f - t0) * result.t;
  result.surface_t = t0 + (1.0f - t0) * result.surface_t;
  return result;
}

BC_INLINE PlanarHit castPlanarImpostor(LAYER_TEXTURE depth_layers, vec3 eye_box, vec3 back_box,
                                       float t_near, int axis, int linear_steps,
                                       int refine_steps) {
  return castPlanarImpostorTiled(depth_layers, vec4(1.0f, 1.0f, 0.0f, 0.0f), eye_box, back_box,
                                 t_near, axis, linear_steps, refine_steps);
}

// castPlanarImpostorTiled with the search method chosen (volume_search.h, or the skip): `pyramid` is the skip pyramid of
// depth_layers (in GLSL the same sampler again; only kSearchMinMaxSkip reads it). pixel_angle and
// box_world give the texel method its pixel bound (pixelFootprint); 0 and any extent leave it the
// texel bound alone. With `caps`, cap_layers flags depth_layers' caps and the search passes through
// them ("Caps" above); the skip finds where the ray enters the volume, and past a cap the rest of
// the ray is searched as the skip's own fallback searches it. volume_span: the part of the
// eye -> back-face segment (fractions) outside which nothing is inside (volume_search.h, `span`;
// the linear methods skip the samples outside it), wholeSpan() where it is not known.
BC_INLINE PlanarHit castPlanarImpostorSearchCaps(LAYER_TEXTURE depth_layers, LAYER_PYRAMID pyramid,
                                                 LAYER_TEXTURE cap_layers, bool caps, vec4 tile,
                                                 vec3 eye_box, vec3 back_box, float t_near, int axis,
                                                 int method, int linear_steps, int refine_steps,
                                                 float pixel_angle, vec3 box_world, vec2 volume_span) {
  vec3 a;
  vec3 b;
  float t0 = planarSegment(eye_box, back_box, t_near, axis, a, b);
  if (t0 >= 1.0f) return noPlanarHit(vec3(0.0f));
  PlanarHit result;
  if (method == kSearchMinMaxSkip) {
    result = marchPlanarSkip(depth_layers, pyramid, tile, a, b, kSkipStepsPerLinearStep * linear_steps,
                             refine_steps);
    float across = float(layerTextureWidth(depth_layers)) * tile.x;
    if (caps && result.hit &&
        capPassable(planarLayersAt(depth_layers, tile, result.point), result.layer, 1.0f / across) &&
        planarCapAt(depth_layers, cap_layers, tile, result.point, result.layer)) {
      float t_cap = result.t;
      result = marchPlanarSearchCaps(depth_layers, tile, cap_layers, true, result.point, b,
                                     kSearchAdaptiveSecant, kSkipFallbackSteps, refine_steps, 0.0f,
                                     vec3(1.0f), true, wholeSpan());
      result.t = t_cap + (1.0f - t_cap) * result.t;
      result.surface_t = t_cap + (1.0f - t_cap) * result.surface_t;
    }
  } else {
    result = marchPlanarSearchCaps(depth_layers, tile, cap_layers, caps, a, b, method, linear_steps,
                                   refine_steps, pixelFootprint(pixel_angle, eye_box, eye_box + t0 * (back_box - eye_box), box_world),
                                   toLayerSpace(box_world, axis), false, spanFrom(volume_span, t0));
  }
  result.t = t0 + (1.0f - t0) * result.t;
  result.surface_t = t0 + (1.0f - t0) * result.surface_t;
  return result;
}

BC_INLINE PlanarHit castPlanarImpostorSearchCaps(LAYER_TEXTURE depth_layers, LAYER_PYRAMID pyramid,
                                                 LAYER_TEXTURE cap_layers, bool caps, vec4 tile,
                                                 vec3 eye_box, vec3 back_box, float t_near, int axis,
                                                 int method, int linear_steps, int refine_steps,
                                                 float pixel_angle, vec3 box_world) {
  return castPlanarImpostorSearchCaps(depth_layers, pyramid, cap_layers, caps, tile, eye_box, back_box, t_near, axis,
                                      method, linear_steps, refine_steps, pixel_angle, box_world, wholeSpan());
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

