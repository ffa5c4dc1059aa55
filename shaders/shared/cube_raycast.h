// The cube-map impostor ray-cast (core/cube_layers.h), shared by the fragment shader and the CPU
// reference, in the same GLSL/C++ subset as raycast.h.
//
// Cube space: q = (p_box - centre_box) * box_to_radius, where p_box is a box coordinate in [0,1]^3,
// centre_box the cube centre in box coordinates and box_to_radius = box size / bounding radius
// (model units cancel). |q| is then the normalised radial distance the layers store, and q / |q|
// the direction that picks the face and texel. A point is inside the volume when |q| lies between
// the entry and exit of one of the layer pairs sampled along its direction; this holds whether the
// centre is inside the mesh (the first pair starts at 0) or outside it (a torus's hole: the first
// crossing is an entry), because the pairs describe the intervals, not a parity.
//
// The march is the linear-then-binary search of relief mapping (Policarpo & Oliveira), as in
// marchPlanarLayers, along the box segment a -> b.
//
// Faces: 0..5 = +X, -X, +Y, -Y, +Z, -Z with the OpenGL cube-map (s, t) convention. A direction
// exactly on a seam or a corner (equal largest components) goes to the first of those axes in the
// order x, y, z, and a zero component's sign counts as positive, so every direction has exactly
// one face; on a seam both faces' uv lie on their shared edge (0 or 1), so either face gives the
// same point.
//
// Textures: GLSL samples a sampler2DArray with 6 layers (layer = face), explicit LOD 0, and
// clamp-to-edge; C++ samples CubeLayerTexture (cpu_layer_texture.h) with the same rule. Filtering
// therefore never crosses a seam: within half a texel of an edge it clamps to that face's edge
// texels, where a samplerCube with seamless filtering would blend the neighbouring face. Both sides
// agree exactly; the difference from seamless filtering is at most the change over one texel.
//
// Animation: `tile` maps a face uv into its frame's tile of an atlas, atlas_uv = tile.zw + uv *
// tile.xy (animationTileTransform in animation.h); vec4(1, 1, 0, 0) for a still pack.
#ifndef BOXCAST_CUBE_RAYCAST_H
#define BOXCAST_CUBE_RAYCAST_H

#include "raycast.h"

#ifdef __cplusplus
#define LAYER_CUBE const CubeLayerTexture&
namespace boxcast::shader {
inline int cubeTextureWidth(const CubeLayerTexture& tex) { return tex.faces[0].width; }
}  // namespace boxcast::shader
#else
#define LAYER_CUBE sampler2DArray
#define sampleCubeLayers(tex, face, uv) textureLod(tex, vec3(uv, float(face)), 0.0)
#define cubeTextureWidth(tex) textureSize(tex, 0).x
#endif

BC_BEGIN

struct CubeCoord {
  int face;  // 0..5 = +X, -X, +Y, -Y, +Z, -Z
  vec2 uv;   // [0,1]^2 on that face
};

// Direction (any length) to face and uv. The zero vector maps to the middle of face 0.
BC_INLINE CubeCoord cubeFaceUv(vec3 d) {
  vec3 a = abs(d);
  CubeCoord c;
  float ma;
  float sc;
  float tc;
  if (a.x >= a.y && a.x >= a.z) {
    ma = a.x;
    c.face = d.x >= 0.0f ? 0 : 1;
    sc = d.x >= 0.0f ? -d.z : d.z;
    tc = -d.y;
  } else if (a.y >= a.z) {
    ma = a.y;
    c.face = d.y >= 0.0f ? 2 : 3;
    sc = d.x;
    tc = d.y >= 0.0f ? d.z : -d.z;
  } else {
    ma = a.z;
    c.face = d.z >= 0.0f ? 4 : 5;
    sc = d.z >= 0.0f ? d.x : -d.x;
    tc = -d.y;
  }
  if (ma <= 0.0f) {
    c.face = 0;
    c.uv = vec2(0.5f);
    return c;
  }
  c.uv = clamp(vec2(sc, tc) / ma * 0.5f + 0.5f, vec2(0.0f), vec2(1.0f));
  return c;
}

