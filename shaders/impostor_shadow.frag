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
layout(location = 5) flat in float in_phase;
layout(location = 6) flat in uint in_object;

layout(location = 0) out uint out_object;

void main() {
  vec3 to_light = frame.light_dir.xyz;
  // The light's direction in box coordinates: box to world is rotation * scale * box size, so a
  // step of l_box in the box is a step of to_light in the world.
  vec3 l_box = rotateByQuat(conjugateQuat(in_rotation), to_light) / in_scale / pack.box_size.xyz;
  float t_entry = boxExitT(in_box, l_box);
  vec3 entry_box = in_box + t_entry * l_box;
  vec3 entry_world = in_world + t_entry * to_light;
  vec3 box_world = pack.box_size.xyz * abs(in_scale);
  // No pixel bound (pixel angle 0): the caster's detail is the bake's, as for self-shadowing.
  ImpostorHit hit = searchVolume(entry_box, in_box, 0.0, kLinearSteps, 0.0, box_world, animationTile(in_phase));
  if (!hit.hit) discard;
  vec4 clip = frame.view_proj * vec4(mix(entry_world, in_world, hit.t), 1.0);
  gl_FragDepth = clip.z;
  out_object = in_object;
}
