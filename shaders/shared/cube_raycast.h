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
// The searches are planar layers' own (volume_search.h), along box segments a -> b, with the
// cube map's sample (cubeSampleAt), step count (cubeSearchSteps) and cap rule (cubeCapAcross).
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
  float t;          // fraction of the segment a -> b at the hit: a sample found inside
  float surface_t;  // where the surface lies, as the search estimates it (PlanarHit): the depth written
  vec3 point;       // box coordinates of the hit (at t)
  int layer;        // layer whose normal/albedo shades the hit (sample it at cubeFaceUv of the point)
};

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

// ---- The cube-map searches: volume_search.h over cube maps ------------------------------------
//
// As for planar layers, with the sample taken at r = |q| against the pairs along q's direction.
// kSearchMinMaxSkip has no pyramid on a cube map (a ray's path over the faces is not a straight
// walk over one grid): it runs what the skip itself falls back to. The adaptive count measures the
// ray in texels at unit radius: a face's R texels span 2 units there, so R texels make one diameter
// (linear_steps up to one diameter, then that spacing).

// The layer pairs along the direction of box point p from the cube centre, with p's radius.
BC_INLINE LayerSample cubeSampleAt(LAYER_CUBE cube_layers, vec4 tile, vec3 centre_box, vec3 box_to_radius, vec3 p) {
  vec3 q = (p - centre_box) * box_to_radius;
  LayerSample s;
  s.layers = cubeLayersAt(cube_layers, tile, q);
  s.depth = length(q);
  return s;
}

// Whether the boundary of `layer` that the bracket p_out (outside) -> p_in (inside) brackets (box
// points) is a cap. The flag is read just outside the boundary, as planarCapAt reads it. A boundary
// across a seam (the bracket's ends on two faces) is a side of the volume of the face the ray is
// inside on: filtering clamps at the seam, so the inside face cannot tell what that side is, and
// the flags of the face outside do (flagSides: a texel of it with no interval near is a cap).
BC_INLINE bool cubeCapAcross(LAYER_CUBE cube_layers, LAYER_CUBE cap_layers, vec4 tile, vec3 centre_box,
                             vec3 box_to_radius, vec3 p_in, vec3 p_out, int layer) {
  vec3 q_in = (p_in - centre_box) * box_to_radius;
  vec3 q_out = (p_out - centre_box) * box_to_radius;
  vec3 q_flag = cubeFaceUv(q_out).face == cubeFaceUv(q_in).face ? q_in : q_out;
  return cubeCapAt(cube_layers, cap_layers, tile, q_flag, layer);
}

// marchCubeLayers, refineCubeBracket, marchCubeSearchClosed and marchCubeSearchCaps, on box
// segments. `footprint` (world units) and box_world give the texel method its pixel bound: in cube
// space (bounding radius 1) a texel is 2 / R at unit radius, where the cells are largest, and the
// pixel is measured along the box axis it is largest in (cubeSearchSteps). A depth cell is 1 / R
// of the radius.
#define VS_HIT CubeHit
#define VS_NAME(pre, post) pre##Cube##post
#define VS_TEXTURE LAYER_CUBE
#define VS_PARAMS LAYER_CUBE cube_layers, vec4 tile, vec3 centre_box, vec3 box_to_radius
#define VS_ARGS cube_layers, tile, centre_box, box_to_radius
#define VS_SAMPLE(p) cubeSampleAt(cube_layers, tile, centre_box, box_to_radius, p)
#define VS_STEPS(a, b, method, linear_steps, footprint, box_world) \
  cubeSearchSteps(cube_layers, tile, box_to_radius, a, b, method, linear_steps, footprint, box_world)
#define VS_DEPTH_CELL (1.0f / (float(cubeTextureWidth(cube_layers)) * tile.x))
#define VS_CAP_AT(p_in, p_out, layer) \
  cubeCapAcross(cube_layers, cap_layers, tile, centre_box, box_to_radius, p_in, p_out, layer)
#include "volume_search.h"

// The whole cube impostor ray-cast of one fragment, like castPlanarImpostor: eye and back-face
// point in box coordinates (t = 0 at the eye, 1 on the back face), march from the box entry (or
// t_near) to the back face; result.t on the eye -> back-face parameter.
BC_INLINE CubeHit castCubeImpostor(LAYER_CUBE cube_layers, vec4 tile, vec3 centre_box, vec3 box_to_radius,
                                   vec3 eye_box, vec3 back_box, float t_near, int linear_steps, int refine_steps) {
  vec3 d = back_box - eye_box;
  float t0 = max(boxEntryT(eye_box, d), t_near);
  CubeHit result = noCubeHit(back_box);
  if (t0 >= 1.0f) return result;
  result = marchCubeLayers(cube_layers, tile, centre_box, box_to_radius, eye_box + t0 * d, back_box, linear_steps,
                           refine_steps);
  result.t = t0 + (1.0f - t0) * result.t;
  result.surface_t = t0 + (1.0f - t0) * result.surface_t;
  return result;
}


// castCubeImpostor with the search method chosen; with `caps`, passing through the caps that
// cap_layers flags; volume_span as for castPlanarImpostorSearchCaps.
BC_INLINE CubeHit castCubeImpostorSearchCaps(LAYER_CUBE cube_layers, LAYER_CUBE cap_layers, bool caps,
                                             vec4 tile, vec3 centre_box, vec3 box_to_radius, vec3 eye_box,
                                             vec3 back_box, float t_near, int method, int linear_steps,
                                             int refine_steps, float pixel_angle, vec3 box_world, vec2 volume_span) {
  vec3 d = back_box - eye_box;
  float t0 = max(boxEntryT(eye_box, d), t_near);
  CubeHit result = noCubeHit(back_box);
  if (t0 >= 1.0f) return result;
  result = marchCubeSearchCaps(cube_layers, tile, centre_box, box_to_radius, cap_layers, caps, eye_box + t0 * d,
                               back_box, method, linear_steps, refine_steps,
                               pixelFootprint(pixel_angle, eye_box, eye_box + t0 * d, box_world), box_world, false,
                               spanFrom(volume_span, t0));
  result.t = t0 + (1.0f - t0) * result.t;
  result.surface_t = t0 + (1.0f - t0) * result.surface_t;
  return result;
}

BC_INLINE CubeHit castCubeImpostorSearchCaps(LAYER_CUBE cube_layers, LAYER_CUBE cap_layers, bool caps,
                                             vec4 tile, vec3 centre_box, vec3 box_to_radius, vec3 eye_box,
                                             vec3 back_box, float t_near, int method, int linear_steps,
                                             int refine_steps, float pixel_angle, vec3 box_world) {
  return castCubeImpostorSearchCaps(cube_layers, cap_layers, caps, tile, centre_box, box_to_radius, eye_box, back_box,
                                    t_near, method, linear_steps, refine_steps, pixel_angle, box_world, wholeSpan());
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
