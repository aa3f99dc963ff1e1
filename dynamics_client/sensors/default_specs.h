// The documented default spec of each sensor, used by `dynamics_client render` when no
// --spec is given and as the base a --spec file's fields are merged onto.
#pragma once

#include "bathyray/v1/camera.pb.h"
#include "bathyray/v1/echo_sounder.pb.h"
#include "bathyray/v1/imaging_sonar.pb.h"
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

// Forward-looking imaging sonar: 900 kHz, SL 200 dB; at the body origin looking ahead,
// tilted down 20 deg; 256 beams over 130 deg, Gaussian beams 1 deg horizontal x 20 deg
// vertical, 64 elevation rays; 50 m in 0.1 m bins (500); noise 40 dB; TVG 40log; speckle
// on; levels shown over 40..160 dB.
v1::ImagingSonarSpec DefaultFlsSpec();

// Mechanically scanned imaging sonar: 750 kHz, SL 200 dB; head axis along body z (the
// head scans the horizontal plane), 0.9 deg steps turning continuously; Gaussian beam
// 2 deg horizontal x 25 deg vertical, level; 50 m in 0.05 m bins; noise 40 dB; TVG 40log;
// speckle on; levels shown over 40..160 dB.
v1::ScanningSonarSpec DefaultMsisSpec();

// Profiling sonar: the MSIS head with a 1 x 1 deg pencil beam, 16 elevation rays.
v1::ScanningSonarSpec DefaultProfilerSpec();

// 640 x 480 px, 70 deg horizontal field of view, at the body origin looking straight
// down (image x to starboard, image y aft); near 0.1 m, far 50 m; Jerlov IB water, sun
// at the surface irradiance 1; two lamps 0.3 m to port and starboard pointing down,
// 0.6 rad half-angle, intensity 20, with lamp shadows; seabed detail; auto-exposure (CameraExposure
// defaults), no added noise; PNG.
v1::CameraSpec DefaultCameraSpec();

}  // namespace bathyray
