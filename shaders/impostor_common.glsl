// The impostor ray-cast of one pixel, shared by the box pass (impostor.frag: the rasteriser gives
// the pixel and its back-face point) and the small-instance pass (impostor_small.comp: a compute
// pass walks each small instance's screen rectangle and finds the back-face point itself).
// Representation, animation and search are specialization constants: a pipeline is built per
// combination a scene draws, and pays for nothing else.
#include "animation.h"
#include "bindings.h"
#include "cube_raycast.h"
#include "gpu_types.h"
#include "light_disc.h"
#include "raycast.h"
#include "shading.h"
#include "sky.h"
#include "transform.h"

// Every constant below is set by runtime/pipelines.cpp from ImpostorVariant when a pipeline is
// made; the initialisers are the C++ defaults (scene/search_method.h), so a pipeline that forgot
// one would still draw the default search.
layout(constant_id = BC_SPEC_LINEAR_STEPS) const int kLinearSteps = 10;
layout(constant_id = BC_SPEC_REFINE_STEPS) const int kRefineSteps = 2;
layout(constant_id = BC_SPEC_OCCLUSION_TEST) const bool kOcclusionTest = false;
layout(constant_id = BC_SPEC_COUNT_FRAGMENTS) const bool kCountFragments = false;
layout(constant_id = BC_SPEC_CUBE) const bool kCube = false;
layout(constant_id = BC_SPEC_ANIMATED) const bool kAnimated = false;
// A planar pose between two frames: their depths blended (raycast.h, sampleLayersPosed), else dithered.
const bool kPoseBlendDepths = true;
layout(constant_id = BC_SPEC_FRONT_FACES) const bool kFrontFaces = false;
layout(constant_id = BC_SPEC_SEARCH) const int kSearch = kSearchTexelSecant;  // SearchMethod
layout(constant_id = BC_SPEC_EIGHT_LAYERS) const bool kEightLayers = false;
// An open mesh's pack with caps: the search passes through them (raycast.h, "Caps").
layout(constant_id = BC_SPEC_CAPS) const bool kCaps = false;
// Effects (impostor_effects.glsl): off unless the scene asks, so a scene without them runs the code above only.
layout(constant_id = BC_SPEC_SELF_SHADOWING) const bool kSelfShadowing = false;
layout(constant_id = BC_SPEC_SHADOW_OFFSET) const float kShadowOffsetCells = 2.0;
layout(constant_id = BC_SPEC_SHADOW_SAMPLES) const int kShadowSamples = 1;
layout(constant_id = BC_SPEC_LIGHT_RADIUS) const float kLightRadius = 0.0;
layout(constant_id = BC_SPEC_ABSORPTION) const bool kAbsorption = false;
layout(constant_id = BC_SPEC_ABSORPTION_R) const float kAbsorptionR = 0.0;
layout(constant_id = BC_SPEC_ABSORPTION_G) const float kAbsorptionG = 0.0;
layout(constant_id = BC_SPEC_ABSORPTION_B) const float kAbsorptionB = 0.0;
layout(constant_id = BC_SPEC_REFLECTION) const bool kReflection = false;
layout(constant_id = BC_SPEC_NORMAL_REFLECTANCE) const float kNormalReflectance = 0.04;
layout(constant_id = BC_SPEC_REFRACTION) const bool kRefraction = false;
layout(constant_id = BC_SPEC_IOR) const float kIor = 1.5;
layout(constant_id = BC_SPEC_SHADOWS) const bool kShadows = false;
layout(constant_id = BC_SPEC_ENVIRONMENT_MAP) const bool kEnvironmentMap = false;

layout(std140, set = 0, binding = BC_BINDING_FRAME) uniform FrameBlock { FrameUniforms frame; };
layout(std430, set = 0, binding = BC_BINDING_COUNTERS) buffer CounterBlock { uint shaded_fragments; };
layout(set = 0, binding = BC_BINDING_ENVIRONMENT) uniform samplerCube environment_map;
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
// `span`: the small-instance pass's slots of the draw order (x first, y count); unused by the box pass.
layout(push_constant) uniform PackBlock {
  PackConstants pack;
  uvec4 span;
};

