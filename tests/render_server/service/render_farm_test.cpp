// The server side of the render farm: the worker pool's bounds, the stream answering
// many requests at once by sequence, scenes uploaded by hash (on the stream and by
// UploadScene) with every malformed bundle refused by a precise status, deadlines
// and cancellation stopping renders, draining, and the shared token.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <condition_variable>
#include <filesystem>
#include <fstream>
#include <future>
#include <map>
#include <mutex>
#include <set>
#include <thread>

#include "proto/proto_conversions.h"
#include "render_server/scene/scene_builder.h"
#include "render_server/scene/scene_bundle.h"
#include "render_server/service/render_server_runner.h"
#include "render_server/service/render_worker_pool.h"
#include "tests/render_server/test_scenes.h"

namespace bathyray {
namespace {

using ::testing::HasSubstr;

// A gate the pool's workers wait on, so a test decides when they finish.
class Gate {
 public:
  void Open() {
    std::lock_guard lock(mutex_);
    open_ = true;
    cv_.notify_all();
  }
  void Wait() {
    std::unique_lock lock(mutex_);
    cv_.wait(lock, [&] { return open_; });
  }

 private:
  std::mutex mutex_;
  std::condition_variable cv_;
  bool open_ = false;
};

TEST(RenderWorkerPoolTest, QueueIsBoundedAndEveryTaskRuns) {
  RenderWorkerPool pool(2, 3);
  Gate gate;
  std::atomic<int> started{0};
  std::atomic<int> done{0};
  const auto task = [&] {
    ++started;
    gate.Wait();
    ++done;
  };
  // Two run (and block), three wait; the sixth is refused.
  for (int i = 0; i < 5; ++i) {
    while (!pool.TrySubmit(task)) std::this_thread::yield();  // until a worker took one
    if (i == 1) {
      while (started.load() < 2) std::this_thread::yield();
    }
  }
  EXPECT_EQ(pool.running(), 2u);
  EXPECT_EQ(pool.queued(), 3u);
  EXPECT_FALSE(pool.TrySubmit(task));
  // Submit waits for room and gives up when told.
  int polls = 0;
  EXPECT_FALSE(pool.Submit(task, [&] { return ++polls >= 3; }));
  EXPECT_GE(polls, 3);
  gate.Open();
  EXPECT_TRUE(pool.Submit(task, [] { return false; }));
  while (done.load() < 6) std::this_thread::yield();
  EXPECT_EQ(done.load(), 6);
}

class RenderFarmServiceTest : public ::testing::Test {
 protected:
  void Start(RenderServerOptions options = {}) {
    options.limits.max_rays_per_request = 1u << 20;
    server_ = std::make_unique<RenderServer>(options);
    stub_ = v1::RenderService::NewStub(server_->InProcessChannel());
    scene_ = testing::FlatScene(30.0);
    scene_id_ = ComputeSceneId(scene_);
  }

  void Load() {
    v1::LoadSceneRequest load;
    *load.mutable_scene() = scene_;
    grpc::ClientContext context;
    v1::SceneInfo info;
    ASSERT_TRUE(stub_->LoadScene(&context, load, &info).ok());
    ASSERT_EQ(info.scene_id(), scene_id_);
  }

  // An echo-sounder ping 10 m deep over the flat 30 m seabed; `rays` sets the cost.
  v1::EchoSounderRequest Echo(uint64_t seed, uint32_t rays = 256) const {
    v1::EchoSounderRequest request;
    request.mutable_context()->set_scene_id(scene_id_);
    *request.mutable_context()->mutable_vehicle_pose_ned() =
        MakePoseProto({200.0, 200.0, 10.0}, RollPitchYaw{});
    request.mutable_context()->set_seed(seed);
    v1::EchoSounderSpec* spec = request.mutable_spec();
    *spec->mutable_mount_body() = MakePoseProto(Eigen::Vector3d::Zero(), {0.0, -M_PI / 2, 0.0});
    spec->set_cone_half_angle_rad(0.05);
    spec->set_max_range_m(100.0);
    spec->set_range_resolution_m(0.1);
    spec->set_ray_count(rays);
    return request;
  }

  v1::RenderRequest Frame(uint64_t sequence, uint32_t rays = 256) const {
    v1::RenderRequest request;
    request.set_sequence(sequence);
    *request.mutable_echo_sounder() = Echo(sequence, rays);
    return request;
  }

