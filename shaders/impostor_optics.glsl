// The impostor effects `reflection` and `refraction` (bindings.h BC_SPEC_REFLECTION..): one bounce
// of the ray tracer's optics (raytrace/ray_tracer.cpp, PathTracer), written once over what each
// representation provides in impostor_common.glsl (volumeMarginAt, volumeCellsAlong,
// volumeSurfaceTexel), so planar and cube-map packs, 4 or 8 layers, still or animated alike.
// Where the tracer follows a ray that leaves the volume on to whatever it meets next, the impostor
// looks up the environment: exact for a convex object, one bounce short in a concave one's creases.

// Schlick's reflectance (raytrace/optics.h, schlickReflectance) for the cosine on the optically
// thinner side, at normal incidence f0.
float schlickReflectance(float cos_theta, float f0) {
  float m = 1.0 - clamp(cos_theta, 0.0, 1.0);
  return f0 + (1.0 - f0) * (m * m) * (m * m) * m;
}

// ---- reflection ------------------------------------------------------------------------------
//
// An opaque pack with a material: the environment along the view ray reflected about the
// (two-sided) normal, mixed with the lit colour by Schlick's Fresnel, R sky + (1 - R) lit, as the
// tracer's surface() does for a pack that is not transparent.
vec3 reflectEnvironment(vec3 lit, vec3 n_world, vec3 to_eye) {
  vec3 n = normalize(n_world);
  if (dot(n, to_eye) < 0.0) n = -n;
  float reflectance = schlickReflectance(dot(n, to_eye), kNormalReflectance);
  return reflectance * environmentRadiance(reflect(-to_eye, n)) + (1.0 - reflectance) * lit;
}

// ---- refraction (and a transparent pack's reflection and absorption) --------------------------

// Segments of a path inside the volume that are followed (each ends at an exit, where it leaves or
// is reflected back in); what is still inside after them is lost, as past the tracer's bounce limit
// (TraceSettings::max_bounces, the same count). Fewer left a rough glass mesh's rays trapped by
// total internal reflection black where the tracer lets them out.
const int kInsideSegments = 16;
// A path whose share of the pixel falls below this is not followed (the tracer's kNegligibleWeight:
// less than a tenth of an 8-bit level), so partial reflection inside does not run every segment.
const float kNegligibleWeight = 1e-4;
// Bisections of the bracket [last inside sample, first outside sample] around an exit.
const int kExitRefineSteps = 10;

// A direction between world and box coordinates of an instance (box to world: rotation * scale *
// box size).
vec3 directionToBox(vec3 d_world, vec4 rotation, vec3 scale) {
  return rotateByQuat(conjugateQuat(rotation), d_world) / scale / pack.box_size.xyz;
}

// The volume's outward normal at box point p (box coordinates, any length): against the gradient
// of the inside margin, which is zero on the surface and grows inward, by central differences
// about half a depth cell wide.
vec3 volumeOutwardNormal(vec3 p_box, vec4 tile) {
  float eps = 0.5 * length(vec3(1.0)) / max(volumeCellsAlong(p_box, p_box + vec3(1.0), tile), 1.0);
  vec3 g;
  g.x = volumeMarginAt(p_box + vec3(eps, 0.0, 0.0), tile) - volumeMarginAt(p_box - vec3(eps, 0.0, 0.0), tile);
  g.y = volumeMarginAt(p_box + vec3(0.0, eps, 0.0), tile) - volumeMarginAt(p_box - vec3(0.0, eps, 0.0), tile);
  g.z = volumeMarginAt(p_box + vec3(0.0, 0.0, eps), tile) - volumeMarginAt(p_box - vec3(0.0, 0.0, eps), tile);
  return -g;
}

// Below this cosine between the baked normal at an exit and the margin's gradient there, the baked
// one belongs to another face: a planar bake's rays never meet a face parallel to its axis (a
// cube's sides), whose texels hold the normal of the face they do meet.
const float kNormalAgreement = 0.5;

// The world normal (unit, either side) of the surface at exit point x: the baked normal of the
// layer there, which is the mesh's own where the bake saw the face, else the margin's gradient.
vec3 exitNormal(vec3 x_box, vec4 tile, vec4 rotation, vec3 scale) {
  vec3 baked = normalToWorld(textureLod(layer_normals, volumeSurfaceTexel(x_box, tile), 0.0).xyz * 2.0 - 1.0,
                             rotation, scale);
  vec3 gradient = normalToWorld(volumeOutwardNormal(x_box, tile) / pack.box_size.xyz, rotation, scale);
  return abs(dot(baked, gradient)) >= kNormalAgreement ? baked : gradient;
}

