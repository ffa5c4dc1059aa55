// Empty-space skipping over a planar pack's min/max pyramid (kSearchMinMaxSkip): part of
// raycast.h, which includes it after the planar searches (the skip's fallback is one of them).
// The pyramid's levels, cells and a cell's depth span are in planar_leap.h.
#ifndef BOXCAST_PLANAR_SKIP_H
#define BOXCAST_PLANAR_SKIP_H

// The roots in [0, s_end] of the quadratic c.x + c.y s + c.z s^2, smaller first; a missing root is
// 2 s_end + 1 (past the end). Stable form (no cancellation between -b and the square root).
BC_INLINE vec2 quadraticRoots(vec3 c, float s_end) {
  float none = 2.0f * s_end + 1.0f;
  float r0 = none;
  float r1 = none;
  if (abs(c.z) <= 1e-7f * (abs(c.y) + abs(c.x))) {
    if (abs(c.y) > 1e-30f) r0 = -c.x / c.y;
  } else {
    float disc = c.y * c.y - 4.0f * c.z * c.x;
    if (disc >= 0.0f) {
      float q = -0.5f * (c.y + (c.y >= 0.0f ? sqrt(disc) : -sqrt(disc)));
      r0 = q / c.z;
      r1 = abs(q) > 1e-30f ? c.x / q : none;
    }
  }
  if (!(r0 >= 0.0f && r0 <= s_end)) r0 = none;
  if (!(r1 >= 0.0f && r1 <= s_end)) r1 = none;
  return vec2(min(r0, r1), max(r0, r1));
}

BC_INLINE float evalQuadratic(vec3 c, float s) { return c.x + s * (c.y + s * c.z); }

// Along a ray inside one bilinear cell, a bilinearly filtered value is a quadratic in the ray
// parameter. With f = (fx, fy) the cell-local sample position at s = 0 and q its rate per unit s:
// v(s) = v00 (1-fx)(1-fy) + v10 fx (1-fy) + v01 (1-fx) fy + v11 fx fy.
BC_INLINE vec3 bilinearAlongRay(float v00, float v10, float v01, float v11, vec2 f, vec2 q) {
  float b = v10 - v00;
  float c = v01 - v00;
  float d = v00 - v10 - v01 + v11;
  return vec3(v00 + b * f.x + c * f.y + d * f.x * f.y, b * q.x + c * q.y + d * (f.x * q.y + f.y * q.x),
              d * q.x * q.y);
}

// The exact first point of [0, s_end] (local parameter s = t - t0 of the layer-space ray a -> b)
// inside pair `k` of one bilinear cell, whose four texels are t00..t11: entry e(s) <= z(s) <=
// exit x(s), with e and x the bilinear quadratics and z linear. Inside is bounded by roots of
// z - e and x - z, so the first inside point is the earliest of s = 0 and those roots at which
// both hold (within 1e-6: a root sits on its boundary). Returns s, or a value > s_end; `layer`
// is 2k (entered through the entry surface, or inside from the start) or 2k+1 (the exit surface).
BC_INLINE float firstInsideInCell(vec4 t00, vec4 t10, vec4 t01, vec4 t11, int k, vec2 f, vec2 q, float z0,
                                  float dz, float s_end, BC_OUT(int) layer) {
  int e = 2 * k;
  vec2 p00 = k == 0 ? vec2(t00.x, t00.y) : vec2(t00.z, t00.w);
  vec2 p10 = k == 0 ? vec2(t10.x, t10.y) : vec2(t10.z, t10.w);
  vec2 p01 = k == 0 ? vec2(t01.x, t01.y) : vec2(t01.z, t01.w);
  vec2 p11 = k == 0 ? vec2(t11.x, t11.y) : vec2(t11.z, t11.w);
  vec3 ce = bilinearAlongRay(p00.x, p10.x, p01.x, p11.x, f, q);
  vec3 cx = bilinearAlongRay(p00.y, p10.y, p01.y, p11.y, f, q);
  vec3 f1 = vec3(z0, dz, 0.0f) - ce;  // >= 0: past the entry
  vec3 f2 = cx - vec3(z0, dz, 0.0f);  // >= 0: before the exit
  float best = 2.0f * s_end + 1.0f;
  layer = e;
  const float tol = 1e-6f;
  if (evalQuadratic(f1, 0.0f) >= 0.0f && evalQuadratic(f2, 0.0f) >= 0.0f) return 0.0f;
  vec2 r1 = quadraticRoots(f1, s_end);
  vec2 r2 = quadraticRoots(f2, s_end);
  for (int i = 0; i < 4; ++i) {
    float r = i == 0 ? r1.x : (i == 1 ? r1.y : (i == 2 ? r2.x : r2.y));
    if (r > s_end || r >= best) continue;
    if (evalQuadratic(f1, r) >= -tol && evalQuadratic(f2, r) >= -tol) {
      best = r;
      layer = i < 2 ? e : e + 1;
    }
  }
  return best;
}

