#version 460
// One triangle that covers the whole viewport (vertices at clip (-1,-1), (3,-1), (-1,3)): the
// trivial-shader fill-rate ceiling of `boxcast bench fill` (runtime/fill_ceiling.h), and the
// nearest-hit pass's depth update between batches (nearest_depth.frag).
void main() {
  vec2 p = vec2(float((gl_VertexIndex << 1) & 2), float(gl_VertexIndex & 2));
  gl_Position = vec4(p * 2.0 - 1.0, 0.0, 1.0);
}
