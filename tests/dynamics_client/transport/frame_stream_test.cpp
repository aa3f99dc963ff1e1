#include "dynamics_client/transport/frame_stream.h"

#include <gtest/gtest.h>

#include <memory>
#include <string>

#include "dynamics_client/mission/scene_file.h"
#include "dynamics_client/sensors/default_specs.h"
#include "proto/proto_conversions.h"
#include "render_server/scene/scene_builder.h"
#include "render_server/scene/scene_bundle.h"
#include "render_server/service/render_server_runner.h"

namespace bathyray {
namespace {

const std::string kSource = BATHYRAY_SOURCE_DIR;

std::string LoadFlatScene(RenderConnection& connection) {
  grpc::ClientContext context;
  context.set_wait_for_ready(true);  // a server that just came back may still be connecting
  context.set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(20));
  v1::LoadSceneRequest request;
  *request.mutable_scene() = LoadSceneFile(kSource + "/terrains/flat_30m.asc");
  v1::SceneInfo info;
  const grpc::Status status = connection.stub().LoadScene(&context, request, &info);
  EXPECT_TRUE(status.ok()) << status.error_message();
  return info.scene_id();
}

// An echo-sounder frame 5 m deep over the flat 30 m seabed: range 25 m.
v1::RenderRequest EchoFrame(uint64_t sequence, const std::string& scene_id) {
  v1::RenderRequest request;
  request.set_sequence(sequence);
  v1::EchoSounderRequest* echo = request.mutable_echo_sounder();
  echo->mutable_context()->set_scene_id(scene_id);
  *echo->mutable_context()->mutable_vehicle_pose_ned() =
      MakePoseProto({100.0, 100.0, 5.0}, RollPitchYaw{});
  echo->mutable_context()->set_seed(sequence);
  *echo->mutable_spec() = DefaultEchoSounderSpec();
  return request;
}

TEST(FrameStreamTest, EveryFrameComesBackOnceWithItsSequence) {
  auto connection = RenderConnection::Open("");
  const std::string scene_id = LoadFlatScene(*connection);
  FrameStreamOptions options;
  options.window = 4;  // smaller than the frame count: Send waits for room
  FrameStream stream(*connection, options);
  for (uint64_t i = 0; i < 20; ++i) stream.Send(EchoFrame(i, scene_id));
  for (uint64_t i = 0; i < 20; ++i) {
    v1::RenderResult result;
    stream.Take(i, &result, nullptr);
    EXPECT_EQ(result.sequence(), i);
    EXPECT_EQ(result.status_code(), 0) << result.status_message();
    EXPECT_NEAR(result.echo_sounder().range_m(), 25.0, 0.05);
  }
  v1::RenderResult again;
  EXPECT_FALSE(stream.TryTake(3, &again, nullptr));  // taken once, gone
  EXPECT_EQ(stream.outstanding(), 0u);
  EXPECT_EQ(stream.reconnects(), 0u);
}

TEST(FrameStreamTest, FailedAndRefusedFramesAreFiledWithTheirStatus) {
  auto connection = RenderConnection::Open("");
  const std::string scene_id = LoadFlatScene(*connection);
  FrameStream stream(*connection, FrameStreamOptions{});
  stream.Fail(7, grpc::StatusCode::UNAVAILABLE, "scheduled outage");
  v1::RenderResult result;
  ASSERT_TRUE(stream.TryTake(7, &result, nullptr));
  EXPECT_EQ(result.status_code(), grpc::StatusCode::UNAVAILABLE);
  EXPECT_EQ(result.status_message(), "scheduled outage");

  // A bad request fails alone; the next frame on the same stream is fine.
  v1::RenderRequest bad = EchoFrame(8, "no-such-scene");
  stream.Send(bad);
  stream.Send(EchoFrame(9, scene_id));
  stream.Take(8, &result, nullptr);
  EXPECT_EQ(result.status_code(), grpc::StatusCode::NOT_FOUND);
  stream.Take(9, &result, nullptr);
  EXPECT_EQ(result.status_code(), 0);
}

TEST(FrameStreamTest, NonBlockingWindowRefusesFramesBeyondIt) {
  auto connection = RenderConnection::Open("");
  const std::string scene_id = LoadFlatScene(*connection);
  FrameStreamOptions options;
  options.window = 2;
  options.block_when_full = false;
  FrameStream stream(*connection, options);
  int refused = 0;
  for (uint64_t i = 0; i < 50; ++i) stream.Send(EchoFrame(i, scene_id));
  for (uint64_t i = 0; i < 50; ++i) {
    v1::RenderResult result;
    stream.Take(i, &result, nullptr);
    EXPECT_EQ(result.sequence(), i);
    if (result.status_code() == grpc::StatusCode::RESOURCE_EXHAUSTED) {
      ++refused;
    } else {
      EXPECT_EQ(result.status_code(), 0) << result.status_message();
    }
  }
  // 50 sends far outpace rendering: most are refused, never queued without bound.
  EXPECT_GT(refused, 0);
  EXPECT_LT(refused, 50);
}

TEST(FrameStreamTest, SurvivesALostServerAndUsesItAgainWhenItReturns) {
  RenderServerOptions server_options;
  server_options.listen_address = "127.0.0.1:0";
  auto server = std::make_unique<RenderServer>(server_options);
  const int port = server->port();
  auto connection = RenderConnection::Open("127.0.0.1:" + std::to_string(port));
  std::string scene_id = LoadFlatScene(*connection);

  FrameStreamOptions options;
  options.reconnect_backoff = std::chrono::milliseconds(20);
  FrameStream stream(*connection, options);
  v1::RenderResult result;
  for (uint64_t i = 0; i < 3; ++i) stream.Send(EchoFrame(i, scene_id));
  for (uint64_t i = 0; i < 3; ++i) {
    stream.Take(i, &result, nullptr);
    EXPECT_EQ(result.status_code(), 0) << result.status_message();
  }

  server->Shutdown();
  server.reset();
  for (uint64_t i = 3; i < 6; ++i) stream.Send(EchoFrame(i, scene_id));
  for (uint64_t i = 3; i < 6; ++i) {
    stream.Take(i, &result, nullptr);
    EXPECT_EQ(result.sequence(), i);
    EXPECT_NE(result.status_code(), 0) << "frame " << i << " rendered by a stopped server";
    EXPECT_FALSE(result.has_echo_sounder());
  }

  // The server comes back on the same port (with the scene loaded again).
  server_options.listen_address = "127.0.0.1:" + std::to_string(port);
  server = std::make_unique<RenderServer>(server_options);
  scene_id = LoadFlatScene(*connection);
  bool rendered_again = false;
  for (uint64_t i = 6; i < 200 && !rendered_again; ++i) {
    stream.Send(EchoFrame(i, scene_id));
    stream.Take(i, &result, nullptr);
    rendered_again = result.status_code() == 0;
  }
  EXPECT_TRUE(rendered_again);
  EXPECT_GE(stream.reconnects(), 1u);
}

// The scene travels by hash: fresh servers lack it, the lanes upload it on their own
// streams, and every frame renders.
TEST(FrameStreamTest, LanesUploadTheSceneToServersThatLackIt) {
  RenderServerOptions server_options;
  server_options.listen_address = "127.0.0.1:0";
  RenderServer a(server_options);
  RenderServer b(server_options);
  auto connection = RenderConnection::Open("127.0.0.1:" + std::to_string(a.port()) +
                                           ",127.0.0.1:" + std::to_string(b.port()));
  auto bundle = std::make_shared<SceneBundle>();
  const v1::SceneDescription scene = LoadSceneFile(kSource + "/terrains/flat_30m.asc");
  bundle->scene_id = ComputeSceneId(scene);
  bundle->chunks = ChunkSceneBundle(scene, bundle->scene_id);
  FrameStreamOptions options;
  options.scene = bundle;
  options.stream_lifetime = std::chrono::milliseconds(100);
  FrameStream stream(*connection, options);
  EXPECT_EQ(stream.lanes(), 4u);
  // Heavy enough frames that the run outlasts several stream lifetimes: the first
  // streams all land on whichever server connected first, later ones on both.
  constexpr uint64_t kFrames = 300;
  v1::RenderResult result;
  for (uint64_t i = 0; i < kFrames; ++i) {
    v1::RenderRequest frame = EchoFrame(i, bundle->scene_id);
    frame.mutable_echo_sounder()->mutable_spec()->set_ray_count(50000);
    stream.Send(std::move(frame));
  }
  for (uint64_t i = 0; i < kFrames; ++i) {
    stream.Take(i, &result, nullptr);
    ASSERT_EQ(result.sequence(), i);
    ASSERT_EQ(result.status_code(), 0) << result.status_message();
    EXPECT_NEAR(result.echo_sounder().range_m(), 25.0, 0.1);
  }
  EXPECT_GE(stream.uploads(), 1u);
  // Both servers hold the scene now: each lane that met a server without it uploaded.
  for (RenderServer* server : {&a, &b}) {
    auto stub = v1::RenderService::NewStub(server->InProcessChannel());
    grpc::ClientContext context;
    v1::DescribeSceneRequest describe;
    describe.set_scene_id(bundle->scene_id);
    v1::SceneInfo info;
    EXPECT_TRUE(stub->DescribeScene(&context, describe, &info).ok()) << "port " << server->port();
  }
}

// A server lost mid-run: the frames in flight on it are sent again on the other
// server, and every frame comes back exactly once, rendered, in sequence order.
TEST(FrameStreamTest, FramesInFlightOnALostServerAreSentAgainElsewhere) {
  RenderServerOptions server_options;
  server_options.listen_address = "127.0.0.1:0";
  server_options.threads = 1;
  server_options.drain_timeout = std::chrono::milliseconds(0);  // like a crash: cancel all
  auto a = std::make_unique<RenderServer>(server_options);
  RenderServer b(server_options);
  auto connection = RenderConnection::Open("127.0.0.1:" + std::to_string(a->port()) +
                                           ",127.0.0.1:" + std::to_string(b.port()));
  auto bundle = std::make_shared<SceneBundle>();
  const v1::SceneDescription scene = LoadSceneFile(kSource + "/terrains/flat_30m.asc");
  bundle->scene_id = ComputeSceneId(scene);
  bundle->chunks = ChunkSceneBundle(scene, bundle->scene_id);
  FrameStreamOptions options;
  options.scene = bundle;
  options.window = 32;
  options.reconnect_backoff = std::chrono::milliseconds(20);
  options.stream_lifetime = std::chrono::milliseconds(100);
  FrameStream stream(*connection, options);
  constexpr uint64_t kFrames = 400;
  v1::RenderResult result;
  uint64_t taken = 0;
  for (uint64_t i = 0; i < kFrames; ++i) {
    v1::RenderRequest frame = EchoFrame(i, bundle->scene_id);
    // Heavier frames, so some are always in flight.
    frame.mutable_echo_sounder()->mutable_spec()->set_ray_count(20000);
    stream.Send(std::move(frame));
    if (i == kFrames / 2) {
      a->Shutdown();  // cancels its streams at once
      a.reset();
    }
    while (taken < i && stream.Arrived(taken)) {
      stream.Take(taken, &result, nullptr);
      ASSERT_EQ(result.sequence(), taken);
      ASSERT_EQ(result.status_code(), 0) << taken << ": " << result.status_message();
      ++taken;
    }
  }
  for (; taken < kFrames; ++taken) {
    stream.Take(taken, &result, nullptr);
    ASSERT_EQ(result.sequence(), taken);
    ASSERT_EQ(result.status_code(), 0) << taken << ": " << result.status_message();
    EXPECT_NEAR(result.echo_sounder().range_m(), 25.0, 0.1);
  }
  EXPECT_FALSE(stream.Arrived(kFrames));
  EXPECT_EQ(stream.outstanding(), 0u);
  EXPECT_GE(stream.reconnects(), 1u);
}

}  // namespace
}  // namespace bathyray
