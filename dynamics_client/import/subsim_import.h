// SubSim simulations (seed 002 §13.9, Programs 13.5-13.7): the .sub file, the object XML
// of the AUV and of passive objects, and the world XML, read with pugixml and converted
// to Bathyray vehicle, scene and scenario files. Frames: SubSim's world and bodies are
// y-up (gravity (0, -9.81, 0), propeller axis x forward); y_up_frame.h maps both onto
// NED/FRD (north/forward = x, east/starboard = z, down = -y; y = 0 is the surface).
//
// .sub: Docu text -> scenario name; World file -> the world XML; WorldObjects: Submarine
// file -> a vehicle (hdtfile and its Client controller program are not mapped: the
// vehicle gets no commands), WorldObject file -> a scene object; SimulatorSettings
// (Physics noise and speed, View, Visualize) are not mapped.
// World XML: Gravity -> |g| for weight and buoyancy (vertical only); Water density ->
// environment.water_density_kgpm3, linear/angular_viscosity -> the vehicles' linear
// damping (Newton's damping rates, 1/s: D = m c_l for surge/sway/heave, I c_a for
// roll/pitch/yaw); Terrain Origin, Dimensions (width along x -> north, length along z ->
// east, depth: the heightmap's vertical range) and Heightmap -> an ESRI grid with
// elevation = origin.y + depth * count / max_count (black is the floor at origin.y),
// pixel column along x, row along z, the image centred on the Origin's x and z;
// textures, Water Dimensions, Engine and Fog are not mapped.
// Object XML: Origin -> initial position (world y-up); Physics Primitives (Box with
// Position, Dimensions width (x) height (y) depth (z), Mass; Sphere with Radius) merged
// into one rigid body: mass, inertia about the origin, CG and CB (volume centre), W = m g,
// B = rho g V; Sensors: Velocimeter -> velocimeter (S's +x along Axis), PSD and
// EchoSounder -> a one-ray echo_sounder along Axis, Inclinometer, Compass, Gyroscope
// (-> imu); Actuators: Propeller -> affine thruster T = alpha |u| u (Alpha lumped, the
// command u carried over as the thruster command), ImpulseActuator -> a thruster whose
// thrust in N equals its command (lookup table); Noise WhiteNoise strength -> the
// connected sensor's white_noise_stddev (PSD: millimetres as RoBIOS's PSDGet returns);
// Graphics Model (.ms3d etc., through Assimp) -> the mesh of a passive object (with its
// Scale and Origin), not mapped for a vehicle.
// Unknown elements or attributes and bad numbers are errors with file and line.
// Thread safety: pure functions.
#pragma once

#include <string>

#include "dynamics_client/import/import_result.h"
#include "dynamics_client/mission/imported_run.h"

namespace bathyray {

struct SubSimOptions {
  // Rate of imported sensors, Hz (SubSim files give none).
  double sensor_rate_hz = 10.0;
  // Range of PSD and echo-sounder sensors, m (not in the files).
  double psd_max_range_m = 50.0;
};

// Throws std::runtime_error "FILE:LINE: ..." for malformed XML (with pugixml's
// description), unknown elements or attributes, bad numbers, missing required values
// and unreadable referenced files.
ImportResult ImportSubSim(const std::string& sub_path, const SubSimOptions& options = {});

// IsSubSimFile: dynamics_client/mission/imported_run.h.

}  // namespace bathyray