// The eye -> back-face segment a pixel's march runs along, in box and world coordinates, with the
// near plane as a fraction of it (t_near), the part of it outside which nothing can be hit
// (volume_span, fractions: the volume sphere's chord where the compute passes know it, else
// wholeSpan(); the search skips the samples outside it, shared/volume_search.h) and the linear
// step count (fewer where the nearest-hit pass cuts the segment).
struct ImpostorRay {
  vec3 eye_box;
  vec3 back_box;
  vec3 back_world;
  float t_near;
  vec2 volume_span;
  int linear_steps;
};

// back_depth: the back-face point's view depth, where the caller has it.
ImpostorRay impostorRayTo(vec3 eye_box, vec3 back_box, vec3 back_world, float back_depth) {
  ImpostorRay r;
  r.eye_box = eye_box;
  r.back_box = back_box;
  r.back_world = back_world;
  // View depth is linear in t along the segment.
  r.t_near = frame.viewport.z / max(back_depth, 1e-30);
  r.volume_span = wholeSpan();
  r.linear_steps = kLinearSteps;
  return r;
}

ImpostorRay impostorRay(vec3 eye_box, vec3 back_box, vec3 back_world) {
  return impostorRayTo(eye_box, back_box, back_world, -(frame.view * vec4(back_world, 1.0)).z);
}

// Reversed-Z depth of a point at fraction t of the segment.
float depthAt(ImpostorRay r, float t) {
  vec4 clip = frame.view_proj * vec4(mix(frame.eye_world.xyz, r.back_world, t), 1.0);
  return clip.z / clip.w;
}

// Whether anything of the box can show in front of nearest_depth, the nearest hit so far at this
// pixel (reversed-Z: larger is nearer; a mesh seeded it, or an impostor drawn before this one). A
// hit behind it cannot show, so the linear search may stop at the first of its samples past that
// depth: the segment is cut there and the step count with it, which keeps every sample where the
// whole segment would have put it (view depth is linear in t, so the nearest hit is at t_near /
// depth). Adaptive counts depend on the segment's length and the skip walks its own way: those
// march the whole segment. A stale nearest_depth only lets more through, never hides a hit.
// entry_t: where marching starts (impostorEntryT), where the caller has it. The nearest a hit can
// be is there, or where the volume's span starts if later.
bool liveBeforeNearestFrom(inout ImpostorRay r, float entry_t, float nearest_depth) {
  float nearest_t = max(entry_t, r.volume_span.x);
  bool live = nearest_t < min(1.0, r.volume_span.y) && nearest_depth <= depthAt(r, nearest_t);
  bool fixed_count = kSearch == kSearchLinearBinary || kSearch == kSearchLinearSecant;
  float t_limit = nearest_depth > 0.0 ? r.t_near / nearest_depth : 2.0;
  if (fixed_count && live && t_limit < 1.0) {
    float s_limit = (t_limit - entry_t) / (1.0 - entry_t);
    int k = clamp(int(ceil(s_limit * float(kLinearSteps))), 1, kLinearSteps);
    if (k < kLinearSteps) {
      float t_cut = entry_t + (1.0 - entry_t) * float(k) / float(kLinearSteps);
      r.back_box = mix(r.eye_box, r.back_box, t_cut);
      r.back_world = mix(frame.eye_world.xyz, r.back_world, t_cut);
      r.t_near /= t_cut;
      r.volume_span /= t_cut;
      r.linear_steps = k;
    }
  }
  return live;
}

bool liveBeforeNearest(inout ImpostorRay r, float nearest_depth) {
  return liveBeforeNearestFrom(r, impostorEntryT(r.eye_box, r.back_box, r.t_near), nearest_depth);
}

// Where the ray eye_box + s d_box (box coordinates) enters and leaves the pack's volume sphere
// (core/volume_sphere.h), as (s_enter, s_exit); s_enter > s_exit when it misses the sphere, so
// that nothing on it can be hit.
vec2 volumeSphereSpan(vec3 eye_box, vec3 d_box) {
  return sphereSpan(eye_box, d_box, pack.box_min.xyz, pack.box_size.xyz, packVolumeSphere(pack));
}

// Confines the march to the volume's sphere (confineToSphere), whose chord on the segment is
// `span` (fractions: volumeSphereSpan along back_box - eye_box). False when it misses the sphere.
bool confineToVolumeSphere(inout ImpostorRay r, vec2 span) {
  float end;
  if (!confineToSphere(kSearch, span, end)) return false;
  if (end < 1.0) {
    r.back_box = mix(r.eye_box, r.back_box, end);
    r.back_world = mix(frame.eye_world.xyz, r.back_world, end);
    r.t_near /= end;
  }
  r.volume_span = span;
  return true;
}

