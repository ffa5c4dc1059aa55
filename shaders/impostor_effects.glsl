// The impostor effects a scene may ask for, each behind its specialization constant (bindings.h,
// BC_SPEC_SELF_SHADOWING.., BC_SPEC_ABSORPTION..). Written once over what each representation
// provides in impostor_common.glsl: its search (searchVolume), its inside test (volumeMarginAt) and
// its cell size (volumeCellsAlong); planar or cube map, 4 or 8 layers, still or animated alike.
// The ground truth they are held to is the ray tracer (raytrace/ray_tracer.cpp).

// ---- self-shadowing --------------------------------------------------------------------------
//
// Policarpo & Oliveira ("Relief Mapping of Non-Height-Field Surface Details", I3D 2006): from the
// hit, a second search through the same volume toward the (directional) light, to where that ray
// leaves the box; if it finds the volume, the hit is in shadow and keeps the ambient term only. A
// soft light searches toward each of its samples (selfShadowVisibility). As
// the ray tracer does, a surface turned away from the light is not searched: it gets no direct light
// anyway. The search starts kShadowOffsetCells depth cells along the light from the surface the
// view's search found (its surface_t): the filtered layers put the surface within a cell or so of
// where the mesh has it, so a search from the hit itself finds its own surface (acne).
// docs/results/effects.md measures the offset. (Not from the inside sample, t: with the default's
// 2 refinement steps that lies up to a texel deeper, and the soft torus's penumbra darkened.)
// The grazing limit of the offset's slope scaling.
const float kShadowGrazingCosine = 0.2;

bool selfShadowed(ImpostorRay r, ImpostorHit h, vec3 n_world, vec3 to_eye, vec4 rotation, vec3 scale,
                  vec3 box_world, vec3 to_light) {
  vec3 n = normalize(n_world);
  if (dot(n, to_eye) < 0.0) n = -n;  // two-sided, as shadeBlinnPhong turns it
  if (dot(n, to_light) <= 0.0) return false;
  vec3 hit_box = mix(r.eye_box, r.back_box, h.surface_t);
  // The light's direction in box coordinates (box to world is rotation * scale * box size).
  vec3 l_box = rotateByQuat(conjugateQuat(rotation), to_light) / scale / pack.box_size.xyz;
  vec3 exit_box = hit_box + boxExitT(hit_box, l_box) * l_box;
  // The offset is a distance off the surface: along a light that grazes the surface it takes a
  // longer way to get there (the slope-scaled bias of shadow maps), up to 1 / kShadowGrazingCosine.
  float offset_cells = kShadowOffsetCells / max(dot(n, to_light), kShadowGrazingCosine);
  float cells = volumeCellsAlong(hit_box, exit_box, h.tile);
  if (cells <= offset_cells) return false;  // the box ends within the offset
  vec3 start_box = mix(hit_box, exit_box, offset_cells / cells);
  // No pixel bound (pixel angle 0): the shadow caster's detail is the bake's, not the screen's.
  return searchVolume(start_box, exit_box, 0.0, kLinearSteps, 0.0, box_world, h.tile, wholeSpan()).hit;
}

// The share of the light that reaches the hit: 0 or 1 for a hard light; for a soft one
// (kShadowSamples directions over its disc, light_disc.h) the share of directions whose search
// meets no volume, as the ray tracer averages its shadow rays over the same directions.
float selfShadowVisibility(ImpostorRay r, ImpostorHit h, vec3 n_world, vec3 to_eye, vec4 rotation, vec3 scale,
                           vec3 box_world) {
  int blocked = 0;
  for (int k = 0; k < kShadowSamples; ++k) {
    vec3 l = lightDiscSample(frame.light_dir.xyz, kLightRadius, k, kShadowSamples);
    blocked += selfShadowed(r, h, n_world, to_eye, rotation, scale, box_world, l) ? 1 : 0;
  }
  return 1.0 - float(blocked) / float(kShadowSamples);
}

// ---- absorption ------------------------------------------------------------------------------
//
// Beer-Lambert over the distance the view ray travels inside the volume. The ray tracer makes a
// pack with a material transparent under `absorption`: the ray goes on straight through (no
// refraction without that effect), every stretch inside absorbs, and what is left sees what lies
// behind, the environment where the ray leaves the scene. So the distance is the sum of the ray's
// inside intervals from the first hit to where it leaves the box, and the light behind is the
// environment (environmentRadiance).
// (This pass is opaque: what lies behind the pack is the environment, not other objects or meshes.)

// The part of the box segment a -> b (a fraction of it) that lies inside the volume: samples a
// depth cell apart at the default step setting (linear_steps per kTexelStepUnit cells, as the
// texel search spaces its own), each step counted inside, outside, or split where the margin's
// straight line between its ends crosses zero.
float insideFraction(vec3 a_box, vec3 b_box, vec4 tile) {
  float cells = volumeCellsAlong(a_box, b_box, tile);
  int n = clamp(int(ceil(cells * float(kLinearSteps) / kTexelStepUnit)), 1, kTexelMaxSamples);
  float dt = 1.0 / float(n);
  float g_prev = volumeMarginAt(a_box, tile);
  float inside = 0.0;
  for (int i = 1; i <= n; ++i) {
    float g = volumeMarginAt(mix(a_box, b_box, float(i) * dt), tile);
    if (g_prev >= 0.0 && g >= 0.0) {
      inside += dt;
    } else if (g_prev >= 0.0 || g >= 0.0) {
      float f = g_prev / (g_prev - g);  // where the step crosses the boundary
      inside += (g_prev >= 0.0 ? f : 1.0 - f) * dt;
    }
    g_prev = g;
  }
  return inside;
}

// What the pixel shows through the volume: the environment along the view ray, times what survives the
// path inside, exp(-coefficient * distance) per channel (raytrace/optics.h, beerLambert: the
// coefficient is the pack's density * (1 - absorption colour), per world unit).
vec3 absorbedSky(ImpostorRay r, ImpostorHit h, vec3 box_world) {
  vec3 d_box = r.back_box - r.eye_box;
  // From the surface the search found (surface_t), where the path inside begins.
  vec3 hit_box = r.eye_box + h.surface_t * d_box;
  // The box exit, not r.back_box: the nearest-hit pass may have cut the segment short.
  vec3 exit_box = r.eye_box + max(boxExitT(r.eye_box, d_box), h.surface_t) * d_box;
  float distance = insideFraction(hit_box, exit_box, h.tile) * length((exit_box - hit_box) * box_world);
  vec3 coefficient = vec3(kAbsorptionR, kAbsorptionG, kAbsorptionB);
  return environmentRadiance(r.back_world - frame.eye_world.xyz) * exp(-coefficient * distance);
}
