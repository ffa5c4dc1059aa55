// Animation atlases (core/pack.h TileGrid) and an instance's pose in one, shared by the shader and
// the C++ side.
//
// Frame f lies in tile (f % columns, f / columns) of a square atlas of columns x columns tiles,
// each tile_resolution texels plus `gutter` replicated edge texels on every side, so the atlas is
// columns * (tile_resolution + 2 * gutter) texels wide and high. A tile's uv [0,1]^2 maps onto its
// inner tile_resolution texels; bilinear filtering at uv 0 or 1 reads the gutter, which repeats the
// edge texel, so it never reads a neighbouring frame (mip level k keeps gutter >> k >= 1 texels).
#ifndef BOXCAST_ANIMATION_H
#define BOXCAST_ANIMATION_H

#include "glsl_cpp.h"

BC_BEGIN

// The affine map of frame `frame`'s tile: atlas_uv = t.zw + tile_uv * t.xy.
BC_INLINE vec4 animationTileTransform(int frame, int columns, float tile_resolution, float gutter) {
  float pitch = tile_resolution + 2.0f * gutter;
  float atlas = float(columns) * pitch;
  int column = frame % columns;
  int row = frame / columns;
  float scale = tile_resolution / atlas;
  return vec4(scale, scale, (float(column) * pitch + gutter) / atlas, (float(row) * pitch + gutter) / atlas);
}

// Atlas uv of in-tile uv (clamped to the tile) for frame `frame` (0 <= frame < columns * columns).
BC_INLINE vec2 animationAtlasUv(int frame, vec2 tile_uv, int columns, float tile_resolution, float gutter) {
  vec4 t = animationTileTransform(frame, columns, tile_resolution, gutter);
  return vec2(t.z, t.w) + clamp(tile_uv, vec2(0.0f), vec2(1.0f)) * vec2(t.x, t.y);
}

// InstanceData::pose.z counts b's share in these units (a uint, so the CPU's weight reaches the
// shader exactly; 16 bits are finer than any dither pattern shows).
BC_CONST uint kPoseWeightOne = 65536u;

// A threshold in [0, 1) per pixel, fixed in screen space (interleaved gradient noise, Jimenez
// 2014): neighbouring pixels take well-spread values, so a share w of the pixels shows frame b in
// a fine even pattern, and a pixel keeps its choice while the weight holds still.
BC_INLINE float poseDither(vec2 pixel) {
  return fract(52.9829189f * fract(dot(floor(pixel), vec2(0.06711056f, 0.00583715f))));
}

// The atlas frame a pixel shows of an instance's pose (InstanceData::pose): b where the pixel's
// dither falls below b's share, else a. The CPU picks the two frames and the share (between
// neighbouring frames of a clip, or between two clips during a fade: core/clip_playback.h).
BC_INLINE int animationPoseFrame(uvec4 pose, vec2 pixel) {
  return poseDither(pixel) * float(kPoseWeightOne) < float(pose.z) ? int(pose.y) : int(pose.x);
}

// InstanceData::pose.w: the part of an animated planar pack's box (box coordinates) that holds
// both of the pose's frames (core/frame_bounds.h), outside which the search takes no sample and
// the tiled pass draws no pixel. Per box axis k, 10 bits from bit 10 k: lo in the low 5 bits and
// kPoseBoundSteps - hi in the high 5, in 1/kPoseBoundSteps of the box, rounded outwards; so 0 is
// the whole box (what a still pack, a cube map or an unknown frame gets).
BC_CONST uint kPoseBoundSteps = 32u;

BC_INLINE uint animationPoseBoundsWord(vec3 lo, vec3 hi) {
  if (lo.x > hi.x || lo.y > hi.y || lo.z > hi.z) return 0x3FFFFFFFu;  // every axis from 31/32 to 1/32: empty
  uint word = 0u;
  for (int k = 0; k < 3; ++k) {
    uint l = uint(clamp(floor(lo[k] * float(kPoseBoundSteps)), 0.0f, float(kPoseBoundSteps - 1u)));
    uint h = uint(clamp(ceil(hi[k] * float(kPoseBoundSteps)), float(l + 1u), float(kPoseBoundSteps)));
    word |= (l | ((kPoseBoundSteps - h) << 5u)) << (10u * uint(k));
  }
  return word;
}

// The part of the box pose.w gives, widened by kPoseBoundMargin (above the rounding of a depth to
// the GPU's half floats, 2^-12 below 1, and of a sample's position, so that no sample that may be
// inside falls outside it); lo > hi where the frames hold nothing.
BC_CONST float kPoseBoundMargin = 1.0f / 1024.0f;
BC_INLINE void animationPoseBounds(uvec4 pose, BC_OUT(vec3) lo, BC_OUT(vec3) hi) {
  for (int k = 0; k < 3; ++k) {
    uint bits = (pose.w >> (10u * uint(k))) & 1023u;
    lo[k] = float(bits & 31u) / float(kPoseBoundSteps);
    hi[k] = float(kPoseBoundSteps - (bits >> 5u)) / float(kPoseBoundSteps);
  }
  if (lo.x <= hi.x && lo.y <= hi.y && lo.z <= hi.z) {
    lo -= vec3(kPoseBoundMargin);
    hi += vec3(kPoseBoundMargin);
  }
}

BC_END

#endif