// The compute passes' ray, confined alike: eye_box + s d_box in box coordinates, eye + s dir in the
// world (dir a pixel's view ray, so that s is its view depth), to s_out where it leaves the box,
// crossing the volume's sphere between s = sphere.x and sphere.y (within the box, which the
// caller has seen to). confineToSphere's rule written out in s: on lavapipe the tiled pass ran
// markedly slower with the general form, for the same images (its code, not its samples;
// docs/results/tiled_pass.md). s_end: where the segment ends.
ImpostorRay impostorRayInSphere(vec3 eye_box, vec3 d_box, vec3 eye, vec3 dir, float s_out, vec2 sphere,
                                out float s_end) {
  bool cut = searchFollowsTexels(kSearch);
  s_end = cut ? min(s_out, sphere.y) : s_out;
  ImpostorRay r = impostorRayTo(eye_box, eye_box + s_end * d_box, eye + s_end * dir, s_end);
  r.volume_span = cut ? vec2(sphere.x / s_end, 2.0) : sphere / s_out;
  return r;
}

struct ImpostorHit {
  bool hit;
  float t;          // fraction of the segment at a sample the search found inside (the effects start there)
  float surface_t;  // fraction of the segment where the surface lies, as the search estimates it: the depth
  vec3 texel;       // uv and array layer of the hit's normal and albedo
  vec4 tile;        // the animation frame's tile (vec4(1, 1, 0, 0) for a still pack), for the effects' searches
};

// The tile of the animation atlas that `pixel` shows of an instance's `pose` (InstanceData::pose;
// the whole texture when still).
vec4 animationTile(uvec4 pose, vec2 pixel) {
  vec4 tile = vec4(1.0, 1.0, 0.0, 0.0);
  if (kAnimated) tile = animationTileTransform(animationPoseFrame(pose, pixel), int(pack.tiles.x), pack.tiles.y, pack.tiles.z);
  return tile;
}

// A ray that meets nothing of the volume, read through `tile`.
ImpostorHit noImpostorHit(vec4 tile) {
  ImpostorHit h;
  h.hit = false;
  h.t = 1.0;
  h.surface_t = 1.0;
  h.texel = vec3(0.0);
  h.tile = tile;
  return h;
}

// The search through the pack's layers (planar or cube map, 4 or 8 layers) along the box segment
// a_box -> b_box from t_near on, in the animation tile `tile`: the view ray's, and the effects'
// searches toward the light. The normal and albedo are read where the surface lies (surface_t),
// in the layer of the inside sample. box_world is the box's world extent per box axis; pixel_angle the texel
// method's screen bound (0: the texel bound alone); volume_span the part of the segment the volume
// may hold (ImpostorRay).
ImpostorHit searchVolume(vec3 a_box, vec3 b_box, float t_near, int linear_steps, float pixel_angle, vec3 box_world,
                         vec4 tile, vec2 volume_span) {
  ImpostorHit h = noImpostorHit(tile);
  if (kCube) {
    CubeHit c_hit = castCubeImpostorSearchCaps(cube_layers, cube_caps, kCaps, tile, pack.cube_centre.xyz, pack.cube_scale.xyz, a_box,
                                           b_box, t_near, kSearch, linear_steps, kRefineSteps,
                                           pixel_angle, box_world, volume_span);
    if (kEightLayers) {
      // Layers 4..7, as for planar packs below: the nearer hit of two marches over the same samples.
      CubeHit high = castCubeImpostorSearchCaps(cube_layers_high, cube_caps_high, kCaps, tile, pack.cube_centre.xyz, pack.cube_scale.xyz,
                                            a_box, b_box, t_near, kSearch, linear_steps, kRefineSteps,
                                            pixel_angle, box_world, volume_span);
      if (high.hit && (!c_hit.hit || high.t < c_hit.t)) {
        c_hit = high;
        c_hit.layer += 4;
      }
    }
    h.hit = c_hit.hit;
    h.t = c_hit.t;
    h.surface_t = c_hit.surface_t;
    CubeCoord c = cubeFaceUv((mix(a_box, b_box, h.surface_t) - pack.cube_centre.xyz) * pack.cube_scale.xyz);
    h.texel = vec3(tile.zw + c.uv * tile.xy, float(c.face * pack.layer_info.y + c_hit.layer));
  } else {
    // depth_layers twice: its mip levels 1.. are the skip pyramid (raycast.h).
    PlanarHit p_hit = castPlanarImpostorSearchCaps(depth_layers, depth_layers, cap_layers, kCaps, tile, a_box, b_box, t_near,
                                               pack.layer_info.x, kSearch, linear_steps, kRefineSteps,
                                               pixel_angle, box_world, volume_span);
    if (kEightLayers) {
      // Layers 4..7 marched the same way: inside is the union of every pair, and both marches
      // sample the same points, so the nearer hit is the first inside sample of the union.
      PlanarHit high = castPlanarImpostorSearchCaps(depth_layers_high, depth_layers_high, cap_layers_high, kCaps, tile, a_box, b_box,
                                                t_near, pack.layer_info.x, kSearch, linear_steps, kRefineSteps,
                                                pixel_angle, box_world, volume_span);
      if (high.hit && (!p_hit.hit || high.t < p_hit.t)) {
        p_hit = high;
        p_hit.layer += 4;
      }
    }
    h.hit = p_hit.hit;
    h.t = p_hit.t;
    h.surface_t = p_hit.surface_t;
    vec2 uv = toLayerSpace(mix(a_box, b_box, h.surface_t), pack.layer_info.x).xy;
    h.texel = vec3(tile.zw + uv * tile.xy, float(p_hit.layer));
  }
  return h;
}

