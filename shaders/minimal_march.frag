#version 460
// The minimal march of `boxcast bench fill` (runtime/minimal_march.h): the reference the impostor
// shader's cost is held to. Per pixel of a full-screen triangle: the eye ray through one object's
// box (at the origin, unrotated, unscaled), kLinearSteps + 1 samples of its planar depth layers
// (one RGBA16F texture, bilinear) from the box entry to its exit, kRefineSteps bisections between
// the last sample outside and the first inside, and the hit's fraction as the colour. Nothing
// else: no normal or albedo fetch, no shading, no depth output, no cube map, no animation, no
// near-plane or nearest-hit test. What the march alone costs on the device.
layout(constant_id = 0) const int kLinearSteps = 10;
layout(constant_id = 1) const int kRefineSteps = 8;

layout(set = 0, binding = 0) uniform sampler2D depth_layers;
layout(push_constant) uniform MarchBlock {
  mat4 inverse_view_proj;
  vec4 eye;       // xyz world (= model) position of the eye
  vec4 box_min;   // xyz
  vec4 box_size;  // xyz
  ivec4 info;     // x planar bake axis, y viewport width, z viewport height
};

layout(location = 0) out vec4 out_color;

// Box coordinates to layer space (u, v, depth), as shaders/shared/raycast.h's toLayerSpace.
vec3 toLayer(vec3 q) {
  if (info.x == 0) return q.yzx;
  if (info.x == 1) return q.zxy;
  return q;
}

bool inside(vec3 p) {
  vec4 l = textureLod(depth_layers, p.xy, 0.0);
  return (p.z >= l.x && p.z <= l.y) || (p.z >= l.z && p.z <= l.w);
}

void main() {
  vec2 ndc = gl_FragCoord.xy / vec2(info.yz) * 2.0 - 1.0;
  vec4 on_ray = inverse_view_proj * vec4(ndc, 0.5, 1.0);
  vec3 o = (eye.xyz - box_min.xyz) / box_size.xyz;
  vec3 d = (on_ray.xyz / on_ray.w - eye.xyz) / box_size.xyz;
  // Slab test against the unit box; a zero component gives +-inf, which min/max order correctly.
  vec3 inv = 1.0 / d;
  vec3 t_a = (vec3(0.0) - o) * inv, t_b = (vec3(1.0) - o) * inv;
  vec3 t_lo = min(t_a, t_b), t_hi = max(t_a, t_b);
  float t0 = max(max(t_lo.x, t_lo.y), max(t_lo.z, 0.0));
  float t1 = min(t_hi.x, min(t_hi.y, t_hi.z));
  if (t1 <= t0) discard;
  vec3 a = toLayer(o + t0 * d), b = toLayer(o + t1 * d);
  float t_out = 0.0;
  for (int i = 0; i <= kLinearSteps; ++i) {
    float t = float(i) / float(kLinearSteps);
    if (inside(mix(a, b, t))) {
      float t_in = t;
      for (int k = 0; k < kRefineSteps && i > 0; ++k) {
        float t_mid = 0.5 * (t_out + t_in);
        if (inside(mix(a, b, t_mid))) t_in = t_mid; else t_out = t_mid;
      }
      out_color = vec4(vec3(t_in), 1.0);
      return;
    }
    t_out = t;
  }
  discard;
}
