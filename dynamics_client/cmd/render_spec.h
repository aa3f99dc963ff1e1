// The sensor spec `dynamics_client render` sends: the documented default spec of the
// sensor kind (dynamics_client/sensors/default_specs.h), or a preset's spec when one is
// given (sensor_presets.h; its kind must be the resolver's), with a spec file's fields
// merged over it. `dynamics_client spec` writes the same spec for other clients (the Python
// package), so one rule decides what a spec file means.
// Thread safety: pure functions (they read the file).
#pragma once

#include <string>

#include "bathyray/v1/camera.pb.h"
#include "bathyray/v1/echo_sounder.pb.h"
#include "bathyray/v1/imaging_sonar.pb.h"
#include "bathyray/v1/multibeam.pb.h"
#include "bathyray/v1/sensors.pb.h"
#include "bathyray/v1/side_scan.pb.h"

namespace bathyray {

// Throws std::invalid_argument naming --sensor when kind is not echo, sss, mbes, camera,
// fls, msis or profiler.
void CheckRenderSensorKind(const std::string& kind);

// spec_path "" is the default alone. Errors in the file name the file, line and field
// (std::invalid_argument).
v1::EchoSounderSpec ResolveEchoSounderSpec(const std::string& spec_path,
                                           const v1::SensorConfig* preset = nullptr);
// truth: set ground_truth (render --truth).
v1::SideScanSpec ResolveSideScanSpec(const std::string& spec_path, bool truth,
                                     const v1::SensorConfig* preset = nullptr);
v1::MultibeamSpec ResolveMultibeamSpec(const std::string& spec_path,
                                       const v1::SensorConfig* preset = nullptr);
// truth: per-cell truth (render --truth).
v1::ImagingSonarSpec ResolveFlsSpec(const std::string& spec_path, bool truth,
                                    const v1::SensorConfig* preset = nullptr);
// kind msis or profiler.
v1::ScanningSonarSpec ResolveScanningSonarSpec(const std::string& kind, const std::string& spec_path,
                                               const v1::SensorConfig* preset = nullptr);
// Lamps listed in the file replace the default pair instead of adding to it.
v1::CameraSpec ResolveCameraSpec(const std::string& spec_path);

// A preset (presets/NAME.yaml) that `render` and `spec` can use: throws
// std::invalid_argument naming --preset for a kind the client samples itself (IMU, DVL, ...)
// or, when sensor is not empty, for a preset of another kind than --sensor.
v1::SensorConfig LoadRenderPreset(const std::string& name, const std::string& sensor);
// The --sensor word of a renderable preset's kind (echo, sss, mbes, fls, msis, profiler).
std::string RenderSensorOf(const v1::SensorConfig& preset);

// `dynamics_client spec`: the resolved spec of that kind (a preset's spec in place of the
// default when preset is set), serialized (binary protobuf) when out_path ends in .pb or
// .binpb, else as JSON (proto field names). Throws like the above, std::runtime_error
// when out_path cannot be written.
void WriteResolvedSpec(const std::string& kind, const std::string& spec_path, bool truth,
                       const std::string& out_path, const v1::SensorConfig* preset = nullptr);

}  // namespace bathyray
