// The searches through a texture volume, written once for both representations. GLSL has no
// templates, so this file is one: raycast.h (planar layers) and cube_raycast.h (cube maps) each
// define the representation's interface below and include it, and it defines that
// representation's searches. It has no include guard for that reason, and undefines the interface
// at its end.
//
// Each search runs along a segment a -> b in the representation's search space (planar: layer
// space; cube map: box coordinates) and tests points by the representation's own sample: the layer
// pairs that hold the point and its depth along them (LayerSample). Everything else (the linear
// search, the refinement of its bracket, passing through caps, which surface a hit lies on) is
// the same for both, and is here.
//
// The interface. VS_PARAMS names the volume's parameters, and the macros below use those names.
//   VS_HIT                       the hit type (PlanarHit, CubeHit)
//   VS_NAME(pre, post)           a function name: pre ## Planar ## post, or pre ## Cube ## post
//   VS_TEXTURE                   the layer texture type (LAYER_TEXTURE, LAYER_CUBE)
//   VS_PARAMS, VS_ARGS           the volume: its depth layers, animation tile and (cube) frame
//   VS_SAMPLE(p)                 the LayerSample at search-space point p
//   VS_STEPS(a, b, method, linear_steps, footprint, box_world)
//                                the linear search's sample count on a -> b (the texel method
//                                measures the representation's own resolved cell)
//   VS_DEPTH_CELL                one depth cell of the volume (capPassable's unit)
//   VS_CAP_AT(p_in, p_out, layer)
//                                whether the boundary of `layer` that the bracket p_out (outside)
//                                -> p_in (inside) brackets is a cap; it reads `cap_layers`
//   VS_SKIP_OUTSIDE(a, b, i, n, t, g)
//                                optional: skip the samples after sample i of n that are sure to
//                                be outside (returns the last one skipped, with its t, g)
//   VS_FIRST_SAMPLE(a, b, n, span, t, g)
//                                optional: the first sample that is not sure to be outside, those
//                                outside `span` (below) being sure (0 if none is sure; else t, g
//                                are set at the one before it); without it, the first in the span
//
// `span`, which the searches below take: the part of a -> b (fractions) outside which nothing is
// inside, the volume's sphere (core/volume_sphere.h) where the caller has it, (0, 2) for none. The
// samples outside it are skipped, not moved: the search takes the others where the whole segment
// puts them, to the same hit, bit for bit.

// No hit: what a search returns when the segment a -> b holds no inside point (point = b).
BC_INLINE VS_HIT VS_NAME(no, Hit)(vec3 b) {
  VS_HIT result;
  result.hit = false;
  result.t = 1.0f;
  result.surface_t = 1.0f;
  result.point = b;
  result.layer = 0;
  return result;
}

// The paper's search (Policarpo & Oliveira's relief mapping, as Risser's True Impostors use it):
// linear_steps + 1 samples from a to b, then refine_steps bisections between the last outside and
// the first inside sample. The hit returned is always a sample found inside, so depth written is
// never in empty space. kSearchLinearBinary through the method switch gives exactly this (the same
// samples and decisions); tests hold the two to each other bit for bit.
BC_INLINE VS_HIT VS_NAME(march, Layers)(VS_PARAMS, vec3 a, vec3 b, int linear_steps, int refine_steps) {
  VS_HIT result = VS_NAME(no, Hit)(b);
  float t_out = 0.0f;
  float t_in = -1.0f;
  LayerSample sample_in = noLayerSample();
  for (int i = 0; i <= linear_steps; ++i) {
    float t = float(i) / float(linear_steps);
    LayerSample s = VS_SAMPLE(mix(a, b, t));
    if (insideLayerPairs(s.layers, s.depth)) {
      t_in = t;
      sample_in = s;
      break;
    }
    t_out = t;
  }
  if (t_in < 0.0f) return result;
  if (t_in > 0.0f) {
    for (int k = 0; k < refine_steps; ++k) {
      float t_mid = 0.5f * (t_out + t_in);
      LayerSample s = VS_SAMPLE(mix(a, b, t_mid));
      if (insideLayerPairs(s.layers, s.depth)) {
        t_in = t_mid;
        sample_in = s;
      } else {
        t_out = t_mid;
      }
    }
  }
  result.hit = true;
  result.t = t_in;
  result.surface_t = t_in;
  result.point = mix(a, b, t_in);
  result.layer = hitLayer(sample_in.layers, sample_in.depth);
  return result;
}

