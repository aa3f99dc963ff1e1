// The client side of the hostile suite: stubs on one TCP channel to the server under
// test, and the good requests every case is followed by (health, a flat-scene echo).
// Thread safety: the stubs may be used from any number of threads at once.
#pragma once

#include <grpcpp/grpcpp.h>

#include <chrono>
#include <memory>
#include <string>
#include <vector>

#include "bathyray/v1/render_service.grpc.pb.h"
#include "grpc/health/v1/health.grpc.pb.h"

namespace bathyray::hostile {

// The depth of the flat seabed every case renders after its hostile input, metres, and
// the vehicle's depth above it (so an echo straight down returns at their difference).
inline constexpr double kFlatSeabedDepthM = 30.0;
inline constexpr double kVehicleDepthM = 10.0;

class RenderClient {
 public:
  // No message-size limit on this side: the server's limits are what is under test.
  explicit RenderClient(const std::string& address);

  v1::RenderService::Stub& render() { return *render_; }
  grpc::health::v1::Health::Stub& health() { return *health_; }

  // A deadline on every call, so a hung server fails the case instead of the suite.
  static void Prepare(grpc::ClientContext* context, std::chrono::seconds deadline = std::chrono::seconds(60));

  // grpc.health.v1.Health/Check of "bathyray.v1.RenderService"; OK and SERVING, or why not.
  std::string CheckServing();
  // LoadScene of `scene` (info may be null).
  grpc::Status LoadScene(const v1::SceneDescription& scene, v1::SceneInfo* info = nullptr);
  // UploadScene of `chunks`, in order, then WritesDone; the call's status.
  grpc::Status Upload(const std::vector<v1::SceneUploadChunk>& chunks);
  // Loads the small flat scene (idempotent: it may have been evicted) into *info.
  grpc::Status LoadFlatScene(v1::SceneInfo* info);
  // Loads the flat scene and renders one echo straight down and one side-scan ping; ""
  // when the echo returned at the seabed (kFlatSeabedDepthM - kVehicleDepthM within
  // 0.5 m) and the ping has its 500 samples a side, else why not. The ping reserves
  // ~1.1 MiB, over the 1 MiB from which admission also consults the process's memory
  // ceiling: a server whose memory stays high after a case refuses it.
  std::string RenderFlatFrames();

 private:
  std::shared_ptr<grpc::Channel> channel_;
  std::unique_ptr<v1::RenderService::Stub> render_;
  std::unique_ptr<grpc::health::v1::Health::Stub> health_;
};

// Good frames on the flat scene `scene_id` (tests/render_server/test_scenes.h FlatScene).
v1::EchoSounderRequest FlatEchoRequest(const std::string& scene_id, uint64_t seed);
v1::SideScanRequest FlatSideScanRequest(const std::string& scene_id, uint64_t seed);

// A bundle's first chunk announcing total_bytes under an id no content hashes to (the
// bundles it starts are refused or never complete, so they are never hashed).
v1::SceneUploadChunk UnhashedUploadChunk(uint64_t total_bytes, std::string data);

// "" when a good frame on the flat scene is what it must be (as RenderFlatFrames checks).
std::string CheckFlatEcho(const v1::EchoSounderResult& result);
std::string CheckFlatSideScan(const v1::SideScanResult& result);

// "RESOURCE_EXHAUSTED" for grpc::StatusCode::RESOURCE_EXHAUSTED, etc.
std::string CodeName(grpc::StatusCode code);
std::string CodeName(int code);

}  // namespace bathyray::hostile
