#include "dynamics_client/sensors/sensor_requests.h"

namespace bathyray {

void FillSensorRequest(const v1::SensorConfig& config, const v1::FrameContext& context,
                       v1::RenderRequest* request, uint64_t frame_index) {
  switch (config.spec_case()) {
    case v1::SensorConfig::kEchoSounder:
      *request->mutable_echo_sounder()->mutable_context() = context;
      *request->mutable_echo_sounder()->mutable_spec() = config.echo_sounder();
      return;
    case v1::SensorConfig::kSideScan:
      *request->mutable_side_scan()->mutable_context() = context;
      *request->mutable_side_scan()->mutable_spec() = config.side_scan();
      return;
    case v1::SensorConfig::kMultibeam:
      *request->mutable_multibeam()->mutable_context() = context;
      *request->mutable_multibeam()->mutable_spec() = config.multibeam();
      return;
    case v1::SensorConfig::kCamera:
      *request->mutable_camera()->mutable_context() = context;
      *request->mutable_camera()->mutable_spec() = config.camera();
      return;
    case v1::SensorConfig::kFls:
      *request->mutable_fls()->mutable_context() = context;
      *request->mutable_fls()->mutable_spec() = config.fls();
      return;
    case v1::SensorConfig::kMsis:
    case v1::SensorConfig::kProfiler: {
      v1::ScanningSonarRequest* scan = request->mutable_scanning_sonar();
      *scan->mutable_context() = context;
      *scan->mutable_spec() = config.spec_case() == v1::SensorConfig::kMsis ? config.msis() : config.profiler();
      scan->set_ping_index(frame_index);
      return;
    }
    case v1::SensorConfig::SPEC_NOT_SET:
      return;
    default:  // internal sensors (internal_sensors.proto) are not rendered
      return;
  }
}

}  // namespace bathyray