// Face and uv back to a direction (not normalised; the major component is +-1).
BC_INLINE vec3 cubeDirection(int face, vec2 uv) {
  float sc = 2.0f * uv.x - 1.0f;
  float tc = 2.0f * uv.y - 1.0f;
  if (face == 0) return vec3(1.0f, -tc, -sc);
  if (face == 1) return vec3(-1.0f, -tc, sc);
  if (face == 2) return vec3(sc, 1.0f, tc);
  if (face == 3) return vec3(sc, -1.0f, -tc);
  if (face == 4) return vec3(sc, -tc, 1.0f);
  return vec3(-sc, -tc, -1.0f);
}

// The layer pairs along the direction of cube-space point q.
BC_INLINE vec4 cubeLayersAt(LAYER_CUBE cube_layers, vec4 tile, vec3 q) {
  CubeCoord c = cubeFaceUv(q);
  return sampleCubeLayers(cube_layers, c.face, vec2(tile.z, tile.w) + c.uv * vec2(tile.x, tile.y));
}

BC_INLINE bool insideCube(LAYER_CUBE cube_layers, vec4 tile, vec3 q) {
  return insideLayerPairs(cubeLayersAt(cube_layers, tile, q), length(q));
}

struct CubeHit {
  bool hit;
  float t;     // fraction of the segment a -> b at the hit
  vec3 point;  // box coordinates of the hit
  int layer;   // layer whose normal/albedo shades the hit (sample it at cubeFaceUv of the point)
};

// Marches the box-coordinate segment a -> b: linear_steps + 1 samples, then refine_steps
// bisections between the last outside and the first inside sample. As in marchPlanarLayers, the
// hit returned is always a sample found inside.
BC_INLINE CubeHit marchCubeLayers(LAYER_CUBE cube_layers, vec4 tile, vec3 centre_box, vec3 box_to_radius, vec3 a,
                                  vec3 b, int linear_steps, int refine_steps) {
  CubeHit result;
  result.hit = false;
  result.t = 1.0f;
  result.point = b;
  result.layer = 0;
  float t_out = 0.0f;
  float t_in = -1.0f;
  for (int i = 0; i <= linear_steps; ++i) {
    float t = float(i) / float(linear_steps);
    if (insideCube(cube_layers, tile, (mix(a, b, t) - centre_box) * box_to_radius)) {
      t_in = t;
      break;
    }
    t_out = t;
  }
  if (t_in < 0.0f) return result;
  if (t_in > 0.0f) {
    for (int k = 0; k < refine_steps; ++k) {
      float t_mid = 0.5f * (t_out + t_in);
      if (insideCube(cube_layers, tile, (mix(a, b, t_mid) - centre_box) * box_to_radius)) {
        t_in = t_mid;
      } else {
        t_out = t_mid;
      }
    }
  }
  result.hit = true;
  result.t = t_in;
  result.point = mix(a, b, t_in);
  vec3 q = (result.point - centre_box) * box_to_radius;
  result.layer = hitLayer(cubeLayersAt(cube_layers, tile, q), length(q));
  return result;
}

// The whole cube impostor ray-cast of one fragment, like castPlanarImpostor: eye and back-face
// point in box coordinates (t = 0 at the eye, 1 on the back face), march from the box entry (or
// t_near) to the back face; result.t on the eye -> back-face parameter.
BC_INLINE CubeHit castCubeImpostor(LAYER_CUBE cube_layers, vec4 tile, vec3 centre_box, vec3 box_to_radius,
                                   vec3 eye_box, vec3 back_box, float t_near, int linear_steps, int refine_steps) {
  vec3 d = back_box - eye_box;
  float t0 = max(boxEntryT(eye_box, d), t_near);
  CubeHit result;
  result.hit = false;
  result.t = 1.0f;
  result.point = back_box;
  result.layer = 0;
  if (t0 >= 1.0f) return result;
  result = marchCubeLayers(cube_layers, tile, centre_box, box_to_radius, eye_box + t0 * d, back_box, linear_steps,
                           refine_steps);
  result.t = t0 + (1.0f - t0) * result.t;
  return result;
}

