// The impostor ray-cast, shared by the fragment shader and the CPU reference.
//
// Box entry is a slab test (Kay & Kajiya) that skips axes the ray is parallel to; the march is the
// linear-then-binary search of Policarpo & Oliveira's relief mapping, as used by Risser's True
// Impostors, over the planar layer pairs described in core/planar_layers.h.
#ifndef BOXCAST_RAYCAST_H
#define BOXCAST_RAYCAST_H

#include "glsl_cpp.h"

#ifdef __cplusplus
#include "cpu_layer_texture.h"
#define LAYER_TEXTURE const LayerTexture&
#else
#define LAYER_TEXTURE sampler2D
#define sampleLayers(tex, uv) textureLod(tex, uv, 0.0)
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

BC_END


#endif
