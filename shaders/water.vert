#version 330 core
// Underwater camera, vertex stage: world (NED) position and normal to clip space of the
// camera's optical frame (see render_server/camera/camera_projection.h), and the sun's
// downwelling irradiance at the vertex (smooth over a triangle, so it is interpolated).
// The renderer defines BACKDROP (0 or 1) after the #version line.

layout(location = 0) in vec3 a_position_W;
layout(location = 1) in vec3 a_normal_W;

uniform mat4 u_clip_from_world;
// Third row of X_CW: z_C (metres along the optical axis) = dot(row, [p_W, 1]).
uniform vec4 u_depth_row;
uniform vec3 u_kd;                 // diffuse attenuation, 1/m
uniform float u_surface_irradiance;

out vec3 v_position_W;
out vec3 v_normal_W;
out float v_depth_m;
out vec3 v_sun_irradiance;

void main() {
#if BACKDROP
  // A full-screen triangle on the far plane; the fragment stage rebuilds the ray.
  vec2 corner = vec2(float((gl_VertexID & 1) << 2) - 1.0, float((gl_VertexID & 2) << 1) - 1.0);
  gl_Position = vec4(corner, 1.0, 1.0);
  v_position_W = vec3(0.0);
  v_normal_W = vec3(0.0, 0.0, -1.0);
  v_depth_m = 0.0;
  v_sun_irradiance = vec3(0.0);
#else
  v_position_W = a_position_W;
  v_normal_W = a_normal_W;
  v_depth_m = dot(u_depth_row, vec4(a_position_W, 1.0));
  v_sun_irradiance = u_surface_irradiance * exp(-u_kd * max(a_position_W.z, 0.0));
  gl_Position = u_clip_from_world * vec4(a_position_W, 1.0);
#endif
}