// ---- Search methods (issue 6; the method ids are in raycast.h) --------------------------------
//
// As for planar layers, with the margin taken at r = |q| against the pairs along q's direction.
// kSearchMinMaxSkip has no pyramid on a cube map (a ray's path over the faces is not a straight
// walk over one grid): it runs kSearchAdaptiveSecant with kSkipFallbackSteps steps
// instead, which is what the skip itself falls back to. The adaptive count measures the ray in
// texels at unit radius: a face's R texels span 2 units there, so R texels make one diameter
// (linear_steps up to one diameter, then that spacing).

// Refinement of a bracket on the box segment a -> b, as refinePlanar; t_out_end is the bracket's
// outside end.
BC_INLINE float refineCube(LAYER_CUBE cube_layers, vec4 tile, vec3 centre_box, vec3 box_to_radius,
                           vec3 a, vec3 b, float t_out, float g_out, float t_in, float g_in,
                           int steps, bool secant, BC_OUT(float) t_out_end) {
  float len0 = t_in - t_out;
  float radius = len0;
  for (int k = 0; k < steps; ++k) {
    float t_mid = bracketStep(t_out, g_out, t_in, g_in, secant, radius, len0);
    radius *= 0.5f;
    vec3 q = (mix(a, b, t_mid) - centre_box) * box_to_radius;
    float g = insideMargin(cubeLayersAt(cube_layers, tile, q), length(q));
    if (g >= 0.0f) {
      t_in = t_mid;
      g_in = g;
    } else {
      t_out = t_mid;
      g_out = g;
    }
  }
  t_out_end = t_out;
  return t_in;
}

#ifdef __cplusplus
inline vec4 fetchCubeLayers(const CubeLayerTexture& tex, int face, ivec2 c) {
  return tex.faces[std::clamp(face, 0, 5)].fetch(c.x, c.y);
}
#else
#define fetchCubeLayers(tex, face, c) texelFetch(tex, ivec3(c, face), 0)
#endif

// Whether the boundary of `layer` at cube-space point q is a cap, as planarCapAt decides it.
BC_INLINE bool cubeCapAt(LAYER_CUBE cube_layers, LAYER_CUBE cap_layers, vec4 tile, vec3 q, int layer) {
  CubeCoord cc = cubeFaceUv(q);
  int size = cubeTextureWidth(cube_layers);
  vec2 x = (vec2(tile.z, tile.w) + cc.uv * vec2(tile.x, tile.y)) * float(size) - 0.5f;
  ivec2 c0 = ivec2(floor(x));
  int entry = layer - layer % 2;
  float side = 0.0f;
  int sides = 0;
  for (int k = 0; k < 4; ++k) {
    ivec2 c = clamp(c0 + ivec2(k % 2, k / 2), ivec2(0), ivec2(size - 1));
    vec4 d = fetchCubeLayers(cube_layers, cc.face, c);
    if (d[entry] > d[entry + 1]) {
      vec4 f = fetchCubeLayers(cap_layers, cc.face, c);
      side += f[layer];
      ++sides;
    }
  }
  if (sides > 0) return side >= 0.5f * float(sides);
  vec4 flags = cubeLayersAt(cap_layers, tile, q);
  return flags[layer] >= 0.5f;
}

// The linear search's step count on a -> b for `method`, as planarSearchSteps.
BC_INLINE int cubeSearchSteps(LAYER_CUBE cube_layers, vec4 tile, vec3 box_to_radius, vec3 a, vec3 b, int method,
                              int linear_steps, float footprint, vec3 box_world) {
  int n = linear_steps;
  if (searchIsAdaptive(method)) {
    float across = float(cubeTextureWidth(cube_layers)) * tile.x;  // texels per diameter
    n = adaptiveStepCount(0.5f * length((b - a) * box_to_radius) * across, across, linear_steps);
  }
  if (searchFollowsTexels(method)) {
    vec3 per_world = box_to_radius / box_world;  // cube units per world unit, per box axis
    float cell = max(2.0f / (float(cubeTextureWidth(cube_layers)) * tile.x),
                     kPixelCellFraction * footprint * max(max(per_world.x, per_world.y), per_world.z));
    n = texelStepCount(vec3(length((b - a) * box_to_radius)), vec3(cell), linear_steps);
  }
  return n;
}