// An animated planar pack's box holds every frame; the pose's frames lie in the part of it that
// pose.w gives (animationPoseBounds). `span` (fractions of the ray's segment,
// ImpostorRay::volume_span) cut to where the segment crosses that part; x > y where it misses it.
// A still pack's, or a cube map's, is `span` as it is.
vec2 poseBoundsSpan(ImpostorRay r, uvec4 pose, vec2 span) {
  if (!kAnimated || kCube || pose.w == 0u) return span;
  vec3 lo;
  vec3 hi;
  animationPoseBounds(pose, lo, hi);
  vec3 d = r.back_box - r.eye_box;
  for (int k = 0; k < 3; ++k) {
    if (lo[k] > hi[k]) return vec2(2.0, -1.0);
    if (abs(d[k]) < kParallelEpsilon) {
      if (r.eye_box[k] < lo[k] || r.eye_box[k] > hi[k]) return vec2(2.0, -1.0);
      continue;
    }
    float t0 = (lo[k] - r.eye_box[k]) / d[k];
    float t1 = (hi[k] - r.eye_box[k]) / d[k];
    span = vec2(max(span.x, min(t0, t1)), min(span.y, max(t0, t1)));
  }
  return span;
}

// The march of the view ray of `pixel` through the pack's layers of an instance of `scale` in
// animation `pose`.
ImpostorHit castImpostor(ImpostorRay r, vec3 scale, uvec4 pose, vec2 pixel) {
  if (kCountFragments) atomicAdd(shaded_fragments, 1u);
  vec4 tile = animationTile(pose, pixel);
  vec2 blend_offset = vec2(0.0);
  // Within 1/256 of either frame, that frame alone: blended, a pose a hair from a frame was drawn
  // as a mix that is not that frame (docs/results/rig_clips.md).
  const uint near_frame = kPoseWeightOne / 256u;
  if (kAnimated && !kCube && kPoseBlendDepths && pose.x != pose.y && pose.z > near_frame &&
      pose.z < kPoseWeightOne - near_frame) {
    // Blended depths: frame a's tile, mixed with frame b's by its share (raycast.h).
    tile = animationTileTransform(int(pose.x), int(pack.tiles.x), pack.tiles.y, pack.tiles.z);
    blend_offset = animationTileTransform(int(pose.y), int(pack.tiles.x), pack.tiles.y, pack.tiles.z).zw - tile.zw;
    g_pose_blend_offset = blend_offset;
    g_pose_blend_share = float(pose.z) / float(kPoseWeightOne);
  }
  vec2 span = poseBoundsSpan(r, pose, r.volume_span);
  if (span.x > span.y) return noImpostorHit(tile);
  // The box's world extent (per box axis) and the pixel's world size per unit distance: the
  // texel method's screen bound.
  vec3 box_world = pack.box_size.xyz * abs(scale);
  ImpostorHit h = searchVolume(r.eye_box, r.back_box, r.t_near, r.linear_steps, frame.viewport.w, box_world, tile, span);
  // Shaded from the frame the blend weighs more.
  if (g_pose_blend_share > 0.5) h.texel.xy += blend_offset;
  return h;
}

