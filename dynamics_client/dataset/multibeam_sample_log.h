// The dataset writer of one multibeam in one sample:
//   sensors/NAME.ply                 every valid beam detection of every ping, binary
//                                    little-endian PLY: double x y z (NED metres),
//                                    float intensity_db, uint object_id, uint ping,
//                                    ushort beam, uchar quality
//   sensors/NAME_water_column/NNNNNN.png  per ping, 8-bit, rows = range bins (top =
//                                    near), columns = beams (when the spec asks for
//                                    water_column and output.water_column_images is
//                                    not false)
//   sensors/NAME.json                sidecar: spec, per ping t_s, vehicle and sensor
//                                    poses, valid beams, object ids hit
// and one manifest row.
#pragma once

#include <memory>

#include "bathyray/v1/sensors.pb.h"
#include "dynamics_client/dataset/sample_context.h"
#include "dynamics_client/output/sensor_log.h"

namespace bathyray {

std::unique_ptr<SensorLog> MakeMultibeamSampleLog(const v1::SensorConfig& config,
                                                  const SampleContext& context);

}  // namespace bathyray