// The search of a cube map without caps, as marchPlanarSearchClosed: the loop finds the bracket,
// refined once after it.
BC_INLINE CubeHit marchCubeSearchClosed(LAYER_CUBE cube_layers, vec4 tile, vec3 centre_box, vec3 box_to_radius,
                                        vec3 a, vec3 b, int method, int linear_steps, int refine_steps,
                                        float footprint, vec3 box_world) {
  CubeHit result;
  result.hit = false;
  result.t = 1.0f;
  result.point = b;
  result.layer = 0;
  if (method == kSearchMinMaxSkip) {
    method = kSearchAdaptiveSecant;
    linear_steps = kSkipFallbackSteps;
  }
  int n = cubeSearchSteps(cube_layers, tile, box_to_radius, a, b, method, linear_steps, footprint, box_world);
  float t_out = 0.0f;
  float g_out = -1.0f;
  float t_in = -1.0f;
  float g_in = 0.0f;
  for (int i = 0; i <= n; ++i) {
    float t = float(i) / float(n);
    vec3 q = (mix(a, b, t) - centre_box) * box_to_radius;
    float g = insideMargin(cubeLayersAt(cube_layers, tile, q), length(q));
    if (g >= 0.0f) {
      t_in = t;
      g_in = g;
      break;
    }
    t_out = t;
    g_out = g;
  }
  if (t_in < 0.0f) return result;
  float t_out_end = t_out;  // unused: the closed search needs no flag at the bracket's outside end
  if (t_in > 0.0f)
    t_in = refineCube(cube_layers, tile, centre_box, box_to_radius, a, b, t_out, g_out, t_in, g_in,
                      refine_steps, searchUsesSecant(method), t_out_end);
  result.hit = true;
  result.t = t_in;
  result.point = mix(a, b, t_in);
  vec3 q = (result.point - centre_box) * box_to_radius;
  result.layer = hitLayer(cubeLayersAt(cube_layers, tile, q), length(q));
  return result;
}

// marchCubeLayers with the search method chosen (linear_binary gives exactly marchCubeLayers).
// `footprint` (world units) and box_world give the texel method its pixel bound, as in
// marchPlanarSearch: in cube space (bounding radius 1) a texel is 2 / R at unit radius, where the
// cells are largest, and the pixel is measured along the box axis it is largest in. With `caps`,
// cap_layers flags the caps and the search passes through them, as marchPlanarSearchCaps does.
BC_INLINE CubeHit marchCubeSearchCaps(LAYER_CUBE cube_layers, LAYER_CUBE cap_layers, bool caps, vec4 tile,
                                      vec3 centre_box, vec3 box_to_radius, vec3 a, vec3 b, int method,
                                      int linear_steps, int refine_steps, float footprint, vec3 box_world) {
  if (!caps)
    return marchCubeSearchClosed(cube_layers, tile, centre_box, box_to_radius, a, b, method, linear_steps,
                                 refine_steps, footprint, box_world);
  CubeHit result;
  result.hit = false;
  result.t = 1.0f;
  result.point = b;
  result.layer = 0;
  if (method == kSearchMinMaxSkip) {
    method = kSearchAdaptiveSecant;
    linear_steps = kSkipFallbackSteps;
  }
  int n = cubeSearchSteps(cube_layers, tile, box_to_radius, a, b, method, linear_steps, footprint, box_world);
  bool secant = searchUsesSecant(method);
  bool seek_inside = true;  // looking for where the ray enters the volume (else leaves it)
  // The previous sample: outside while seeking the volume, inside while leaving it.
  float t_prev = 0.0f;
  float g_prev = -1.0f;
  for (int i = 0; i <= n; ++i) {
    float t = float(i) / float(n);
    vec3 q = (mix(a, b, t) - centre_box) * box_to_radius;
    float g = insideMargin(cubeLayersAt(cube_layers, tile, q), length(q));
    if ((g >= 0.0f) == seek_inside) {
      float t_in = t;
      float t_out = t;  // the bracket's outside end
      if (seek_inside) {
        if (t_in > 0.0f)
          t_in = refineCube(cube_layers, tile, centre_box, box_to_radius, a, b, t_prev, g_prev, t, g,
                            refine_steps, secant, t_out);
      } else {
        // Leaving (never at i = 0: the search starts outside): refined on the segment reversed.
        float s_out = 0.0f;
        t_in = 1.0f - refineCube(cube_layers, tile, centre_box, box_to_radius, b, a, 1.0f - t, g, 1.0f - t_prev,
                                 g_prev, refine_steps, secant, s_out);
        t_out = 1.0f - s_out;
      }
      vec3 point = mix(a, b, t_in);
      vec3 qh = (point - centre_box) * box_to_radius;
      vec4 layers_in = cubeLayersAt(cube_layers, tile, qh);
      int layer = hitLayer(layers_in, length(qh));
      // As in marchPlanarSearchCaps, the flag is read just outside the boundary.
      // A boundary across a seam (the bracket's ends on two faces) is a side of the volume of the
      // face the ray is inside on: filtering clamps at the seam, so the inside face cannot tell
      // what that side is, and the flags of the face outside do (flagSides: a texel of it with no
      // interval near is a cap). A depth cell is 1 / R of the radius.
      vec3 q_out = (mix(a, b, t_out) - centre_box) * box_to_radius;
      vec3 q_flag = cubeFaceUv(q_out).face == cubeFaceUv(qh).face ? qh : q_out;
      if (!caps || !capPassable(layers_in, layer, 1.0f / (float(cubeTextureWidth(cube_layers)) * tile.x)) ||
          !cubeCapAt(cube_layers, cap_layers, tile, q_flag, layer)) {
        result.hit = true;
        result.t = t_in;
        result.point = point;
        result.layer = layer;
        return result;
      }
      seek_inside = !seek_inside;
    }
    t_prev = t;
    g_prev = g;
  }
  return result;
}