// Where the box segment a -> b first leaves the volume, a inside: the first sample outside, then
// bisection down to the last inside point of the bracket. Returns b when the segment stays inside
// to the box. Samples are a depth cell apart at the default step setting (as insideFraction spaces
// them), or the view search's resolved part of a pixel (kPixelCellFraction of `footprint`, world;
// 0: no pixel bound) where that is coarser: an instance a few pixels wide would otherwise march its
// whole bake resolution at every bounce.
vec3 volumeExit(vec3 a_box, vec3 b_box, vec4 tile, vec3 box_world, float footprint) {
  float cells = volumeCellsAlong(a_box, b_box, tile);
  if (footprint > 0.0) cells = min(cells, length((b_box - a_box) * box_world) / (kPixelCellFraction * footprint));
  int n = clamp(int(ceil(cells * float(kLinearSteps) / kTexelStepUnit)), 1, kTexelMaxSamples);
  float dt = 1.0 / float(n);
  float t_out = 2.0;
  for (int i = 1; i <= n; ++i) {
    if (volumeMarginAt(mix(a_box, b_box, float(i) * dt), tile) < 0.0) {
      t_out = float(i) * dt;
      break;
    }
  }
  if (t_out > 1.0) return b_box;
  // After the loop, not inside it: lanes that find their exit at different samples then bisect
  // together instead of one after another.
  float t_in = t_out - dt;
  for (int k = 0; k < kExitRefineSteps; ++k) {
    float t_mid = 0.5 * (t_in + t_out);
    if (volumeMarginAt(mix(a_box, b_box, t_mid), tile) >= 0.0) t_in = t_mid;
    else t_out = t_mid;
  }
  return mix(a_box, b_box, t_in);
}

// The colour a transparent pack shows at the view ray's entry hit (the tracer's surface() for an
// entering ray, then inside()): with reflection, the Fresnel split at entry and at every exit;
// with refraction, Snell's law at both (GLSL refract is the tracer's refractDirection), total
// internal reflection sending the ray back in; with absorption, Beer-Lambert over every segment.
// The path inside is one chain: at each exit the part that leaves sees the environment and the
// part reflected goes on inside, so nothing forks.
vec3 transmittedLight(ImpostorRay r, ImpostorHit h, vec3 n_world, vec4 rotation, vec3 scale, vec3 box_world) {
  vec3 d = normalize(r.back_world - frame.eye_world.xyz);
  vec3 n = normalize(n_world);
  if (dot(n, d) > 0.0) n = -n;  // seen from outside, the normal faces the eye
  float reflectance = kReflection ? schlickReflectance(-dot(d, n), kNormalReflectance) : 0.0;
  vec3 color = reflectance * environmentRadiance(reflect(d, n));
  if (kRefraction) {
    vec3 t = refract(d, n, 1.0 / kIor);
    if (dot(t, t) > 0.0) d = normalize(t);  // entering a denser medium never reflects totally
  }
  vec3 coefficient = vec3(kAbsorptionR, kAbsorptionG, kAbsorptionB);
  vec3 weight = vec3(1.0 - reflectance);
  vec3 p_box = mix(r.eye_box, r.back_box, h.t);  // a sample the search found inside
  float footprint = frame.viewport.w * length(mix(frame.eye_world.xyz, r.back_world, h.t) - frame.eye_world.xyz);
  for (int segment = 0; segment < kInsideSegments; ++segment) {
    if (max(weight.r, max(weight.g, weight.b)) < kNegligibleWeight) break;
    vec3 d_box = directionToBox(d, rotation, scale);
    vec3 x_box = volumeExit(p_box, p_box + boxExitT(p_box, d_box) * d_box, h.tile, box_world, footprint);
    if (kAbsorption) weight *= exp(-coefficient * length((x_box - p_box) * box_world));
    // The exit face seen from inside: its normal against d.
    vec3 n_in = exitNormal(x_box, h.tile, rotation, scale);
    if (dot(n_in, d) > 0.0) n_in = -n_in;
    vec3 t = d;
    if (kRefraction) t = refract(d, n_in, kIor);
    p_box = x_box;
    if (dot(t, t) == 0.0) {  // total internal reflection: all of it stays inside
      d = reflect(d, n_in);
      continue;
    }
    t = normalize(t);
    float r_exit = kReflection ? schlickReflectance(-dot(t, n_in), kNormalReflectance) : 0.0;
    color += weight * (1.0 - r_exit) * environmentRadiance(t);
    if (!kReflection) return color;  // all of it left
    weight *= r_exit;
    d = reflect(d, n_in);
  }
  // A path still inside after every segment leaves along its last direction. The tracer absorbs
  // such a path, but it hardly ever has one; the impostor's filtered normals trap paths that the
  // mesh lets out (reflecting totally back and forth at one exit), and shown black they were the
  // largest part of its error on a rough glass mesh (docs/results/effects.md).
  return color + weight * environmentRadiance(d);
}
