// Jerlov water types as per-channel optical coefficients for an RGB camera, and the
// radiance model the water shader (shaders/water.frag) evaluates, in C++ for reference.
//
// Channels: red 600 nm, green 550 nm, blue 475 nm.
// - Kd, the diffuse attenuation of downwelling irradiance, is Jerlov's Table XXVII
//   (Marine Optics, 2nd ed., 1976, p. 135) at those wavelengths.
// - b, the scattering coefficient: b(550) from Gordon & Morel's b_p = 0.30 Chl^0.62 at
//   the chlorophyll levels Solonenko & Mobley (Appl. Opt. 54(17), 2015) assign to the
//   oceanic types (I 0.01, IA 0.05, IB 0.1, II 0.5, III 1.5 mg/m^3), and for the coastal
//   types grown with Kd(550) (sediment-laden water); b(lambda) = b(550) * 550 / lambda.
// - a, absorption, from Gordon's Kd = 1.0395 (a + b_b) for a zenith sun with the
//   Petzold backscatter ratio b_b / b = 0.019, never below pure water (Pope & Fry 1997).
// - c = a + b, the beam attenuation of image-forming light.
//
// The radiance reaching the camera from a surface point at distance d (per channel):
//   E_sun  = E0 exp(-Kd z) (1 + n.up) / 2              (diffuse downwelling, z >= 0 down)
//   E_lamp = I cone(theta) max(0, n.l) exp(-c r) / r^2   (each lamp, r lamp to point)
//   L_s    = rho / pi (E_sun + sum E_lamp)              (Lambertian seabed, albedo rho)
//   L      = L_s exp(-c d) + L_veil + L_lamp_veil
//   L_veil = integral_0^d beta E_d(z_camera + mu t) exp(-c t) dt
//          = beta E_d(z_camera) (1 - exp(-k d)) / k,   k = c + Kd mu,  beta = kVeilFactor b / pi
// with mu the downward (NED z) component of the unit line of sight, so the veil grows
// with distance towards B_inf = beta E_d(z_camera) / c for a horizontal view (Jaffe-
// McGlamery's direct + backscatter split, the sun's in-scatter following the light
// field's depth along the path). L_lamp_veil is single scattering of the lamps' light
// along the line of sight with a constant phase function kLampVeilPhasePerSr,
// integrated numerically in the shader.
// Pixel value DN = 255 * gain * pi * L (linear, clamped, rounded).
//
// Thread safety: pure functions; nothing throws except where stated.
#pragma once

#include <optional>
#include <string_view>

#include <Eigen/Core>

namespace bathyray {

enum class JerlovWater { kI, kIA, kIB, kII, kIII, k1C, k3C, k5C, k7C, k9C };

// "I", "IA", "IB", "II", "III", "1C", "3C", "5C", "7C", "9C" (any letter case); "" is IB.
std::optional<JerlovWater> ParseJerlovWater(std::string_view name);

struct WaterOptics {
  Eigen::Array3d diffuse_attenuation_per_m;  // Kd, (R, G, B)
  Eigen::Array3d absorption_per_m;           // a
  Eigen::Array3d scattering_per_m;           // b
  Eigen::Array3d beam_attenuation_per_m() const { return absorption_per_m + scattering_per_m; }
};

WaterOptics JerlovOptics(JerlovWater type);

// Sun in-scatter at infinite distance as a fraction of (b / c) E_d / pi.
inline constexpr double kVeilFactor = 0.5;
// Phase function value used for lamp light scattered back towards the camera, 1/sr.
inline constexpr double kLampVeilPhasePerSr = 0.005;

// Downwelling irradiance at depth_m (NED z; negative depths count as 0), per channel.
Eigen::Array3d SunIrradiance(const WaterOptics& water, double surface_irradiance,
                             double depth_m);

// beta E_d(z_camera): the sun veil's in-scatter per metre at the camera.
Eigen::Array3d VeilScattering(const WaterOptics& water, double surface_irradiance,
                              double camera_depth_m);

// L_veil over distance_m along a line of sight whose unit direction has NED z component
// down_cosine.
Eigen::Array3d SunVeilRadiance(const WaterOptics& water, double surface_irradiance,
                               double camera_depth_m, double distance_m, double down_cosine);

// L at the camera for a Lambertian point lit by the sun only (no lamps): albedo rho, the
// point's depth and up-cosine n.up, distance d to the camera at camera_depth_m along a
// line of sight with NED z component down_cosine.
Eigen::Array3d SunLitRadiance(const WaterOptics& water, double surface_irradiance,
                              const Eigen::Array3d& albedo, double point_depth_m,
                              double up_cosine, double distance_m, double camera_depth_m,
                              double down_cosine);

}  // namespace bathyray
