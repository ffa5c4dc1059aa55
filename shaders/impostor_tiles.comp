#version 460
// The tiled pass (runtime/tiled_instances.h): instances wholly in front of the near plane and
// larger than the small-instance pass takes are ray-cast here instead of being drawn as boxes. On
// lavapipe a box costs its vertices on one thread and its 12 triangles in setup, and every
// fragment its share of the rasteriser's overhead; a compute pass runs on every core. The CPU
// bins the instances into screen tiles, each tile's list near to far; one workgroup takes one tile
// and one invocation one pixel, which walks the list: slab test, march, and keep the nearest hit.
// Only that hit is shaded, and written once into the nearest-hit buffer, as impostor.frag would
// have left it. Where each instance covers a pixel or two, most of a vector's invocations would
// idle: those go to the small-instance pass (impostor_small.comp), one invocation per instance.
#extension GL_GOOGLE_include_directive : require
#extension GL_EXT_shader_explicit_arithmetic_types_int64 : require
#extension GL_EXT_shader_atomic_int64 : require
#include "impostor_common.glsl"
#include "nearest_word.h"

// A tile of the screen (runtime/tiled_instances.h, kTilePixels), one invocation per pixel.
layout(local_size_x = 64) in;

layout(std430, set = 0, binding = BC_BINDING_INSTANCES) readonly buffer InstanceBlock { InstanceData instances[]; };
// From span.z on, the pack's bins: per tile (span.x.. for span.y tiles) three words, its tile
// (x | y << 16) and its entries' range; per entry four words: the instance, the nearest its box
// can be (reversed-Z depth bits; a list runs from the nearest), and the pixels its box may cover
// (x0 | x1 << 16, y0 | y1 << 16, inclusive).
layout(std430, set = 0, binding = BC_BINDING_DRAW_ORDER) readonly buffer DrawOrderBlock { uint draw_order[]; };
layout(std430, set = 0, binding = BC_BINDING_NEAREST_HIT) buffer NearestBlock { uint64_t nearest[]; };

// Workgroups per row of the dispatch (a dispatch's x is limited; rows take the rest).
const uint kGroupsPerRow = 32768u;

void main() {
  uint slot = gl_WorkGroupID.y * kGroupsPerRow + gl_WorkGroupID.x;
  if (slot >= span.y) return;
  uint record = span.z + span.x + 3u * slot;
  uint tile = draw_order[record];
  // lavapipe runs eight consecutive invocations as one vector: each takes a 4 x 2 block of the
  // tile, whose pixels more often see the same instances than a row of 8.
  uint lane = gl_LocalInvocationIndex & 7u, block = gl_LocalInvocationIndex >> 3;
  ivec2 in_tile = ivec2((block & 1u) * 4u + (lane & 3u), (block >> 1) * 2u + (lane >> 2));
  ivec2 xy = ivec2(tile & 0xffffu, tile >> 16) * 8 + in_tile;
  if (any(greaterThanEqual(xy, ivec2(frame.viewport.xy)))) return;
  uint begin = span.z + draw_order[record + 1u], end = span.z + draw_order[record + 2u];
  uint pixel = uint(xy.y) * uint(frame.viewport.x) + uint(xy.x);
  // The nearest hit so far: a mesh's, a box's, or an earlier pack's.
  float nearest_depth = uintBitsToFloat(uint(nearest[pixel] >> 32));

  // The pixel centre's ray (the projection is symmetric: clip x = proj[0][0] x_view, y likewise).
  vec3 eye = frame.eye_world.xyz;
  mat3 view_to_world = transpose(mat3(frame.view));
  vec2 ndc = (vec2(xy) + 0.5) / frame.viewport.xy * 2.0 - 1.0;
  vec3 dir = view_to_world * vec3(ndc.x / frame.proj[0][0], ndc.y / frame.proj[1][1], -1.0);

  bool found = false;
  uint best_index = 0u;
  ImpostorRay best_ray;
  ImpostorHit best_hit;
  // Two loops, as lavapipe runs a branch's code for the whole vector of invocations whichever
  // take it: the inner one walks this pixel's list to its next candidate (an instance whose box
  // the ray crosses in front of the hit in hand), cheaply; the outer one marches that candidate.
  // Each vector marches as often as its busiest invocation has candidates, not once per entry.
  uint e = begin;
  for (;;) {
    uint index = 0u;
    vec3 scale = vec3(1.0);
    float phase = 0.0;
    ImpostorRay ray;
    bool candidate = false;
    for (; e < end && !candidate; e += 4u) {
      // Nothing from here on can be nearer than the hit in hand.
      if (nearest_depth > uintBitsToFloat(draw_order[e + 1u])) {
        e = end;
        break;
      }
      // The rectangle first: most of a tile's pixels lie outside most of its instances.
      uvec2 rx = uvec2(draw_order[e + 2u] & 0xffffu, draw_order[e + 2u] >> 16);
      uvec2 ry = uvec2(draw_order[e + 3u] & 0xffffu, draw_order[e + 3u] >> 16);
      if (uint(xy.x) < rx.x || uint(xy.x) > rx.y || uint(xy.y) < ry.x || uint(xy.y) > ry.y) continue;
      index = draw_order[e];
      InstanceData inst = instances[index];
      vec3 position = inst.position_phase.xyz;
      scale = inst.scale_pack.xyz;
      phase = inst.position_phase.w;
      vec3 eye_box = worldToBox(eye, position, inst.rotation, scale, pack.box_min.xyz, pack.box_size.xyz);
      vec3 d_box = directionToBox(dir, inst.rotation, scale, pack.box_size.xyz);
      float s_in = boxEntryT(eye_box, d_box), s_out = boxExitT(eye_box, d_box);
      if (!(s_in < s_out)) continue;
      // A ray that misses the volume's sphere, or meets it only behind the hit in hand, cannot win.
      float s_enter;
      if (!volumeSphereEntry(eye_box, d_box, s_in, s_out, s_enter)) continue;
      ray = impostorRay(eye_box, eye_box + s_out * d_box, eye + s_out * dir);
      candidate = liveBeforeNearest(ray, nearest_depth) && nearest_depth <= depthAt(ray, s_enter / s_out);
    }
    if (!candidate) break;
    ImpostorHit hit = castImpostor(ray, scale, phase);
    if (!hit.hit) continue;
    float depth = depthAt(ray, hit.t);
    if (depth <= nearest_depth) continue;
    nearest_depth = depth;
    found = true;
    best_index = index;
    best_ray = ray;
    best_hit = hit;
  }
  if (!found) return;
  InstanceData inst = instances[best_index];
  vec3 color = shadeImpostor(best_ray, best_hit, inst.rotation, inst.scale_pack.xyz, best_index + 1u);
  atomicMax(nearest[pixel], nearestHitWord(nearest_depth, packUnorm4x8(vec4(color, 1.0))));
}
