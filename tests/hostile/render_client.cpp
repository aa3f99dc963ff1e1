#include "tests/hostile/render_client.h"

#include <cmath>

#include "proto/proto_conversions.h"
#include "tests/render_server/test_scenes.h"

namespace bathyray::hostile {

RenderClient::RenderClient(const std::string& address) {
  grpc::ChannelArguments args;
  args.SetMaxReceiveMessageSize(-1);
  args.SetMaxSendMessageSize(-1);
  channel_ = grpc::CreateCustomChannel(address, grpc::InsecureChannelCredentials(), args);
  render_ = v1::RenderService::NewStub(channel_);
  health_ = grpc::health::v1::Health::NewStub(channel_);
}

void RenderClient::Prepare(grpc::ClientContext* context, std::chrono::seconds deadline) {
  context->set_deadline(std::chrono::system_clock::now() + deadline);
}

std::string RenderClient::CheckServing() {
  grpc::ClientContext context;
  Prepare(&context, std::chrono::seconds(10));
  grpc::health::v1::HealthCheckRequest request;
  request.set_service("bathyray.v1.RenderService");
  grpc::health::v1::HealthCheckResponse response;
  const grpc::Status status = health_->Check(&context, request, &response);
  if (!status.ok()) return "health check failed: " + CodeName(status.error_code()) + " " + status.error_message();
  if (response.status() != grpc::health::v1::HealthCheckResponse::SERVING) {
    return "health check answered status " + std::to_string(response.status()) + ", not SERVING";
  }
  return {};
}

grpc::Status RenderClient::LoadScene(const v1::SceneDescription& scene, v1::SceneInfo* info) {
  v1::LoadSceneRequest request;
  *request.mutable_scene() = scene;
  v1::SceneInfo ignored;
  grpc::ClientContext context;
  Prepare(&context);
  return render_->LoadScene(&context, request, info != nullptr ? info : &ignored);
}

grpc::Status RenderClient::Upload(const std::vector<v1::SceneUploadChunk>& chunks) {
  grpc::ClientContext context;
  Prepare(&context);
  v1::SceneInfo info;
  auto writer = render_->UploadScene(&context, &info);
  for (const v1::SceneUploadChunk& chunk : chunks) {
    if (!writer->Write(chunk)) break;  // the server ended the call: Finish says why
  }
  writer->WritesDone();
  return writer->Finish();
}

grpc::Status RenderClient::LoadFlatScene(v1::SceneInfo* info) {
  return LoadScene(testing::FlatScene(kFlatSeabedDepthM), info);
}

std::string RenderClient::RenderFlatFrames() {
  v1::SceneInfo info;
  grpc::Status status = LoadFlatScene(&info);
  if (!status.ok()) return "flat scene load failed: " + CodeName(status.error_code()) + " " + status.error_message();
  {
    grpc::ClientContext context;
    Prepare(&context);
    v1::EchoSounderResult result;
    status = render_->RenderEchoSounder(&context, FlatEchoRequest(info.scene_id(), 7), &result);
    if (!status.ok()) return "flat echo failed: " + CodeName(status.error_code()) + " " + status.error_message();
    if (std::string error = CheckFlatEcho(result); !error.empty()) return error;
  }
  grpc::ClientContext context;
  Prepare(&context);
  v1::SideScanResult result;
  status = render_->RenderSideScan(&context, FlatSideScanRequest(info.scene_id(), 7), &result);
  if (!status.ok()) return "flat side-scan failed: " + CodeName(status.error_code()) + " " + status.error_message();
  return CheckFlatSideScan(result);
}

std::string CheckFlatEcho(const v1::EchoSounderResult& result) {
  const double expected_m = kFlatSeabedDepthM - kVehicleDepthM;
  if (result.has_return() && std::abs(result.range_m() - expected_m) <= 0.5) return {};
  return "flat echo returned range " + std::to_string(result.range_m()) + " m (has_return " +
         std::to_string(result.has_return()) + "), expected " + std::to_string(expected_m) + " m";
}

std::string CheckFlatSideScan(const v1::SideScanResult& result) {
  if (result.port_size() == 500 && result.starboard_size() == 500) return {};
  return "flat side-scan of " + std::to_string(result.port_size()) + " + " + std::to_string(result.starboard_size()) +
         " samples, expected 500 a side";
}

namespace {
void FlatContext(const std::string& scene_id, uint64_t seed, v1::FrameContext* context) {
  context->set_scene_id(scene_id);
  // Over the middle of the 400 m x 400 m flat grid.
  *context->mutable_vehicle_pose_ned() = MakePoseProto({200.0, 200.0, kVehicleDepthM}, RollPitchYaw{});
  context->set_seed(seed);
}
}  // namespace

v1::EchoSounderRequest FlatEchoRequest(const std::string& scene_id, uint64_t seed) {
  v1::EchoSounderRequest request;
  FlatContext(scene_id, seed, request.mutable_context());
  v1::EchoSounderSpec* spec = request.mutable_spec();
  // Boresight (transducer x) pitched down onto body +z.
  *spec->mutable_mount_body() = MakePoseProto(Eigen::Vector3d::Zero(), {0.0, -M_PI / 2, 0.0});
  spec->set_cone_half_angle_rad(0.05);
  spec->set_max_range_m(100.0);
  spec->set_range_resolution_m(0.1);
  spec->set_ray_count(256);
  return request;
}

v1::SideScanRequest FlatSideScanRequest(const std::string& scene_id, uint64_t seed) {
  v1::SideScanRequest request;
  FlatContext(scene_id, seed, request.mutable_context());
  v1::SideScanSpec* spec = request.mutable_spec();
  spec->mutable_port()->set_depression_angle_rad(0.3);
  spec->mutable_starboard()->set_depression_angle_rad(0.3);
  spec->set_max_range_m(50.0);
  spec->set_samples_per_channel(500);
  spec->mutable_along_track()->set_beamwidth_rad(0.02);
  spec->mutable_across_track()->set_beamwidth_rad(0.8);
  v1::SonarSignalSpec* signal = spec->mutable_signal();
  signal->set_frequency_hz(300e3);
  signal->set_source_level_db(210.0);
  signal->set_noise_floor_db(40.0);
  signal->set_quantisation_min_db(40.0);
  signal->set_quantisation_max_db(200.0);
  return request;
}

v1::SceneUploadChunk UnhashedUploadChunk(uint64_t total_bytes, std::string data) {
  v1::SceneUploadChunk chunk;
  chunk.set_scene_id(std::string(64, 'a'));
  chunk.set_total_bytes(total_bytes);
  chunk.set_offset(0);
  chunk.set_data(std::move(data));
  return chunk;
}

std::string CodeName(grpc::StatusCode code) {
  switch (code) {
    case grpc::StatusCode::OK: return "OK";
    case grpc::StatusCode::CANCELLED: return "CANCELLED";
    case grpc::StatusCode::UNKNOWN: return "UNKNOWN";
    case grpc::StatusCode::INVALID_ARGUMENT: return "INVALID_ARGUMENT";
    case grpc::StatusCode::DEADLINE_EXCEEDED: return "DEADLINE_EXCEEDED";
    case grpc::StatusCode::NOT_FOUND: return "NOT_FOUND";
    case grpc::StatusCode::ALREADY_EXISTS: return "ALREADY_EXISTS";
    case grpc::StatusCode::PERMISSION_DENIED: return "PERMISSION_DENIED";
    case grpc::StatusCode::RESOURCE_EXHAUSTED: return "RESOURCE_EXHAUSTED";
    case grpc::StatusCode::FAILED_PRECONDITION: return "FAILED_PRECONDITION";
    case grpc::StatusCode::ABORTED: return "ABORTED";
    case grpc::StatusCode::OUT_OF_RANGE: return "OUT_OF_RANGE";
    case grpc::StatusCode::UNIMPLEMENTED: return "UNIMPLEMENTED";
    case grpc::StatusCode::INTERNAL: return "INTERNAL";
    case grpc::StatusCode::UNAVAILABLE: return "UNAVAILABLE";
    case grpc::StatusCode::DATA_LOSS: return "DATA_LOSS";
    case grpc::StatusCode::UNAUTHENTICATED: return "UNAUTHENTICATED";
    default: break;
  }
  return "code " + std::to_string(static_cast<int>(code));
}

std::string CodeName(int code) { return CodeName(static_cast<grpc::StatusCode>(code)); }

}  // namespace bathyray::hostile