BC_INLINE CubeHit marchCubeSearch(LAYER_CUBE cube_layers, vec4 tile, vec3 centre_box, vec3 box_to_radius,
                                  vec3 a, vec3 b, int method, int linear_steps, int refine_steps,
                                  float footprint, vec3 box_world) {
  return marchCubeSearchCaps(cube_layers, cube_layers, false, tile, centre_box, box_to_radius, a, b, method,
                             linear_steps, refine_steps, footprint, box_world);
}

// castCubeImpostor with the search method chosen; with `caps`, passing through the caps that
// cap_layers flags.
BC_INLINE CubeHit castCubeImpostorSearchCaps(LAYER_CUBE cube_layers, LAYER_CUBE cap_layers, bool caps,
                                             vec4 tile, vec3 centre_box, vec3 box_to_radius, vec3 eye_box,
                                             vec3 back_box, float t_near, int method, int linear_steps,
                                             int refine_steps, float pixel_angle, vec3 box_world) {
  vec3 d = back_box - eye_box;
  float t0 = max(boxEntryT(eye_box, d), t_near);
  CubeHit result;
  result.hit = false;
  result.t = 1.0f;
  result.point = back_box;
  result.layer = 0;
  if (t0 >= 1.0f) return result;
  result = marchCubeSearchCaps(cube_layers, cap_layers, caps, tile, centre_box, box_to_radius, eye_box + t0 * d,
                               back_box, method, linear_steps, refine_steps,
                               pixelFootprint(pixel_angle, eye_box, eye_box + t0 * d, box_world), box_world);
  result.t = t0 + (1.0f - t0) * result.t;
  return result;
}

BC_INLINE CubeHit castCubeImpostorSearch(LAYER_CUBE cube_layers, vec4 tile, vec3 centre_box,
                                         vec3 box_to_radius, vec3 eye_box, vec3 back_box, float t_near,
                                         int method, int linear_steps, int refine_steps,
                                         float pixel_angle, vec3 box_world) {
  return castCubeImpostorSearchCaps(cube_layers, cube_layers, false, tile, centre_box, box_to_radius, eye_box,
                                    back_box, t_near, method, linear_steps, refine_steps, pixel_angle,
                                    box_world);
}

BC_END

#endif
