// NEPTUNE projects (seed 001 §VII-VIII): a world file (.MON) and robots (.UUV, each
// naming its .DYN), converted to Bathyray vehicle, scene and scenario files.
//
// .UUV (Fig. 5):
//   dynamic <F.dyn>       the robot's .DYN (neptune_dyn.h), relative to the .UUV
//   model <F.wrl>, scale  the robot's graphics: not mapped (VehicleSpec has no visual)
//   radius                the robot's bounding sphere: not mapped (Bathyray's contact and
//                         sonars use the scene's geometry)
//   position <x y z roll pitch yaw>  initial pose: x y z in NEPTUNE's world (VRML, y up,
//                         metres; y_up_frame.h), angles in degrees as Fossen's roll,
//                         pitch, yaw of B in NED -> scenario initial_pose_ned
//   sensor <NAME>< x_max beta inc_x inc_z position >  a range sonar -> echo_sounder:
//                         max_range_m = x_max (m), cone_half_angle_rad = beta / 2 (beta
//                         the cone's full aperture in radians, as dynamics_client/vehicles/
//                         uris.yaml reads it), range_resolution_m = inc_x (the step along
//                         the beam, m), mount_body from position (x y z in m in B (FRD),
//                         roll pitch yaw in degrees: pitch -90 looks down body +z);
//                         inc_z (the cone's cross step) is not mapped: rays fill the cone
// .MON (Fig. 7):
//   world< <F.wrl> scale <s> resolution <r> >  the topography: VRML read with Coin3D
//                         (other mesh formats with Assimp, import_mesh.h),
//                         scaled by s, turned to NED, sampled into a grid of r-metre
//                         cells (as NEPTUNE converts it to a bathymetry grid) and written
//                         as terrain/NAME.asc
//   object< <F.wrl> scale radius position >  a scene object: the VRML mesh in NED axes as
//                         meshes/NAME.obj, its scale, the pose from position (as above);
//                         radius (NEPTUNE's sphere of influence) is not mapped
// Thread safety: pure functions (VRML reading is serialised inside).
#pragma once

#include <string>
#include <vector>

#include "bathyray/v1/geometry.pb.h"
#include "bathyray/v1/vehicle.pb.h"
#include "dynamics_client/import/import_report.h"
#include "dynamics_client/import/import_result.h"
#include "dynamics_client/import/neptune_dyn.h"
#include "dynamics_client/mission/imported_run.h"

namespace bathyray {

// Default length of an imported scenario, s (NEPTUNE and SubSim run until stopped).
inline constexpr double kImportedDurationS = 60.0;

struct NeptuneUuv {
  v1::VehicleSpec vehicle;
  v1::Pose initial_pose_ned;
};

// A .UUV with its .DYN. Throws std::runtime_error "FILE:LINE: ..." for malformed files,
// unknown keys and missing or unreadable referenced files.
NeptuneUuv ImportNeptuneUuv(const std::string& path, const NeptuneOptions& options,
                            ImportReport* report);

// A vehicle file for `run`: a .DYN or a .UUV (with its sensors). Notes go to *report.
v1::VehicleSpec ImportNeptuneVehicleFile(const std::string& path, const NeptuneOptions& options,
                                         ImportReport* report);

// paths: folders (every .MON and .UUV in them: a NEPTUNE project) and/or .MON, .UUV and
// .DYN files. At most one .MON; without one the scenario names no scene (the default
// terrain). Throws std::invalid_argument for no robot, two worlds or an unknown file
// kind, std::runtime_error for malformed files.
ImportResult ImportNeptune(const std::vector<std::string>& paths, const NeptuneOptions& options);

// IsNeptunePath and IsNeptuneVehicleFile: dynamics_client/mission/imported_run.h.

// NEPTUNE's 6-vector <x y z roll pitch yaw> as X_WB in NED (see above).
v1::Pose NeptuneWorldPose(const std::vector<double>& xyz_rpy_deg);

}  // namespace bathyray
