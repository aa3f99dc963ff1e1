// The camera's physical exposure model (CameraSpec.exposure, see camera.proto): metering
// of the linear frame (pi L per channel, as the water shader's LINEAR_OUTPUT writes it)
// into an exposure time and gain, then photo-electrons with shot and read noise, full
// well, gain, a 16-bit ADC and gamma encoding to 8 bits.
//
// Units: x = pi L (surface_irradiance units); sensor-plane irradiance E = x / (4 N^2);
// electrons = E t responsivity_e; signal = electrons gain / full_well_e, full scale 1.
// So the signal is s x with s = t gain responsivity_e / (4 N^2 full_well_e).
//
// Auto-exposure: a log histogram of the frame (1/8-octave bins) gives, for any s, the mean
// of the encoded frame (noise-free) and the fraction of pixels whose brightest channel
// clips; s is the largest value with encoded mean <= target_mean and clipped fraction
// <= clip_fraction (at 0.95 of full scale, a margin for shot noise), then split into the
// exposure time (up to max_exposure_time_s, at unit gain) and gain (up to max_gain).
//
// Thread safety: pure, deterministic (same frame and seed, same bytes).
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "render_server/camera/camera_params.h"

namespace bathyray {

struct ExposureSettings {
  double exposure_time_s = 0.0;
  double gain = 1.0;
};

struct ExposureStats {
  double clipped_fraction = 0.0;  // pixels with a channel at 255
  double mean = 0.0;              // over pixels and channels, fraction of full scale
};

// Signal (fraction of full scale) per unit x at these settings.
double SignalPerUnitRadiance(const ExposureParams& p, const ExposureSettings& settings);

// The settings: p's own when manual, metered from linear_rgb (3 floats a pixel) when auto.
ExposureSettings MeterExposure(std::span<const float> linear_rgb, const ExposureParams& p);

// Exposes linear_rgb into rgb (same pixel count, 3 bytes a pixel). lut is scratch for the
// 65536-entry ADC-to-8-bit table, rebuilt when its gamma differs.
struct ExposureScratch {
  double lut_gamma = 0.0;
  std::vector<uint8_t> lut;
};
ExposureStats ExposeFrame(std::span<const float> linear_rgb, const ExposureParams& p,
                          const ExposureSettings& settings, uint64_t seed, std::span<uint8_t> rgb,
                          ExposureScratch* scratch);

}  // namespace bathyray
