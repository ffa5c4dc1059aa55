// Structs that cross the CPU/GPU boundary, declared once. Only vec4/mat4 members, so std140 and
// std430 agree with C++ and the static_asserts in runtime/gpu_layout.cpp hold.
#ifndef BOXCAST_GPU_TYPES_H
#define BOXCAST_GPU_TYPES_H

#include "glsl_cpp.h"

BC_BEGIN

// One impostor (or one polygon-mesh instance): 64 bytes.
struct InstanceData {
  vec4 position_phase;  // xyz world position (units); w the time offset (s) of its animation clip, read by
                        // the CPU alone (core/clip_playback.h), which resolves it into `pose`
  vec4 rotation;        // unit quaternion (x, y, z, w), model to world
  vec4 scale_pack;      // xyz non-uniform scale; w pack index (small integer, exact in float)
  uvec4 pose;           // an animated pack's frames (shared/animation.h, animationPoseFrame): x frame a,
                        // y frame b, z b's share in 1/kPoseWeightOne; w the depth slab holding
                        // both (animationPoseDepths; 0 the whole box). Zero: frame 0.
};

// Per frame, std140: 336 bytes. (No time: animation poses come per instance, InstanceData::pose.)
struct FrameUniforms {
  mat4 view;         // world to view (right-handed, camera looks down -z)
  mat4 proj;         // view to clip: reversed-Z, infinite far plane (depth = near / view depth)
  mat4 view_proj;    // proj * view
  vec4 eye_world;    // xyz eye position (world units)
  vec4 light_dir;    // xyz unit vector towards the light (world)
  vec4 light_color;  // rgb light colour; w ambient intensity
  vec4 viewport;     // x width (px), y height (px), z near plane (world units), w pixel angle:
                     // world units per pixel at unit distance, 2 tan(fov_y / 2) / height
  // The `shadows` effect (shaders/shadow_map.glsl): world to the shadow map's clip space, an
  // orthographic view along the light (xy to [-1,1], z to [0,1] with 1 nearest the light).
  mat4 light_view_proj;
  vec4 shadow_map;   // x map size (texels; 0: no map), y depth bias (map depth units), z normal
                     // offset (world units), w unused
};

// Per pack, push constant: 112 bytes.
// The w of box_min, box_size and cube_scale are the centre (model units) of the sphere around what
// the representation holds (core/volume_sphere.h), tiles.w its radius (packVolumeSphere).
struct PackConstants {
  vec4 box_min;      // xyz box minimum (model units); w the volume sphere's centre x
  vec4 box_size;     // xyz box extent (model units); w its centre y
  vec4 albedo;       // rgb tint multiplied with the baked albedo; a unused
  ivec4 layer_info;  // x planar bake axis (0..2), y layers per texel, z frame count (1 = still)
  vec4 cube_centre;  // xyz cube centre in box coordinates; w unused
  vec4 cube_scale;   // xyz box size / bounding radius (box coordinates to cube space); w its centre z
  vec4 tiles;        // animation atlas: x columns, y tile resolution (texels), z gutter (texels); w its radius
};

// The volume sphere of a pack's constants: xyz centre, w radius (model units).
BC_INLINE vec4 packVolumeSphere(PackConstants c) {
  return vec4(c.box_min.w, c.box_size.w, c.cube_scale.w, c.tiles.w);
}

// Per draw of a polygon mesh, push constant: 80 bytes.
struct MeshConstants {
  mat4 model;   // model to world
  vec4 albedo;  // rgb base colour; w the draw's number (1, 2, ...: meshObjectId)
};

// The shadow map's object ids (shaders/shadow_map.glsl): an impostor is its index in the frame's
// InstanceData[] plus 1, a mesh draw its number with the top bit set; 0 is no object.
BC_INLINE uint meshObjectId(float draw_number) { return 0x80000000u | uint(draw_number); }

BC_END

#endif