// How far box point p lies inside the volume (>= 0 inside, continuous): the representation's own
// inside test (insideMargin over the layers sampled at p), over the union of layers 0..3 and 4..7.
float volumeMarginAt(vec3 p_box, vec4 tile) {
  if (kCube) {
    vec3 q = (p_box - pack.cube_centre.xyz) * pack.cube_scale.xyz;
    float g = insideMargin(cubeLayersAt(cube_layers, tile, q), length(q));
    if (kEightLayers) g = max(g, insideMargin(cubeLayersAt(cube_layers_high, tile, q), length(q)));
    return g;
  }
  vec3 s = toLayerSpace(p_box, pack.layer_info.x);
  float g = insideMargin(planarLayersAt(depth_layers, tile, s), s.z);
  if (kEightLayers) g = max(g, insideMargin(planarLayersAt(depth_layers_high, tile, s), s.z));
  return g;
}

// How many of the representation's depth cells the box segment a -> b crosses: planar, texels of
// one tile in the layer-space axis it crosses most (depth counted at the same density); cube map,
// its length in cube space over a texel at unit radius (2 / R), where the cells are largest.
float volumeCellsAlong(vec3 a_box, vec3 b_box, vec4 tile) {
  if (kCube) {
    float across = float(cubeTextureWidth(cube_layers)) * tile.x;
    return 0.5 * length((b_box - a_box) * pack.cube_scale.xyz) * across;
  }
  float across = float(layerTextureWidth(depth_layers)) * tile.x;
  vec3 span = abs(b_box - a_box);
  return max(max(span.x, span.y), span.z) * across;
}

// The normal and albedo texel of the surface nearest to box point p (a point the search or an
// effect's search found inside): the nearer face of the layer pair holding it, as the searches'
// hits pick theirs (hitLayer), over the union of layers 0..3 and 4..7.
vec3 volumeSurfaceTexel(vec3 p_box, vec4 tile) {
  if (kCube) {
    vec3 q = (p_box - pack.cube_centre.xyz) * pack.cube_scale.xyz;
    vec4 low = cubeLayersAt(cube_layers, tile, q);
    int layer = hitLayer(low, length(q));
    if (kEightLayers) {
      vec4 high = cubeLayersAt(cube_layers_high, tile, q);
      if (insideMargin(high, length(q)) > insideMargin(low, length(q))) layer = 4 + hitLayer(high, length(q));
    }
    CubeCoord c = cubeFaceUv(q);
    return vec3(tile.zw + c.uv * tile.xy, float(c.face * pack.layer_info.y + layer));
  }
  vec3 s = toLayerSpace(p_box, pack.layer_info.x);
  vec4 low = planarLayersAt(depth_layers, tile, s);
  int layer = hitLayer(low, s.z);
  if (kEightLayers) {
    vec4 high = planarLayersAt(depth_layers_high, tile, s);
    if (insideMargin(high, s.z) > insideMargin(low, s.z)) layer = 4 + hitLayer(high, s.z);
  }
  return vec3(tile.zw + s.xy * tile.xy, float(layer));
}

// What a ray leaving the scene sees (the ray tracer's Environment): the scene's environment image
// or faces, resampled into a cube map (runtime/environment_map.h), or the procedural sky.
vec3 environmentRadiance(vec3 d_world) {
  if (kEnvironmentMap) return textureLod(environment_map, d_world, 0.0).rgb;
  return proceduralSkyRadiance(d_world);
}

#include "impostor_effects.glsl"
#include "impostor_optics.glsl"
#include "shadow_map.glsl"

// The volume's own normal at box point p (model space, outward, unnormalised): minus the gradient
// of volumeMarginAt by central differences half a texel apart, turned from box coordinates to the
// model's (p_box = (model - box_min) / box_size).
vec3 volumeNormalAt(vec3 p_box, vec4 tile) {
  float h = 0.5 / (float(textureSize(layer_albedo, 0).x) * tile.x);
  vec3 g;
  for (int a = 0; a < 3; ++a) {
    vec3 o = vec3(0.0);
    o[a] = h;
    g[a] = volumeMarginAt(p_box + o, tile) - volumeMarginAt(p_box - o, tile);
  }
  return -g / pack.box_size.xyz;
}