// Shrinks the bracket [t_out (margin g_out < 0), t_in (g_in >= 0)] on a -> b by `steps` bisections
// or, with `secant`, ITP steps (bracketStep). Returns the last inside t, with sample_in its sample
// (the hit is always a sample found inside), t_out_end the bracket's outside end and t_surface
// where the surface lies: with `secant`, the bracket's root (bracketRoot); bisection, the paper's
// search, keeps the inside end.
BC_INLINE float VS_NAME(refine, Bracket)(VS_PARAMS, vec3 a, vec3 b, float t_out, float g_out, float t_in,
                                         float g_in, int steps, bool secant, BC_INOUT(LayerSample) sample_in,
                                         BC_OUT(float) t_out_end, BC_OUT(float) t_surface) {
  float len0 = t_in - t_out;
  float radius = len0;
  for (int k = 0; k < steps; ++k) {
    float t_mid = bracketStep(t_out, g_out, t_in, g_in, secant, radius, len0);
    radius *= 0.5f;
    LayerSample s = VS_SAMPLE(mix(a, b, t_mid));
    float g = insideMargin(s.layers, s.depth);
    if (g >= 0.0f) {
      t_in = t_mid;
      g_in = g;
      sample_in = s;
    } else {
      t_out = t_mid;
      g_out = g;
    }
  }
  t_out_end = t_out;
  t_surface = secant ? bracketRoot(t_out, g_out, t_in, g_in) : t_in;
  return t_in;
}

// The first sample of n on a -> b at or after t_sure (those before it are sure to be outside), with
// t_out and g_out set at the one before it (one fetch), as VS_FIRST_SAMPLE: 0 when that is sample 0.
BC_INLINE int VS_NAME(first, SampleFrom)(VS_PARAMS, vec3 a, vec3 b, int n, float t_sure, BC_INOUT(float) t_out,
                                         BC_INOUT(float) g_out) {
  int j = int(ceil(t_sure * float(n))) - 1;  // the last sample before t_sure
  if (j < 1) return 0;
  j = min(j, n);
  t_out = float(j) / float(n);
  LayerSample s = VS_SAMPLE(mix(a, b, t_out));
  g_out = insideMargin(s.layers, s.depth);
  return j + 1;
}

// The search of a volume without caps (every closed mesh): the first sample inside ends the linear
// search, and the refinement runs once after the loop. A GPU runs pixels in SIMD lanes that find
// their brackets at different steps; refined inside the loop (as the search through caps must, to
// go on past a cap), a group of lanes runs the refinement once for every step at which one of them
// stopped (docs/results/fill_reference.md measured 1.3-1.6x on one object, more on the ring).
// kSearchMinMaxSkip has no walk here (only a planar cast walks its pyramid, planar_skip.h): it
// searches as the skip falls back, adaptive secant with kSkipFallbackSteps.
BC_INLINE VS_HIT VS_NAME(march, SearchClosed)(VS_PARAMS, vec3 a, vec3 b, int method, int linear_steps,
                                              int refine_steps, float footprint, vec3 box_world, vec2 span) {
  VS_HIT result = VS_NAME(no, Hit)(b);
  if (method == kSearchMinMaxSkip) {
    method = kSearchAdaptiveSecant;
    linear_steps = kSkipFallbackSteps;
  }
  int n = VS_STEPS(a, b, method, linear_steps, footprint, box_world);
  float t_out = 0.0f;
  float g_out = -1.0f;
  float t_in = -1.0f;
  float g_in = 0.0f;
  LayerSample sample_in = noLayerSample();
#ifdef VS_FIRST_SAMPLE
  int first = VS_FIRST_SAMPLE(a, b, n, span, t_out, g_out);
#else
  int first = VS_NAME(first, SampleFrom)(VS_ARGS, a, b, n, span.x, t_out, g_out);
#endif
  int last = spanLastSample(span, n);
  for (int i = first; i <= last; ++i) {
    float t = float(i) / float(n);
    LayerSample s = VS_SAMPLE(mix(a, b, t));
    float g = insideMargin(s.layers, s.depth);
    if (g >= 0.0f) {
      t_in = t;
      g_in = g;
      sample_in = s;
      break;
    }
    t_out = t;
    g_out = g;
#ifdef VS_SKIP_OUTSIDE
    i = VS_SKIP_OUTSIDE(a, b, i, n, t_out, g_out);
#endif
  }
  if (t_in < 0.0f) return result;
  float t_out_end = t_out;  // unused: a closed volume has no cap to read at the bracket's outside end
  float t_surface = t_in;
  if (t_in > 0.0f)
    t_in = VS_NAME(refine, Bracket)(VS_ARGS, a, b, t_out, g_out, t_in, g_in, refine_steps, searchUsesSecant(method),
                                    sample_in, t_out_end, t_surface);
  result.hit = true;
  result.t = t_in;
  result.surface_t = t_surface;
  result.point = mix(a, b, t_in);
  result.layer = hitLayer(sample_in.layers, sample_in.depth);
  return result;
}

