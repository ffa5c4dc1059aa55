#version 460
// The impostor as a shadow caster (the `shadows` effect, runtime/shadow_pass.h): drawn from the
// light into the shadow map, at its true depth. The view is orthographic along the light, so every
// pixel's ray is the light's direction: from the box's far side (the back face the rasteriser
// hands over, front faces culled as in the view pass) the ray runs back toward the light to where
// it enters the box, and the pack's own search (impostor_common.glsl, searchVolume) finds the
// surface nearest the light on it. The texel gets that surface's depth and the object's id.
#extension GL_GOOGLE_include_directive : require
#include "impostor_common.glsl"

layout(location = 0) in vec3 in_box;
layout(location = 1) in vec3 in_world;
layout(location = 3) flat in vec4 in_rotation;
layout(location = 4) flat in vec3 in_scale;
layout(location = 5) flat in uvec4 in_pose;
layout(location = 6) flat in uint in_object;

layout(location = 0) out uint out_object;

// The rasteriser's depth is the box's entry, nearest the light, and the surface lies at or past it
// (1 is nearest the light): the written depth is never larger, which lets the depth test reject a
// fragment before it marches where the map already holds something nearer the light (the casters
// come nearest the light first).
layout(depth_less) out float gl_FragDepth;

void main() {
  vec3 to_light = frame.light_dir.xyz;
  // The light's direction in box coordinates: box to world is rotation * scale * box size, so a
  // step of l_box in the box is a step of to_light in the world.
  vec3 l_box = rotateByQuat(conjugateQuat(in_rotation), to_light) / in_scale / pack.box_size.xyz;
  // Front faces are drawn (back faces culled): in_box is where the ray from the light enters the
  // box, and it leaves on the far side.
  float t_exit = boxExitT(in_box, -l_box);
  vec3 exit_box = in_box - t_exit * l_box;
  vec3 exit_world = in_world - t_exit * to_light;
  vec3 box_world = pack.box_size.xyz * abs(in_scale);
  // The texel search's pixel bound, for a map texel: the search measures a pixel's footprint as
  // pixel angle times the distance from its eye, so the segment starts at an eye one world unit
  // before the entry, and the light's frame carries the map's texel size as its pixel angle
  // (runtime/shadow_pass.cpp). The search begins at the box entry all the same.
  vec3 eye_box = in_box + l_box;
  vec3 eye_world = in_world + to_light;
  ImpostorHit hit = searchVolume(eye_box, exit_box, 0.0, kLinearSteps, frame.viewport.w, box_world,
                                 animationTile(in_pose, gl_FragCoord.xy), wholeSpan());
  if (!hit.hit) discard;
  vec4 clip = frame.view_proj * vec4(mix(eye_world, exit_world, hit.t), 1.0);
  gl_FragDepth = clip.z;
  out_object = in_object;
}