  std::unique_ptr<RenderServer> server_;
  std::unique_ptr<v1::RenderService::Stub> stub_;
  v1::SceneDescription scene_;
  std::string scene_id_;
};

TEST_F(RenderFarmServiceTest, StreamAnswersEveryRequestOnceByItsSequenceAsUnaryDoes) {
  RenderServerOptions options;
  options.threads = 2;
  options.stream_window = 8;
  Start(options);
  Load();
  grpc::ClientContext context;
  auto stream = stub_->RenderStream(&context);
  constexpr uint64_t kFrames = 40;
  // Costs differ by 64x, so with two workers results may overtake each other. The
  // writer runs beside the reader, as a real client's does (flow control).
  std::thread writer([&] {
    for (uint64_t i = 0; i < kFrames; ++i) {
      if (!stream->Write(Frame(i, i % 3 ? 256 : 16384))) break;
    }
    stream->WritesDone();
  });
  std::map<uint64_t, v1::RenderResult> results;
  v1::RenderResult result;
  while (stream->Read(&result)) {
    EXPECT_TRUE(results.emplace(result.sequence(), result).second) << "twice: " << result.sequence();
  }
  writer.join();
  ASSERT_TRUE(stream->Finish().ok());
  ASSERT_EQ(results.size(), kFrames);
  for (uint64_t i = 0; i < kFrames; ++i) {
    ASSERT_EQ(results[i].status_code(), 0) << results[i].status_message();
    v1::EchoSounderResult unary;
    grpc::ClientContext unary_context;
    ASSERT_TRUE(stub_->RenderEchoSounder(&unary_context, Echo(i, i % 3 ? 256 : 16384), &unary).ok());
    EXPECT_EQ(results[i].echo_sounder().SerializeAsString(), unary.SerializeAsString()) << i;
    EXPECT_NEAR(unary.range_m(), 20.0, 0.1);
  }
}

TEST_F(RenderFarmServiceTest, MissingSceneIsNamedThenUploadedOnTheStream) {
  Start();
  grpc::ClientContext context;
  auto stream = stub_->RenderStream(&context);
  ASSERT_TRUE(stream->Write(Frame(1)));
  v1::RenderResult result;
  ASSERT_TRUE(stream->Read(&result));
  EXPECT_EQ(result.sequence(), 1u);
  EXPECT_EQ(result.status_code(), grpc::StatusCode::NOT_FOUND);
  EXPECT_EQ(result.missing_scene_id(), scene_id_);

  // Small chunks: the bundle is several slices; only the last is answered.
  const std::vector<v1::SceneUploadChunk> chunks = ChunkSceneBundle(scene_, scene_id_, 4096);
  ASSERT_GT(chunks.size(), 3u);
  uint64_t sequence = 100;
  for (const v1::SceneUploadChunk& chunk : chunks) {
    v1::RenderRequest upload;
    upload.set_sequence(sequence++);
    *upload.mutable_scene_upload() = chunk;
    ASSERT_TRUE(stream->Write(upload));
  }
  ASSERT_TRUE(stream->Write(Frame(2)));
  ASSERT_TRUE(stream->Read(&result));
  EXPECT_EQ(result.sequence(), sequence - 1);
  ASSERT_EQ(result.status_code(), 0) << result.status_message();
  EXPECT_EQ(result.scene_loaded().scene_id(), scene_id_);
  ASSERT_TRUE(stream->Read(&result));
  EXPECT_EQ(result.sequence(), 2u);
  ASSERT_EQ(result.status_code(), 0) << result.status_message();
  EXPECT_TRUE(result.missing_scene_id().empty());
  EXPECT_NEAR(result.echo_sounder().range_m(), 20.0, 0.1);
  stream->WritesDone();
  EXPECT_TRUE(stream->Finish().ok());
}

TEST_F(RenderFarmServiceTest, StreamRefusesBadUploadSlicesAndGoesOn) {
  Start();
  grpc::ClientContext context;
  auto stream = stub_->RenderStream(&context);
  std::vector<v1::SceneUploadChunk> chunks = ChunkSceneBundle(scene_, scene_id_, 1u << 20);
  ASSERT_EQ(chunks.size(), 1u);
  // A flipped byte: the content no longer hashes to the announced id.
  v1::SceneUploadChunk tampered = chunks[0];
  std::string* data = tampered.mutable_data();
  (*data)[data->size() / 2] ^= 0x01;
  v1::RenderRequest upload;
  upload.set_sequence(7);
  *upload.mutable_scene_upload() = tampered;
  ASSERT_TRUE(stream->Write(upload));
  v1::RenderResult result;
  ASSERT_TRUE(stream->Read(&result));
  EXPECT_EQ(result.sequence(), 7u);
  EXPECT_EQ(result.status_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_THAT(result.status_message(), HasSubstr("scene_id"));
  // A slice and a sensor at once.
  v1::RenderRequest both = Frame(8);
  *both.mutable_scene_upload() = chunks[0];
  ASSERT_TRUE(stream->Write(both));
  ASSERT_TRUE(stream->Read(&result));
  EXPECT_EQ(result.status_code(), grpc::StatusCode::INVALID_ARGUMENT);
  // The good bundle still loads on the same stream.
  upload.set_sequence(9);
  *upload.mutable_scene_upload() = chunks[0];
  ASSERT_TRUE(stream->Write(upload));
  ASSERT_TRUE(stream->Read(&result));
  EXPECT_EQ(result.status_code(), 0) << result.status_message();
  stream->WritesDone();
  EXPECT_TRUE(stream->Finish().ok());
}

TEST_F(RenderFarmServiceTest, UploadSceneRpcVerifiesTheBundle) {
  RenderServerOptions options;
  options.limits.max_scene_bundle_bytes = 64u << 20;
  Start(options);
  const auto upload = [&](const std::vector<v1::SceneUploadChunk>& chunks, v1::SceneInfo* info) {
    grpc::ClientContext context;
    auto writer = stub_->UploadScene(&context, info);
    for (const v1::SceneUploadChunk& chunk : chunks) {
      if (!writer->Write(chunk)) break;
    }
    writer->WritesDone();
    return writer->Finish();
  };
  std::vector<v1::SceneUploadChunk> chunks = ChunkSceneBundle(scene_, scene_id_, 10000);
  v1::SceneInfo info;
  grpc::Status status = upload(chunks, &info);
  ASSERT_TRUE(status.ok()) << status.error_message();
  EXPECT_EQ(info.scene_id(), scene_id_);

  // Nothing sent, a bundle cut short, out of order, too large, not hashing to its id.
  EXPECT_EQ(upload({}, &info).error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  std::vector<v1::SceneUploadChunk> cut(chunks.begin(), chunks.end() - 1);
  status = upload(cut, &info);
  EXPECT_EQ(status.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  std::vector<v1::SceneUploadChunk> swapped = chunks;
  std::swap(swapped[0], swapped[1]);
  status = upload(swapped, &info);
  EXPECT_EQ(status.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_THAT(status.error_message(), HasSubstr("offset"));
  std::vector<v1::SceneUploadChunk> huge = {chunks[0]};
  huge[0].set_total_bytes(1ull << 40);
  status = upload(huge, &info);
  EXPECT_EQ(status.error_code(), grpc::StatusCode::RESOURCE_EXHAUSTED);
  std::vector<v1::SceneUploadChunk> other_id = chunks;
  for (auto& chunk : other_id) chunk.set_scene_id(std::string(64, 'a'));
  status = upload(other_id, &info);
  EXPECT_EQ(status.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_THAT(status.error_message(), HasSubstr("hashes to"));
}

TEST_F(RenderFarmServiceTest, DeadlinesStopRendersBetweenRayBatches) {
  RenderServerOptions options;
  options.threads = 1;
  Start(options);
  Load();
  // A million rays take far longer than 1 ms.
  v1::EchoSounderResult unary;
  grpc::ClientContext context;
  context.set_deadline(std::chrono::system_clock::now() + std::chrono::milliseconds(1));
  const grpc::Status status = stub_->RenderEchoSounder(&context, Echo(1, 1u << 20), &unary);
  EXPECT_EQ(status.error_code(), grpc::StatusCode::DEADLINE_EXCEEDED);

  grpc::ClientContext stream_context;
  auto stream = stub_->RenderStream(&stream_context);
  v1::RenderRequest late = Frame(1, 1u << 20);
  late.set_timeout_ms(1);
  ASSERT_TRUE(stream->Write(late));
  ASSERT_TRUE(stream->Write(Frame(2)));
  std::map<uint64_t, v1::RenderResult> results;
  v1::RenderResult result;
  for (int i = 0; i < 2 && stream->Read(&result); ++i) results[result.sequence()] = result;
  ASSERT_EQ(results.size(), 2u);
  EXPECT_EQ(results[1].status_code(), grpc::StatusCode::DEADLINE_EXCEEDED);
  EXPECT_THAT(results[1].status_message(), HasSubstr("ray batches"));
  EXPECT_FALSE(results[1].has_echo_sounder());
  EXPECT_EQ(results[2].status_code(), 0) << results[2].status_message();
  stream->WritesDone();
  EXPECT_TRUE(stream->Finish().ok());
}

TEST_F(RenderFarmServiceTest, FullQueueIsResourceExhaustedAndTheServerGoesOn) {
  RenderServerOptions options;
  options.threads = 1;
  options.max_queued = 1;
  Start(options);
  Load();
  // Eight heavy calls at once: one renders, one waits, the rest are refused.
  std::vector<std::future<grpc::Status>> calls;
  for (int i = 0; i < 8; ++i) {
    calls.push_back(std::async(std::launch::async, [&, i] {
      grpc::ClientContext context;
      v1::EchoSounderResult result;
      return stub_->RenderEchoSounder(&context, Echo(static_cast<uint64_t>(i), 1u << 20), &result);
    }));
  }
  int ok = 0;
  int refused = 0;
  for (auto& call : calls) {
    const grpc::Status status = call.get();
    if (status.ok()) {
      ++ok;
    } else {
      EXPECT_EQ(status.error_code(), grpc::StatusCode::RESOURCE_EXHAUSTED) << status.error_message();
      EXPECT_THAT(status.error_message(), HasSubstr("server busy"));
      ++refused;
    }
  }
  EXPECT_GE(ok, 1);
  EXPECT_GE(refused, 1);
  EXPECT_EQ(ok + refused, 8);
  v1::EchoSounderResult result;
  grpc::ClientContext context;
  EXPECT_TRUE(stub_->RenderEchoSounder(&context, Echo(99), &result).ok());
}

TEST_F(RenderFarmServiceTest, DrainingAnswersWhatWasReadThenEndsTheStream) {
  RenderServerOptions options;
  options.listen_address = "127.0.0.1:0";
  options.threads = 1;
  options.drain_timeout = std::chrono::milliseconds(20000);
  Start(options);
  Load();
  auto channel = grpc::CreateChannel("127.0.0.1:" + std::to_string(server_->port()),
                                     grpc::InsecureChannelCredentials());
  auto stub = v1::RenderService::NewStub(channel);
  grpc::ClientContext context;
  auto stream = stub->RenderStream(&context);
  ASSERT_TRUE(stream->Write(Frame(1, 1u << 18)));
  v1::RenderResult result;
  ASSERT_TRUE(stream->Read(&result));  // the stream is up and serving
  ASSERT_TRUE(stream->Write(Frame(2, 1u << 18)));
  // Give the server the frame before draining starts, then drain.
  std::this_thread::sleep_for(std::chrono::milliseconds(50));
  std::thread stopper([&] { server_->Shutdown(); });
  std::set<uint64_t> answered;
  while (stream->Read(&result)) {
    EXPECT_EQ(result.status_code(), 0) << result.status_message();
    answered.insert(result.sequence());
  }
  const grpc::Status status = stream->Finish();
  stopper.join();
  EXPECT_EQ(answered, std::set<uint64_t>{2});
  EXPECT_FALSE(status.ok());
  EXPECT_TRUE(status.error_code() == grpc::StatusCode::UNAVAILABLE ||
              status.error_code() == grpc::StatusCode::CANCELLED)
      << status.error_code() << " " << status.error_message();
}

TEST_F(RenderFarmServiceTest, UnknownMaterialsAreRefusedNamingTheField) {
  Start();
  v1::LoadSceneRequest load;
  *load.mutable_scene() = scene_;
  load.mutable_scene()->mutable_terrain()->set_material("lava");
  v1::SceneInfo info;
  grpc::ClientContext context;
  const grpc::Status status = stub_->LoadScene(&context, load, &info);
  EXPECT_EQ(status.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_THAT(status.error_message(), HasSubstr("scene.terrain.material 'lava' is unknown"));
  EXPECT_THAT(status.error_message(), HasSubstr("steel"));
  load.mutable_scene()->mutable_terrain()->set_material("Gravel");  // any letter case
  grpc::ClientContext ok_context;
  EXPECT_TRUE(stub_->LoadScene(&ok_context, load, &info).ok());
}

TEST_F(RenderFarmServiceTest, SharedTokenIsCheckedOnEveryCall) {
  const std::filesystem::path token_file =
      std::filesystem::temp_directory_path() / "bathyray_farm_token.txt";
  std::ofstream(token_file) << "s3cret-token\n";
  RenderServerOptions options;
  options.security.token_file = token_file.string();
  Start(options);
  v1::LoadSceneRequest load;
  *load.mutable_scene() = scene_;
  v1::SceneInfo info;
  {
    grpc::ClientContext context;
    EXPECT_EQ(stub_->LoadScene(&context, load, &info).error_code(),
              grpc::StatusCode::UNAUTHENTICATED);
  }
  {
    grpc::ClientContext context;
    context.AddMetadata("authorization", "Bearer wrong");
    EXPECT_EQ(stub_->LoadScene(&context, load, &info).error_code(),
              grpc::StatusCode::UNAUTHENTICATED);
  }
  {
    grpc::ClientContext context;
    context.AddMetadata("authorization", "Bearer s3cret-token");
    EXPECT_TRUE(stub_->LoadScene(&context, load, &info).ok());
  }
  grpc::ClientContext context;
  auto stream = stub_->RenderStream(&context);
  stream->WritesDone();
  EXPECT_EQ(stream->Finish().error_code(), grpc::StatusCode::UNAUTHENTICATED);
  std::filesystem::remove(token_file);
}

}  // namespace
}  // namespace bathyray
