// The dataset writer of one camera in one sample. Every rendered frame becomes
//   sensors/NAME/NNNNNN.png|.jpg   the image (the spec's encoding)
//   sensors/NNNNNN_depth.tiff      float32 metres along the optical axis (0 = nothing)
//   sensors/NAME/NNNNNN_mask.png   16-bit object ids (0 seabed, 65535 open water)
//   sensors/NAME/NNNNNN.txt        YOLO labels
// plus an image with its annotations in the sample's camera COCO fragment and a
// manifest row; sensors/NAME.json holds the spec and, per frame, t_s, the vehicle and
// camera poses, the files and the objects seen (id, class, pixels, status "labelled"
// or "too_few_pixels"; objects without a visible pixel are not listed).
#pragma once

#include <memory>

#include "bathyray/v1/sensors.pb.h"
#include "dynamics_client/dataset/sample_context.h"
#include "dynamics_client/output/sensor_log.h"

namespace bathyray {

std::unique_ptr<SensorLog> MakeCameraSampleLog(const v1::SensorConfig& config,
                                               const SampleContext& context);

}  // namespace bathyray