// The normal that shades a hit at box point p_box: the baked one, unless the hit lies on a side
// of its layers, a surface that runs along the bake rays. No bake ray meets such a face (a planar
// bake's faces along its axis, a cube map's faces along its radii), so its texels hold the normal
// of the face at its edge, often square to it: the side of a block seen from above shades as its top.
// There the volume's own normal (the filtered layers' gradient) is the side's: a hit is on a side
// where that normal's |cosine| with the bake ray is under kSideRayCosine (the surface runs along
// the rays) and the baked normal's with it under kSideNormalCosine (the baked one is another
// face's). Seen nearly along the bake rays (the view's |cosine| with them above kAlongViewCosine)
// a side is only the half texel where filtering closes a face's layers past its edge, and the
// face's own baked normal shades it better. Elsewhere the baked (smooth) normal stays.
const float kSideRayCosine = 0.35;
const float kSideNormalCosine = 0.25;
const float kAlongViewCosine = 0.8;
vec3 shadingNormal(vec3 p_box, vec3 view_box, vec4 tile, vec3 texel) {
  vec3 baked = textureLod(layer_normals, texel, 0.0).xyz * 2.0 - 1.0;
  vec3 volume = volumeNormalAt(p_box, tile);
  float lb = length(baked), lv = length(volume);
  if (lb <= 0.0 || lv <= 0.0) return baked;
  // The bake ray's direction in model space: a cube map's radius (cube space is the model's,
  // scaled), or the planar axis.
  vec3 ray = vec3(0.0);
  if (kCube) ray = (p_box - pack.cube_centre.xyz) * pack.cube_scale.xyz;
  else ray[pack.layer_info.x] = 1.0;
  float lr = length(ray);
  if (lr <= 0.0) return baked;
  // The view ray in model space (box coordinates scaled by the box's extent).
  vec3 view = view_box * pack.box_size.xyz;
  float lw = length(view);
  if (lw > 0.0 && abs(dot(view / lw, ray / lr)) > kAlongViewCosine) return baked;
  bool along_rays = abs(dot(volume / lv, ray / lr)) < kSideRayCosine;
  return along_rays && abs(dot(baked / lb, volume / lv)) < kSideNormalCosine ? volume : baked;
}

// Blinn-Phong with the shading normal (shadingNormal) and the baked albedo at the hit; with
// self-shadowing, the light's part scaled by the share of the light's directions whose search
// meets no volume. With absorption the volume is transparent instead (as the ray tracer takes a
// pack with a material): the sky behind it, attenuated over the view ray's path inside; with refraction (or reflection) too, the path bends
// and splits (impostor_optics.glsl). With reflection alone the pack stays opaque and mirrors the
// environment by Fresnel. With shadows, the light's part is scaled too by the share of it that the
// other objects let through (shadow_map.glsl; `object` is the instance's id there).
vec3 shadeImpostor(ImpostorRay r, ImpostorHit h, vec4 rotation, vec3 scale, uint object) {
  vec3 world_hit = mix(frame.eye_world.xyz, r.back_world, h.surface_t);  // where the depth is written
  vec3 box_world = pack.box_size.xyz * abs(scale);
  if (kAbsorption && !kRefraction && !kReflection) return absorbedSky(r, h, box_world);
  // The optics effects keep the baked normal: a mirror or a lens bends the view by the normal's
  // every error, and the gradient's facets cost more there than a side's wrong face
  // (docs/results/real_assets.md).
  vec3 n_model = kReflection || kRefraction || kAbsorption
                     ? textureLod(layer_normals, h.texel, 0.0).xyz * 2.0 - 1.0
                     : shadingNormal(mix(r.eye_box, r.back_box, h.surface_t), r.back_box - r.eye_box,
                                     h.tile, h.texel);
  vec3 n_world = normalToWorld(n_model, rotation, scale);
  if (kRefraction || kAbsorption) return transmittedLight(r, h, n_world, rotation, scale, box_world);
  vec3 albedo = textureLod(layer_albedo, h.texel, 0.0).rgb * pack.albedo.rgb;
  vec3 to_eye = normalize(frame.eye_world.xyz - world_hit);
  vec3 light_color = frame.light_color.rgb;
  if (kSelfShadowing) light_color *= selfShadowVisibility(r, h, n_world, to_eye, rotation, scale, box_world);
  if (kShadows) light_color *= shadowMapVisibility(world_hit, n_world, object);
  vec3 lit = shadeBlinnPhong(n_world, to_eye, frame.light_dir.xyz, albedo, light_color, frame.light_color.w);
  if (kReflection) return reflectEnvironment(lit, n_world, to_eye);
  return lit;
}
