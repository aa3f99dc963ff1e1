#version 330 core
// Baseline for the camera benchmark: the cheapest transform of the same vertices.

layout(location = 0) in vec3 a_position_W;
layout(location = 1) in vec3 a_normal_W;

uniform mat4 u_clip_from_world;

out float v_shade;

void main() {
  v_shade = abs(a_normal_W.z);
  gl_Position = u_clip_from_world * vec4(a_position_W, 1.0);
}