// The linear methods on a -> b: the method's sample count (VS_STEPS), then the refinement between
// the last outside and the first inside sample. `footprint` (world units) and box_world (the box's
// world extent per search-space axis) are the texel method's pixel bound; the other methods ignore
// them. With `caps`, a boundary found on a cap is passed through (raycast.h, "Caps"): the search
// goes on from there for the point where the ray leaves the volume, refined the same way between
// the last inside and the first outside sample, and so on. `from_inside`: a starts just past a cap,
// inside the volume.
BC_INLINE VS_HIT VS_NAME(march, SearchCaps)(VS_PARAMS, VS_TEXTURE cap_layers, bool caps, vec3 a, vec3 b, int method,
                                            int linear_steps, int refine_steps, float footprint, vec3 box_world,
                                            bool from_inside, vec2 span) {
  if (!caps && !from_inside)
    return VS_NAME(march, SearchClosed)(VS_ARGS, a, b, method, linear_steps, refine_steps, footprint, box_world, span);
  VS_HIT result = VS_NAME(no, Hit)(b);
  if (method == kSearchMinMaxSkip) {
    method = kSearchAdaptiveSecant;
    linear_steps = kSkipFallbackSteps;
  }
  int n = VS_STEPS(a, b, method, linear_steps, footprint, box_world);
  bool secant = searchUsesSecant(method);
  bool seek_inside = !from_inside;  // looking for where the ray enters the volume (else leaves it)
  // The previous sample: outside while seeking the volume, inside while leaving it.
  float t_prev = 0.0f;
  float g_prev = -1.0f;
  LayerSample sample_prev = noLayerSample();
  int first = 0;
  if (seek_inside) {
#ifdef VS_FIRST_SAMPLE
    first = VS_FIRST_SAMPLE(a, b, n, span, t_prev, g_prev);
#else
    first = VS_NAME(first, SampleFrom)(VS_ARGS, a, b, n, span.x, t_prev, g_prev);
#endif
  }
  // Past the span nothing is inside: a search seeking the volume finds nothing there, and one
  // leaving it has left by then.
  int last = spanLastSample(span, n);
  for (int i = first; i <= last; ++i) {
    float t = float(i) / float(n);
    LayerSample s = VS_SAMPLE(mix(a, b, t));
    float g = insideMargin(s.layers, s.depth);
    if ((g >= 0.0f) == seek_inside) {
      float t_in = t;
      float t_out = t;  // the bracket's outside end
      float t_surface = t;
      LayerSample sample_in = s;
      if (seek_inside) {
        if (t_in > 0.0f)
          t_in = VS_NAME(refine, Bracket)(VS_ARGS, a, b, t_prev, g_prev, t, g, refine_steps, secant, sample_in, t_out,
                                          t_surface);
      } else if (i > 0) {
        // Leaving: the bracket runs inside -> outside, so it is refined on the segment reversed.
        sample_in = sample_prev;
        float s_out = 0.0f;
        float s_surface = 0.0f;
        t_in = 1.0f - VS_NAME(refine, Bracket)(VS_ARGS, b, a, 1.0f - t, g, 1.0f - t_prev, g_prev, refine_steps,
                                               secant, sample_in, s_out, s_surface);
        t_out = 1.0f - s_out;
        t_surface = 1.0f - s_surface;
      }
      vec3 point = mix(a, b, t_in);
      int layer = hitLayer(sample_in.layers, sample_in.depth);
      // (A segment that starts past a cap and already outside has left a volume too thin to sample.)
      bool passed = !seek_inside && i == 0;
      if (!passed && (!caps || !capPassable(sample_in.layers, layer, VS_DEPTH_CELL) ||
                      !VS_CAP_AT(point, mix(a, b, t_out), layer))) {
        result.hit = true;
        result.t = t_in;
        result.surface_t = t_surface;
        result.point = point;
        result.layer = layer;
        return result;
      }
      seek_inside = !seek_inside;
    }
    t_prev = t;
    g_prev = g;
    sample_prev = s;
#ifdef VS_SKIP_OUTSIDE
    // Only while seeking the volume: the samples skipped are outside, which is what it seeks past.
    if (seek_inside) i = VS_SKIP_OUTSIDE(a, b, i, n, t_prev, g_prev);
#endif
  }
  return result;
}

#undef VS_HIT
#undef VS_NAME
#undef VS_TEXTURE
#undef VS_PARAMS
#undef VS_ARGS
#undef VS_SAMPLE
#undef VS_STEPS
#undef VS_DEPTH_CELL
#undef VS_CAP_AT
#ifdef VS_SKIP_OUTSIDE
#undef VS_SKIP_OUTSIDE
#endif
#ifdef VS_FIRST_SAMPLE
#undef VS_FIRST_SAMPLE
#endif
