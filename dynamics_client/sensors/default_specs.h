// The documented default spec of each sensor, used by `dynamics_client render` when no
// --spec is given and as the base a --spec file's fields are merged onto.
#pragma once

#include "bathyray/v1/camera.pb.h"
#include "bathyray/v1/echo_sounder.pb.h"
#include "bathyray/v1/multibeam.pb.h"
#include "bathyray/v1/side_scan.pb.h"

namespace bathyray {

// At the body origin, boresight straight down the body z axis, 3 deg cone half-angle,
// 200 m range, 0.05 m bins, 1024 rays, no noise.
v1::EchoSounderSpec DefaultEchoSounderSpec();

// 400 kHz, SL 210 dB; transducers 0.2 m to port and starboard of the body origin,
// depressed 15 deg; 75 m range, 2048 samples per channel; Gaussian beams 1 deg along,
// 50 deg across; 4 rays per sample; TVG 40log; noise 50 dB; speckle on; 8-bit samples
// over 80..200 dB.
v1::SideScanSpec DefaultSideScanSpec();

// 300 kHz, SL 210 dB; at the body origin looking down the body z axis; 256 equiangular
// beams over 120 deg, 1 x 1 deg Gaussian beams, 16 rays per beam; 100 m range, 0.05 m
// bins; noise 50 dB; TVG off; no water column.
v1::MultibeamSpec DefaultMultibeamSpec();

// 640 x 480 px, 70 deg horizontal field of view, at the body origin looking straight
// down (image x to starboard, image y aft); near 0.1 m, far 50 m; Jerlov IB water, sun
// at the surface irradiance 1; two lamps 0.3 m to port and starboard pointing down,
// 0.6 rad half-angle, intensity 20; gain 1, no noise; PNG.
v1::CameraSpec DefaultCameraSpec();

}  // namespace bathyray
