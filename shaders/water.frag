#version 330 core
// Underwater camera, fragment stage: the Jerlov water model of
// render_server/camera/jerlov_water.h per channel (R 600, G 550, B 475 nm):
//   L = rho/pi (E_sun + sum E_lamp) exp(-c d) + sun veil + lamp veil,
// with a procedural seabed texture, exposure gain and cos^4 vignetting.
// Outputs: colour (DN / 255), depth along the optical axis (m), object id.
// The renderer defines LAMP_COUNT (0..8), VIGNETTING (0/1), BACKDROP (0/1) and
// LINEAR_OUTPUT (0/1: unclamped u_gain L into a float target, exposed on the CPU) and
// SHADOWS (0/1: each lamp's light passes its shadow map, a depth texture array layer
// rendered from the lamp) and SEABED_DETAIL (0/1: per-material fine albedo and relief)
// after the #version line: llvmpipe pays for every uniform-controlled branch, so features are
// compiled in or out.

in vec3 v_position_W;
in vec3 v_normal_W;
in float v_depth_m;
in vec3 v_sun_irradiance;

const float kPi = 3.14159265;
const int kVeilSteps = 8;

uniform vec3 u_camera_W;        // optical centre, NED metres
uniform vec3 u_kd;              // diffuse attenuation, 1/m
uniform vec3 u_c;               // beam attenuation, 1/m
uniform vec3 u_veil;            // beta E_d(z_camera): sun in-scatter per metre at the camera
uniform float u_gain;           // exposure gain * pi (radiance -> full scale)
uniform vec3 u_albedo;
uniform float u_texture_contrast;
uniform uint u_object_id;
uniform float u_far_m;
uniform vec3 u_axis_W;          // optical axis in W
// Backdrop: ray direction in W of pixel (x_ndc, y_ndc) = u_ray_W * vec3(x, y, 1).
uniform mat3 u_ray_W;
uniform vec2 u_viewport_px;

#if LAMP_COUNT > 0
uniform vec3 u_lamp_veil_coef;  // b * phase, 1/(m sr)
uniform vec3 u_lamp_position_W[LAMP_COUNT];
uniform vec3 u_lamp_axis_W[LAMP_COUNT];
uniform float u_lamp_cos_outer[LAMP_COUNT];
uniform float u_lamp_cos_inner[LAMP_COUNT];
uniform float u_lamp_intensity[LAMP_COUNT];
#endif
#if SEABED_DETAIL
uniform int u_material;  // SeabedMaterial: 0 mud, 1 sand, 2 gravel, 3 rock, 4 object
#endif
#if SHADOWS
uniform mat4 u_lamp_clip_from_world[LAMP_COUNT];
uniform float u_lamp_shadow_offset[LAMP_COUNT];  // normal offset per metre from the lamp
uniform sampler2DArrayShadow u_shadow_map;
#endif

layout(location = 0) out vec4 o_color;
layout(location = 1) out float o_depth_m;
layout(location = 2) out uint o_object_id;

float Hash(vec2 cell) {
  // Integer hash of the lattice cell, uniform in [-1, 1].
  uvec2 q = uvec2(ivec2(cell) + ivec2(32768));
  uint h = q.x * 1597334677u ^ q.y * 3812015801u;
  h = (h ^ (h >> 15)) * 2246822519u;
  h ^= h >> 13;
  return float(h & 0xFFFFu) / 32767.5 - 1.0;
}

float ValueNoise(vec2 p) {
  vec2 i = floor(p);
  vec2 f = p - i;
  vec2 s = f * f * (3.0 - 2.0 * f);
  float a = Hash(i), b = Hash(i + vec2(1, 0)), c = Hash(i + vec2(0, 1)), d = Hash(i + vec2(1, 1));
  return mix(mix(a, b, s.x), mix(c, d, s.x), s.y);
}

#if SEABED_DETAIL
// Value noise and its gradient with respect to p.
vec3 ValueNoiseGrad(vec2 p) {
  vec2 i = floor(p);
  vec2 f = p - i;
  vec2 s = f * f * (3.0 - 2.0 * f);
  vec2 ds = 6.0 * f * (1.0 - f);
  float a = Hash(i), b = Hash(i + vec2(1, 0)), c = Hash(i + vec2(0, 1)), d = Hash(i + vec2(1, 1));
  float k = a - b - c + d;
  return vec3(a + (b - a) * s.x + (c - a) * s.y + k * s.x * s.y,
              ds * vec2(b - a + k * s.y, c - a + k * s.x));
}

