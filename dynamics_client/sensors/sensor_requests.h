// One frame request for any configured sensor: the sensor's spec with the frame's
// context (scene, pose, seed, time).
#pragma once

#include "bathyray/v1/render_service.pb.h"
#include "bathyray/v1/sensors.pb.h"

namespace bathyray {

// Fills request's sensor from config; the sequence is left to the caller. frame_index
// (frames of this sensor so far) is the ping index of a scanning head (msis, profiler).
void FillSensorRequest(const v1::SensorConfig& config, const v1::FrameContext& context,
                       v1::RenderRequest* request, uint64_t frame_index = 0);

}  // namespace bathyray
