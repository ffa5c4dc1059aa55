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

BC_END

#endif