// Level of detail: an octave of wavelength_m counts fully over 4 pixels or more and
// fades out by 1 pixel (footprint_m: metres a pixel on the seabed).
float Octave(float wavelength_m, float footprint_m) {
  return smoothstep(1.0, 4.0, wavelength_m / footprint_m);
}

// One octave: adds its albedo modulation and height gradient (metres per metre).
void AddOctave(vec2 p, float wavelength_m, float albedo_amp, float height_m, float footprint_m,
               vec2 offset, inout float albedo, inout vec2 grad) {
  float w = Octave(wavelength_m, footprint_m);
  if (w <= 0.0) return;
  vec3 n = ValueNoiseGrad(p / wavelength_m + offset);
  albedo += w * albedo_amp * n.x;
  grad += w * height_m / wavelength_m * n.yz;
}

// The seabed's detail at p (NED north, east): albedo factor and height gradient.
void SeabedDetail(vec2 p, float footprint_m, out float albedo, out vec2 grad) {
  albedo = 1.0;
  grad = vec2(0.0);
  if (u_material == 1) {
    // Sand: ripples of 12 cm wavelength, crests wandering over metres, lighter crests,
    // grains at 1 and 3 cm.
    float wander = 1.5 * ValueNoise(p * 0.4 + vec2(5.0, 11.0));
    vec2 dir = normalize(vec2(0.8, 0.6));
    float k = 6.2831853 / 0.12;
    float phase = k * dot(p, dir) + 6.0 * wander;
    float w = Octave(0.12, footprint_m);
    albedo += w * 0.10 * sin(phase);
    grad += w * 0.012 * k * cos(phase) * dir;
    AddOctave(p, 0.03, 0.18, 0.002, footprint_m, vec2(3.0, 7.0), albedo, grad);
    AddOctave(p, 0.01, 0.22, 0.001, footprint_m, vec2(1.0, 2.0), albedo, grad);
  } else if (u_material == 2) {
    // Gravel: pebbles of 2-6 cm, light and dark.
    AddOctave(p, 0.06, 0.35, 0.015, footprint_m, vec2(4.0, 1.0), albedo, grad);
    AddOctave(p, 0.02, 0.30, 0.006, footprint_m, vec2(9.0, 3.0), albedo, grad);
    AddOctave(p, 0.008, 0.15, 0.002, footprint_m, vec2(2.0, 8.0), albedo, grad);
  } else if (u_material == 3) {
    // Rock: slabs and knobs from metres to centimetres.
    AddOctave(p, 0.8, 0.25, 0.12, footprint_m, vec2(6.0, 2.0), albedo, grad);
    AddOctave(p, 0.25, 0.20, 0.04, footprint_m, vec2(1.0, 9.0), albedo, grad);
    AddOctave(p, 0.06, 0.15, 0.008, footprint_m, vec2(7.0, 5.0), albedo, grad);
    AddOctave(p, 0.015, 0.10, 0.002, footprint_m, vec2(3.0, 3.0), albedo, grad);
  } else if (u_material == 0) {
    // Mud: soft blotches, burrows and a faint fine speckle.
    AddOctave(p, 0.5, 0.12, 0.01, footprint_m, vec2(2.0, 6.0), albedo, grad);
    AddOctave(p, 0.08, 0.10, 0.004, footprint_m, vec2(8.0, 4.0), albedo, grad);
    AddOctave(p, 0.02, 0.06, 0.0005, footprint_m, vec2(5.0, 9.0), albedo, grad);
  }
}
#endif

// The sun's in-scatter over d metres along dir_W, the light field falling with depth.
vec3 SunVeil(vec3 dir_W, float d) {
  vec3 k = max(u_c + u_kd * dir_W.z, vec3(1e-4));
  return u_veil * (1.0 - exp(-k * d)) / k;
}

#if LAMP_COUNT > 0
float LampCone(int i, vec3 from_lamp_unit) {
  float cos_angle = dot(from_lamp_unit, u_lamp_axis_W[i]);
  return smoothstep(u_lamp_cos_outer[i], u_lamp_cos_inner[i], cos_angle);
}

#if SHADOWS
// 1 where lamp i sees p_W (2 x 2 filtered), 0 in its shadow; 1 outside its map.
float LampLit(int i, vec3 p_W) {
  vec4 q = u_lamp_clip_from_world[i] * vec4(p_W, 1.0);
  if (q.w <= 0.0) return 1.0;
  vec3 s = q.xyz / q.w * 0.5 + 0.5;
  if (any(lessThan(s, vec3(0.0))) || any(greaterThan(s, vec3(1.0)))) return 1.0;
  return texture(u_shadow_map, vec4(s.xy, float(i), s.z));
}
#endif

