#version 460
// The cheapest fragment a colour target can get: one constant.
layout(location = 0) out vec4 out_color;
void main() { out_color = vec4(1.0, 0.5, 0.25, 1.0); }