// The cell of a row lo..hi that x0 + t d is in just after t: by position, then moved past the
// boundary if the ray has reached it by t in the exit-time arithmetic of cellExitT, so rounding at
// a boundary never hands the walk back a cell it has just left.
BC_INLINE int cellAt(float x0, float d, float t, float size, int lo, int hi) {
  int c = clamp(int(floor((x0 + t * d) / size)), lo, hi);
  if (d > 0.0f && c < hi && (float(c + 1) * size - x0) / d <= t) c += 1;
  if (d < 0.0f && c > lo && (float(c) * size - x0) / d <= t) c -= 1;
  return c;
}

// Empty-space skipping over the min/max pyramid (cpu_layer_pyramid.h), after the maximum-mipmap
// traversal of Tevs, Ihrke & Seidel ("Maximum Mipmaps for Fast, Accurate, and Scalable Dynamic
// Height Field Rendering", I3D 2008), generalised to layer pairs with a lower and an upper bound,
// and ending in an exact intersection with the bilinear reconstruction instead of a search.
//
// The ray a -> b is walked cell by cell in bilinear-cell units (x = atlas uv * R - 0.5) from a
// coarse level down. Per cell: the ray's t range inside the cell [t, t_exit], and the part of it
// whose depth lies in either pair's bound (depthSpan). None: the cell holds no inside point
// (exactly, see cpu_layer_pyramid.h), so the walk steps into the neighbour it exits into and goes
// up a level. Some: t moves to where that part starts and the walk goes down a level. In a level-1
// cell (2 x 2 bilinear cells) the candidate part is crossed bilinear cell by bilinear cell, and in
// each the first inside point is solved for exactly (firstInsideInCell): a ray never steps over
// an interval, however thin, and its hit is on the reconstructed surface to float precision.
//
// `steps` caps the walk (one pyramid fetch or one bilinear cell a step); a ray that runs out, or a
// pyramid without level 1 (an odd resolution), marches the rest of the ray with adaptive secant,
// kSkipFallbackSteps steps (adaptive) and `refine_steps` ITP steps. A camera inside the solid
// gets t = 0.
BC_INLINE PlanarHit marchPlanarSkip(LAYER_TEXTURE depth_layers, LAYER_PYRAMID pyramid, vec4 tile,
                                    vec3 a, vec3 b, int steps, int refine_steps) {
  PlanarHit result = noPlanarHit(b);
  int top = pyramidLevels(pyramid) - 1;
  float t = 0.0f;
  if (top >= 1) {
    ivec2 res0 = pyramidSize(pyramid, 0);
    vec2 xa;
    vec2 dx;
    cellRay(tile, a, b, res0, xa, dx);
    float za = a.z;
    float dz = b.z - a.z;
    // Start where cells are about as large as the ray's travel across the image.
    float travel = max(abs(dx.x), abs(dx.y));
    int level = pyramidLevelSpanning(travel, top);
    ivec2 n = levelSize(res0, level);
    float size = float(1 << level);
    ivec2 cell = clamp(ivec2(floor(xa / size)), ivec2(0), n - ivec2(1));
    // One loop, each pass a walk step and/or one bilinear cell: on a SIMD machine every lane runs
    // each pass's code, so a nested cell loop would cost the worst lane's count twice over.
    bool fine = false;             // crossing the bilinear cells of a level-1 cell
    float tc = 0.0f;               // ... from here
    float t_stop = 0.0f;           // ... to here (end of its candidate part)
    ivec2 bc = ivec2(0);           // ... now in this bilinear cell
    ivec2 lo = ivec2(0);           // ... of these (lo..hi per axis)
    ivec2 hi = ivec2(0);
    float cell_exit = 1.0f;        // where the ray leaves the level-1 cell, and through which axis
    int cell_exit_axis = -1;
    ivec2 last = res0 - ivec2(1);
    int used = 0;
    while (used < steps) {
      ++used;
      float t_exit = cell_exit;
      int exit_axis = cell_exit_axis;
      bool leave = false;
      if (!fine) {
        // Where the ray leaves the cell. The first and last cells of a row reach past the image
        // (the sampler clamps there), so they have no exit on that side.
        float tx = cellExitT(xa.x, dx.x, cell.x, 0, n.x - 1, size, 0.0f);
        float ty = cellExitT(xa.y, dx.y, cell.y, 0, n.y - 1, size, 0.0f);
        exit_axis = min(tx, ty) < 1.0f ? (tx <= ty ? 0 : 1) : -1;
        t_exit = max(min(min(tx, ty), 1.0f), t);
        vec4 bound = fetchPyramidPosed(pyramid, cell, level);
        vec2 s0 = depthSpan(za, dz, bound.x, bound.y, t, t_exit);
        vec2 s1 = depthSpan(za, dz, bound.z, bound.w, t, t_exit);
        bool empty0 = s0.x > s0.y;
        bool empty1 = s1.x > s1.y;
        leave = empty0 && empty1;
        if (!leave) {
          float t_start = max(t, min(empty0 ? 2.0f : s0.x, empty1 ? 2.0f : s1.x));
          if (level > 1) {
            // Down a level, at the start of the candidate part, into the child the ray is in.
            t = t_start;
            --level;
            size *= 0.5f;
            n = levelSize(res0, level);
            cell = ivec2(cellAt(xa.x, dx.x, t, size, 2 * cell.x, 2 * cell.x + 1),
                         cellAt(xa.y, dx.y, t, size, 2 * cell.y, 2 * cell.y + 1));
            continue;
          }
          // Level 1: cross its bilinear cells from t_start to the candidate part's end. The first
          // bilinear cell of the image reaches back to x = -0.5 (cell -1: texel 0 clamped).
          fine = true;
          t_stop = max(empty0 ? -1.0f : s0.y, empty1 ? -1.0f : s1.y);
          lo = ivec2(cell.x == 0 ? -1 : 2 * cell.x, cell.y == 0 ? -1 : 2 * cell.y);
          hi = 2 * cell + ivec2(1);
          tc = t_start;
          bc = ivec2(cellAt(xa.x, dx.x, tc, 1.0f, lo.x, hi.x), cellAt(xa.y, dx.y, tc, 1.0f, lo.y, hi.y));
          cell_exit = t_exit;
          cell_exit_axis = exit_axis;
        }
      }
      if (fine) {
        float bx = cellExitT(xa.x, dx.x, bc.x, lo.x, hi.x, 1.0f, 0.0f);
        float by = cellExitT(xa.y, dx.y, bc.y, lo.y, hi.y, 1.0f, 0.0f);
        int axis = min(bx, by) < t_stop ? (bx <= by ? 0 : 1) : -1;
        float te = max(min(min(bx, by), t_stop), tc);
        vec4 t00 = fetchLayers(depth_layers, clamp(bc, ivec2(0), last));
        vec4 t10 = fetchLayers(depth_layers, clamp(bc + ivec2(1, 0), ivec2(0), last));
        vec4 t01 = fetchLayers(depth_layers, clamp(bc + ivec2(0, 1), ivec2(0), last));
        vec4 t11 = fetchLayers(depth_layers, clamp(bc + ivec2(1, 1), ivec2(0), last));
        vec2 f = xa + tc * dx - vec2(bc);
        float s_end = te - tc;
        float z0 = za + tc * dz;
        int layer0;
        int layer1;
        float h0 = firstInsideInCell(t00, t10, t01, t11, 0, f, dx, z0, dz, s_end, layer0);
        float h1 = firstInsideInCell(t00, t10, t01, t11, 1, f, dx, z0, dz, s_end, layer1);
        if (min(h0, h1) <= s_end) {
          result.hit = true;
          result.t = tc + min(h0, h1);
          result.surface_t = result.t;  // a root on the reconstructed surface itself
          result.point = mix(a, b, result.t);
          result.layer = h0 <= h1 ? layer0 : layer1;
          return result;
        }
        if (axis >= 0) {
          tc = te;
          if (axis == 0) bc.x += dx.x > 0.0f ? 1 : -1;
          else bc.y += dx.y > 0.0f ? 1 : -1;
          continue;
        }
        // Nothing in this level-1 cell.
        fine = false;
        leave = true;
      }
      if (leave) {
        // Nothing in this cell: into the neighbour the ray exits into, and up a level.
        if (exit_axis < 0) return result;  // the ray ends in this cell
        t = t_exit;
        if (exit_axis == 0) cell.x += dx.x > 0.0f ? 1 : -1;
        else cell.y += dx.y > 0.0f ? 1 : -1;
        if (level < top) {
          ++level;
          size *= 2.0f;
          n = levelSize(res0, level);
          cell = ivec2(cell.x >> 1, cell.y >> 1);
        }
      }
    }
    if (fine) t = tc;  // out of steps among the bilinear cells: march on from there
  }
  // Out of traversal steps (or no pyramid): march the rest of the ray.
  vec3 rest = mix(a, b, t);
  PlanarHit tail = marchPlanarSearchClosed(depth_layers, tile, rest, b, kSearchAdaptiveSecant,
                                     kSkipFallbackSteps, refine_steps, 0.0f, vec3(1.0f), wholeSpan());
  tail.t = t + (1.0f - t) * tail.t;
  tail.surface_t = t + (1.0f - t) * tail.surface_t;
  return tail;
}

#endif
