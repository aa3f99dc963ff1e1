// The dataset writer of one side-scan sensor in one sample. Per ping it keeps the two
// channels' levels (dB after TVG), the ground-truth object id of every sample (the
// strongest ray's), the quantised levels and the vehicle pose; at the end it writes
//   sensors/NAME_waterfall.png   8- or 16-bit grey, output.side_scan_min/max_db
//   sensors/NAME_mask.png        16-bit object ids (0 seabed, 65535 nothing hit)
//   sensors/NAME_db.npy          float32 dB, pings x (2 x samples)
//   sensors/NAME_waterfall.txt   YOLO labels of the waterfall
//   sensors/NAME.xtf             XTF (output.xtf, default on)
//   sensors/NAME.json            sidecar: spec, layout, pings with poses, objects
// and adds the waterfall and its annotations to the sample's COCO fragment.
//
// Labelling rule (documented in the README): an object is annotated when at least
// min_label_pixels waterfall pixels carry its id. Every object of the world is listed
// in the sidecar with its status: "labelled"; "shadowed" when it lies in the swath
// (slant range <= max_range_m from a transducer on its side, within the along-track
// beam footprint of some ping) but shows too few pixels (hidden by relief or other
// objects, or buried); "out_of_swath" otherwise.
#pragma once

#include <memory>

#include "bathyray/v1/sensors.pb.h"
#include "dynamics_client/dataset/sample_context.h"
#include "dynamics_client/output/sensor_log.h"

namespace bathyray {

std::unique_ptr<SensorLog> MakeSideScanSampleLog(const v1::SensorConfig& config,
                                                 const SampleContext& context);

}  // namespace bathyray
