#version 330 core
// Baseline for the camera benchmark: a constant colour scaled by the normal's tilt.

in float v_shade;

layout(location = 0) out vec4 o_color;

void main() {
  o_color = vec4(vec3(v_shade), 1.0);
}
