// The `shadows` effect's lookup (BC_SPEC_SHADOWS), shared by impostors (impostor_common.glsl) and
// meshes (mesh.frag): how much of the light reaches a world point past the other objects, from
// the shadow map the renderer draws first along the light (runtime/shadow_pass.h). Each texel of
// the map holds the depth of the surface nearest the light and which object that surface belongs
// to. A texel occludes a receiver only if it belongs to another object, as the ray tracer's
// `shadows` casts shadows onto other objects only (an object's shadow on itself is
// `self-shadowing`, searched through its own volume). So no surface can shadow itself, which is
// where the acne of a shadow map comes from; the small bias left is for the receiver's own
// filtering, and it is what keeps a contact shadow attached (no peter-panning).
//
// Filtering (percentage-closer filtering, Reeves et al. 1987): the 4x4 texels about the point, each
// compared and weighted as a 3x3 box filter slid bilinearly, so the shadow's edge is a ramp about
// a texel and a half wide and moves smoothly with the point. Four gathers fetch them.
//
// Needs `frame` (FrameUniforms) declared before it.
layout(set = 0, binding = BC_BINDING_SHADOW_DEPTH) uniform sampler2D shadow_depth;
layout(set = 0, binding = BC_BINDING_SHADOW_OBJECTS) uniform usampler2D shadow_objects;

// The share of the light that reaches `world` (a point of `object`'s surface with normal
// `normal`, any length and side): 1 outside the map.
float shadowMapVisibility(vec3 world, vec3 normal, uint object) {
  if (frame.shadow_map.x <= 0.0) return 1.0;  // nothing in view to receive: no map this frame
  vec3 to_light = frame.light_dir.xyz;
  vec3 n = normalize(normal);
  if (dot(n, to_light) < 0.0) n = -n;
  // Normal offset (Holbein): the point moves off its surface by about a texel, further where the
  // light grazes it, so the texels it compares with lie on its own side of any contact.
  float cos_l = clamp(dot(n, to_light), 0.0, 1.0);
  vec3 p = world + n * (frame.shadow_map.z * sqrt(1.0 - cos_l * cos_l));
  vec4 clip = frame.light_view_proj * vec4(p, 1.0);
  vec2 uv = clip.xy * 0.5 + 0.5;
  float depth = clip.z + frame.shadow_map.y;
  float size = frame.shadow_map.x;
  vec2 texel = uv * size - 0.5;
  vec2 base = floor(texel);
  vec2 f = texel - base;
  // Weights of texel columns (and rows) base-1 .. base+2.
  vec4 wx = vec4(1.0 - f.x, 1.0, 1.0, f.x), wy = vec4(1.0 - f.y, 1.0, 1.0, f.y);
  float blocked = 0.0;
  // The 4x4 texels as four gathers of 2x2 (a gather's components are, from its top left texel,
  // (0,1) (1,1) (1,0) (0,0)); the sampler clamps at the map's edge, where the receivers' square
  // keeps a margin of empty texels.
  for (int j = 0; j < 4; j += 2)
    for (int i = 0; i < 4; i += 2) {
      vec2 at = (base + vec2(i, j)) / size;  // the shared corner of texels base-1+(i,j) .. base+(i,j)
      vec4 z = textureGather(shadow_depth, at, 0);
      uvec4 o = textureGather(shadow_objects, at, 0);
      vec4 w = vec4(wx[i] * wy[j + 1], wx[i + 1] * wy[j + 1], wx[i + 1] * wy[j], wx[i] * wy[j]);
      bvec4 occludes = bvec4(z.x > depth && o.x != object, z.y > depth && o.y != object,
                             z.z > depth && o.z != object, z.w > depth && o.w != object);
      blocked += dot(w, vec4(occludes));
    }
  return 1.0 - blocked / 9.0;
}