// Single scattering of the lamps' light along the line of sight over [0, d] metres.
// Midpoint rule in s = sqrt(t / d): samples crowd near the camera, where lamps mounted
// beside it put most of the in-scattered light.
vec3 LampVeil(vec3 dir_W, float d) {
  vec3 veil = vec3(0.0);
  for (int i = 0; i < LAMP_COUNT; ++i) {
    for (int k = 0; k < kVeilSteps; ++k) {
      float s = (float(k) + 0.5) / float(kVeilSteps);
      float t = d * s * s;
      float dt = 2.0 * d * s / float(kVeilSteps);
      vec3 to_point = u_camera_W + t * dir_W - u_lamp_position_W[i];
      float r2 = max(dot(to_point, to_point), 0.01);
      float r = sqrt(r2);
      float cone = LampCone(i, to_point / r);
      veil += (u_lamp_intensity[i] * cone / r2) * exp(-u_c * (r + t)) * dt;
    }
  }
  return veil * u_lamp_veil_coef;
}
#endif

vec4 Exposed(vec3 radiance) {
#if LINEAR_OUTPUT
  return vec4(u_gain * radiance, 1.0);
#else
  return vec4(clamp(u_gain * radiance, 0.0, 1.0), 1.0);
#endif
}

vec3 Vignette(vec3 radiance, vec3 dir_W) {
#if VIGNETTING
  float cos_off = dot(dir_W, u_axis_W);
  return radiance * (cos_off * cos_off) * (cos_off * cos_off);
#else
  return radiance;
#endif
}

void main() {
#if BACKDROP
  vec2 ndc = 2.0 * gl_FragCoord.xy / u_viewport_px - 1.0;
  vec3 dir_W = normalize(u_ray_W * vec3(ndc, 1.0));
  vec3 radiance = SunVeil(dir_W, u_far_m);
#if LAMP_COUNT > 0
  radiance += LampVeil(dir_W, u_far_m);
#endif
  o_color = Exposed(Vignette(radiance, dir_W));
  o_depth_m = 0.0;
  o_object_id = 65535u;
#else
  vec3 to_camera = u_camera_W - v_position_W;
  float d = length(to_camera);
  vec3 view_W = to_camera / d;
  vec3 n = normalize(v_normal_W);
  if (dot(n, view_W) < 0.0) n = -n;

  vec3 albedo = u_albedo;
  if (u_texture_contrast > 0.0) {
    vec2 p = v_position_W.xy;
    float tex = 0.6 * ValueNoise(p * 4.0) + 0.4 * ValueNoise(p * 0.77 + vec2(17.0, 3.0));
    albedo *= 1.0 + u_texture_contrast * tex;
#if SEABED_DETAIL
    // Nominal strength at the default texture_contrast 0.3; metres a pixel from the
    // screen-space derivatives of the world position.
    float strength = u_texture_contrast / 0.3;
    vec2 footprint = fwidth(p);
    float detail_albedo;
    vec2 grad;
    SeabedDetail(p, max(footprint.x, footprint.y), detail_albedo, grad);
    albedo *= max(1.0 + strength * (detail_albedo - 1.0), 0.05);
    // Height up is -z (NED): the relief tilts the normal by -grad (scaled by the
    // normal's vertical part on slopes).
    n = normalize(n + n.z * strength * vec3(grad, 0.0));
#endif
  }

  // Diffuse downwelling light from above (NED up is -z).
  vec3 e = v_sun_irradiance * (0.5 - 0.5 * n.z);
#if LAMP_COUNT > 0
  for (int i = 0; i < LAMP_COUNT; ++i) {
    vec3 to_point = v_position_W - u_lamp_position_W[i];
    float r2 = max(dot(to_point, to_point), 1e-4);
    float r = sqrt(r2);
    vec3 l = to_point / r;
    float cosine = max(0.0, -dot(n, l));
#if SHADOWS
    if (cosine > 0.0) cosine *= LampLit(i, v_position_W + n * (u_lamp_shadow_offset[i] * r));
#endif
    e += (u_lamp_intensity[i] * LampCone(i, l) * cosine / r2) * exp(-u_c * r);
  }
#endif
  vec3 radiance = albedo / kPi * e * exp(-u_c * d) + SunVeil(-view_W, d);
#if LAMP_COUNT > 0
  radiance += LampVeil(-view_W, d);
#endif
  o_color = Exposed(Vignette(radiance, -view_W));
  o_depth_m = v_depth_m;
  o_object_id = u_object_id;
#endif
}
