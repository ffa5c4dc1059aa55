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
layout(local_size_x = BC_TILE_PIXELS * BC_TILE_PIXELS) in;

layout(std430, set = 0, binding = BC_BINDING_INSTANCES) readonly buffer InstanceBlock { InstanceData instances[]; };
// From span.z on, the bins (runtime/tiled_instances.h): per instance a ray record of four vec4,
// the eye in box coordinates (w: the instance) and the rows of the map from a view-space direction
// to box coordinates; per tile (span.x.. for span.y tiles) three words, its tile (x | y << 16) and
// its entries' range; per entry four words: its instance's ray record, the nearest a hit on it can
// be (reversed-Z depth bits; a list runs from the nearest), and the pixels it may cover
// (x0 | x1 << 16, y0 | y1 << 16, inclusive).
layout(std430, set = 0, binding = BC_BINDING_DRAW_ORDER) readonly buffer DrawOrderBlock { uint draw_order[]; };
// The ray records, which start on a vec4 of the same buffer, as vectors: lavapipe loads a vec4 in
// one go where it takes each uint of a record on its own.
layout(std430, set = 0, binding = BC_BINDING_DRAW_ORDER) readonly buffer RayRecordBlock { vec4 ray_records[]; };
layout(std430, set = 0, binding = BC_BINDING_NEAREST_HIT) buffer NearestBlock { uint64_t nearest[]; };

// Workgroups per row of the dispatch (a dispatch's x is limited; rows take the rest).
const uint kGroupsPerRow = BC_COMPUTE_GROUPS_PER_ROW;

void main() {
  uint slot = gl_WorkGroupID.y * kGroupsPerRow + gl_WorkGroupID.x;
  if (slot >= span.y) return;
  uint record = span.z + span.x + 3u * slot;
  uint tile = draw_order[record];
  // lavapipe runs eight consecutive invocations as one vector: each takes a 4 x 2 block of the
  // tile, whose pixels more often see the same instances than a row of 8 (this split is for
  // BC_TILE_PIXELS = 8).
  uint lane = gl_LocalInvocationIndex & 7u, block = gl_LocalInvocationIndex >> 3;
  ivec2 in_tile = ivec2((block & 1u) * 4u + (lane & 3u), (block >> 1) * 2u + (lane >> 2));
  ivec2 xy = ivec2(tile & 0xffffu, tile >> 16) * BC_TILE_PIXELS + in_tile;
  if (any(greaterThanEqual(xy, ivec2(frame.viewport.xy)))) return;
  uint begin = span.z + draw_order[record + 1u], end = span.z + draw_order[record + 2u];
  uint pixel = uint(xy.y) * uint(frame.viewport.x) + uint(xy.x);
  // The nearest hit so far: a mesh's, a box's, or an earlier pack's.
  float nearest_depth = uintBitsToFloat(uint(nearest[pixel] >> 32));

  // The pixel centre's ray (the projection is symmetric: clip x = proj[0][0] x_view, y likewise),
  // in view space (where a point's view depth is its s along dir_view) and in world space.
  vec3 eye = frame.eye_world.xyz;
  mat3 view_to_world = transpose(mat3(frame.view));
  vec2 ndc = (vec2(xy) + 0.5) / frame.viewport.xy * 2.0 - 1.0;
  vec3 dir_view = vec3(ndc.x / frame.proj[0][0], ndc.y / frame.proj[1][1], -1.0);
  vec3 dir = view_to_world * dir_view;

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
    uint entry = 0u;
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
      uint at = (span.z + draw_order[e]) >> 2;
      vec3 eye_box = ray_records[at].xyz;
      vec3 d_box = vec3(dot(ray_records[at + 1u].xyz, dir_view), dot(ray_records[at + 2u].xyz, dir_view),
                        dot(ray_records[at + 3u].xyz, dir_view));
      // The volume's sphere first (half the rays that reach this far miss it): a ray that misses
      // it, or meets it only behind the hit in hand (its view depth is s), cannot win.
      vec2 sphere = volumeSphereSpan(eye_box, d_box);
      if (!(sphere.x <= sphere.y) || nearest_depth * sphere.x > frame.viewport.z) continue;
      // The slab test (boxEntryT, boxExitT) with one division per axis; an axis the ray runs
      // parallel to does not bound it.
      bvec3 parallel = lessThanEqual(abs(d_box), vec3(kParallelEpsilon));
      vec3 inv = 1.0 / mix(d_box, vec3(1.0), parallel);
      vec3 s0 = mix(-eye_box * inv, vec3(-3.0e38), parallel), s1 = mix(s0 + inv, vec3(3.0e38), parallel);
      float s_in = max(max(max(min(s0.x, s1.x), min(s0.y, s1.y)), min(s0.z, s1.z)), 0.0);
      float s_out = min(min(max(s0.x, s1.x), max(s0.y, s1.y)), max(s0.z, s1.z));
      if (!(max(s_in, sphere.x) <= min(s_out, sphere.y))) continue;
      float s_end;
      ray = impostorRayInSphere(eye_box, d_box, eye, dir, s_out, sphere, s_end);
      candidate = liveBeforeNearestFrom(ray, max(s_in / s_end, ray.t_near), nearest_depth);
      entry = e;
    }
    if (!candidate) break;
    // Its instance (scale and animation pose for the march) only now, for a march.
    uint index = floatBitsToUint(ray_records[(span.z + draw_order[entry]) >> 2].w);
    InstanceData candidate_inst = instances[index];
    vec3 scale = candidate_inst.scale_pack.xyz;
    ImpostorHit hit = castImpostor(ray, scale, candidate_inst.pose, vec2(xy));
    if (!hit.hit) continue;
    float depth = depthAt(ray, hit.surface_t);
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
