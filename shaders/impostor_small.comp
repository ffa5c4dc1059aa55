#version 460
// The small-instance pass (runtime/renderer.h, "small instances"): instances a few pixels across
// are ray-cast here instead of being drawn as boxes. On lavapipe a box costs its vertices on one
// thread and its 12 tiny triangles in setup, for a handful of pixels; a compute pass runs on every
// core. One invocation per instance walks the instance's screen rectangle (the projection of its
// box); each pixel finds its ray's way through the box by slab test and then marches, shades and
// writes the nearest-hit buffer exactly as impostor.frag does. An instance behind the hits already
// in every 8 x 8 tile it covers (shaders/nearest_tiles.comp) is skipped whole, and a pixel whose
// hit is nearer than its box without a ray.
#extension GL_GOOGLE_include_directive : require
#extension GL_EXT_shader_explicit_arithmetic_types_int64 : require
#extension GL_EXT_shader_atomic_int64 : require
// Instances here are at most a few pixels across: no leap over empty space (raycast.h).
#define BC_NO_LEAP 1
#include "impostor_common.glsl"
#include "nearest_word.h"

// One invocation per instance: a workgroup per instance (its pixels as invocations) cost lavapipe
// more in setup than a small instance's pixels cost to march (docs/results/small_instances.md).
layout(local_size_x = 64) in;

layout(std430, set = 0, binding = BC_BINDING_INSTANCES) readonly buffer InstanceBlock { InstanceData instances[]; };
layout(std430, set = 0, binding = BC_BINDING_DRAW_ORDER) readonly buffer DrawOrderBlock { uint draw_order[]; };
layout(std430, set = 0, binding = BC_BINDING_NEAREST_HIT) buffer NearestBlock { uint64_t nearest[]; };

// Workgroups per row of the dispatch (a dispatch's x is limited; rows take the rest).
const uint kGroupsPerRow = BC_COMPUTE_GROUPS_PER_ROW;

void main() {
  uint slot = (gl_WorkGroupID.y * kGroupsPerRow + gl_WorkGroupID.x) * 64u + gl_LocalInvocationIndex;
  if (slot >= span.y) return;
  uint index = draw_order[span.x + slot];
  InstanceData inst = instances[index];
  vec3 position = inst.position_phase.xyz, scale = inst.scale_pack.xyz;
  // The screen rectangle: the box's eight corners projected (the renderer sends here only boxes
  // wholly in front of the near plane, so every w is positive). Every invocation projects them:
  // sharing the work would take a barrier, which costs more on lavapipe than the eight products.
  vec2 lo = vec2(3.0e38), hi = vec2(-3.0e38);
  float box_nearest = 0.0;  // reversed-Z depth of the box's nearest corner
  for (int c = 0; c < 8; ++c) {
    vec3 q = vec3(float(c & 1), float((c >> 1) & 1), float((c >> 2) & 1));
    vec3 world = position + rotateByQuat(inst.rotation, scale * (pack.box_min.xyz + q * pack.box_size.xyz));
    vec4 clip = frame.view_proj * vec4(world, 1.0);
    vec2 pixel = (clip.xy / clip.w * 0.5 + 0.5) * frame.viewport.xy;
    lo = min(lo, pixel);
    hi = max(hi, pixel);
    box_nearest = max(box_nearest, clip.z / clip.w);
  }
  // Pixels whose centre the rectangle may hold (a centre on its edge counts, as it may be the box's).
  ivec2 first = max(ivec2(ceil(lo - 0.5)), ivec2(0));
  ivec2 last = min(ivec2(floor(hi - 0.5)), ivec2(frame.viewport.xy) - 1);
  // Hidden when every tile it covers already holds nearer hits at each of its pixels
  // (shaders/nearest_tiles.comp: after the box and tiled passes, each tile's farthest hit).
  uint pixels = uint(frame.viewport.x) * uint(frame.viewport.y);
  uint tiles_x = (uint(frame.viewport.x) + 7u) / 8u;
  bool hidden = true;
  for (int ty = first.y / 8; ty <= last.y / 8 && hidden; ++ty)
    for (int tx = first.x / 8; tx <= last.x / 8 && hidden; ++tx)
      hidden = uintBitsToFloat(uint(nearest[pixels + uint(ty) * tiles_x + uint(tx)] >> 32)) > box_nearest;
  if (hidden) return;

  vec3 eye = frame.eye_world.xyz;
  vec3 eye_box = worldToBox(eye, position, inst.rotation, scale, pack.box_min.xyz, pack.box_size.xyz);
  // The view's axes in world space (the view is a rotation and a translation).
  mat3 view_to_world = transpose(mat3(frame.view));
  // Two loops, as lavapipe runs a branch's code for the whole vector of invocations whichever take
  // it (impostor_tiles.comp): the inner one walks the rectangle to the next pixel worth a march (its
  // ray crosses the box in front of the pixel's nearest hit), cheaply; the outer one marches and
  // shades it. Each vector marches as often as its busiest invocation has such pixels.
  int x = first.x, y = first.y;
  for (;;) {
    bool candidate = false;
    uint pixel = 0u;
    ImpostorRay ray;
    for (; y <= last.y && !candidate;) {
      pixel = uint(y) * uint(frame.viewport.x) + uint(x);
      float nearest_depth = uintBitsToFloat(uint(nearest[pixel] >> 32));
      // A pixel whose hit is nearer than any of the box needs no ray.
      if (nearest_depth <= box_nearest) {
        // The pixel centre's ray (the projection is symmetric: clip x = proj[0][0] x_view, y likewise).
        vec2 ndc = (vec2(x, y) + 0.5) / frame.viewport.xy * 2.0 - 1.0;
        vec3 dir = view_to_world * vec3(ndc.x / frame.proj[0][0], ndc.y / frame.proj[1][1], -1.0);
        vec3 d_box = directionToBox(dir, inst.rotation, scale, pack.box_size.xyz);
        float s_in = boxEntryT(eye_box, d_box), s_out = boxExitT(eye_box, d_box);
        vec2 sphere = volumeSphereSpan(eye_box, d_box);
        // Through the box and the volume's sphere (core/volume_sphere.h), in front of the hit in
        // hand; the march stays within the sphere.
        if (s_in < s_out && sphere.x <= sphere.y && max(s_in, sphere.x) <= min(s_out, sphere.y)) {
          float s_end;
          ray = impostorRayInSphere(eye_box, d_box, eye, dir, s_out, sphere, s_end);
          candidate = liveBeforeNearestFrom(ray, max(s_in / s_end, ray.t_near), nearest_depth);
        }
      }
      if (++x > last.x) {
        x = first.x;
        ++y;
      }
    }
    if (!candidate) break;
    ImpostorHit hit = castImpostor(ray, scale, inst.pose, vec2(pixel % uint(frame.viewport.x), pixel / uint(frame.viewport.x)));
    if (!hit.hit) continue;
    vec3 color = shadeImpostor(ray, hit, inst.rotation, scale, index + 1u);
    atomicMax(nearest[pixel], nearestHitWord(depthAt(ray, hit.surface_t), packUnorm4x8(vec4(color, 1.0))));
  }
}
