// Hostile inputs against a real render_server under `prlimit --as=2 GiB`: each case
// asserts the exact status code and that the message names the file or field and the
// limit, then that the server survived (HostileCase::ExpectServerSurvived).
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <map>
#include <thread>
#include <vector>

#include "proto/proto_conversions.h"
#include "render_server/scene/scene_builder.h"
#include "render_server/scene/scene_bundle.h"
#include "tests/hostile/hostile_inputs.h"
#include "tests/hostile/hostile_suite.h"

namespace bathyray::hostile {
namespace {

using ::testing::AllOf;
using ::testing::AnyOf;
using ::testing::HasSubstr;
using Clock = std::chrono::steady_clock;

double SecondsSince(Clock::time_point start) { return std::chrono::duration<double>(Clock::now() - start).count(); }

// `streams` UploadScene calls that each send a first chunk of 1 MiB announcing
// total_bytes and then hold the call open, until Cancel().
class UploadHolders {
 public:
  UploadHolders(RenderClient& client, int streams, uint64_t total_bytes) : calls_(streams) {
    for (Call& call : calls_) {
      call.thread = std::thread([&client, &call, total_bytes] {
        const v1::SceneUploadChunk chunk = UnhashedUploadChunk(total_bytes, std::string(kMiB, 'x'));
        RenderClient::Prepare(&call.context, std::chrono::seconds(120));
        v1::SceneInfo info;
        auto writer = client.render().UploadScene(&call.context, &info);
        writer->Write(chunk);
        // No WritesDone: the server keeps reading (and holding) until refused or cancelled.
        call.status = writer->Finish();
        call.done.store(true);
      });
    }
  }
  ~UploadHolders() { Cancel(); }

  // Waits until no call has ended for settle_s (refusals come at once), at most 30 s;
  // returns the calls still open (admitted).
  int WaitForRefusals(double settle_s = 2.0) {
    const Clock::time_point give_up = Clock::now() + std::chrono::seconds(30);
    int ended = -1;
    Clock::time_point changed = Clock::now();
    while (Clock::now() < give_up) {
      const int now_ended = Ended();
      if (now_ended != ended) {
        ended = now_ended;
        changed = Clock::now();
      }
      if (ended == static_cast<int>(calls_.size()) || SecondsSince(changed) > settle_s) break;
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    return static_cast<int>(calls_.size()) - Ended();
  }

  // The ended calls' statuses (refusals), before Cancel.
  std::vector<grpc::Status> Refusals() const {
    std::vector<grpc::Status> out;
    for (const Call& call : calls_) {
      if (call.done.load()) out.push_back(call.status);
    }
    return out;
  }

  void Cancel() {
    for (Call& call : calls_) call.context.TryCancel();
    for (Call& call : calls_) {
      if (call.thread.joinable()) call.thread.join();
    }
  }

 private:
  struct Call {
    grpc::ClientContext context;
    grpc::Status status;
    std::atomic<bool> done{false};
    std::thread thread;
  };
  int Ended() const {
    int n = 0;
    for (const Call& call : calls_) n += call.done.load() ? 1 : 0;
    return n;
  }
  std::vector<Call> calls_;
};

// The server finds RLIMIT_AS itself: its memory limit defaults to three quarters of the
// cap, and the scene budget to half of that.
TEST_F(HostileCase, LimitsFollowTheAddressSpaceCap) {
  EXPECT_EQ(server().memory_limit_bytes(), kAddressSpaceCapBytes / 4 * 3) << server().banner();
  EXPECT_EQ(server().scene_budget_bytes(), kAddressSpaceCapBytes / 8 * 3) << server().banner();
  EXPECT_GT(server().request_memory_bytes(), 64 * kMiB) << server().banner();
  ExpectServerSurvived("limits from RLIMIT_AS", "OK");
}

TEST_F(HostileCase, A_BigPngLoadSceneIsRefusedBeforeDecode) {
  const v1::SceneDescription scene = TerrainScene("big.png", Inputs().big_png, std::string(kSidecarYaml));
  ASSERT_LT(Inputs().big_png.size(), 400u << 10) << "10000 x 10000 of one value deflates to ~220 KB";
  const grpc::Status status = client().LoadScene(scene);
  EXPECT_EQ(status.error_code(), grpc::StatusCode::RESOURCE_EXHAUSTED) << status.error_message();
  EXPECT_THAT(status.error_message(),
              AllOf(HasSubstr("big.png: 10000 x 10000 cells need about"), HasSubstr("(--scene-cache-mb)")));
  ExpectServerSurvived("a big.png LoadScene", CodeName(status.error_code()));
}

TEST_F(HostileCase, A_BigPngUploadSceneIsRefusedBeforeDecode) {
  const v1::SceneDescription scene = TerrainScene("big.png", Inputs().big_png, std::string(kSidecarYaml));
  const grpc::Status status = client().Upload(ChunkSceneBundle(scene, ComputeSceneId(scene)));
  EXPECT_EQ(status.error_code(), grpc::StatusCode::RESOURCE_EXHAUSTED) << status.error_message();
  EXPECT_THAT(status.error_message(),
              AllOf(HasSubstr("big.png: 10000 x 10000 cells need about"), HasSubstr("(--scene-cache-mb)")));
  ExpectServerSurvived("a big.png UploadScene", CodeName(status.error_code()));
}

TEST_F(HostileCase, B_ClaimedGigapixelPngIsRefusedFromItsHeader) {
  const v1::SceneDescription scene = TerrainScene("claim60k.png", Inputs().claimed_60k_png, std::string(kSidecarYaml));
  ASSERT_LT(Inputs().claimed_60k_png.size(), 200u);
  const Clock::time_point start = Clock::now();
  const grpc::Status status = client().LoadScene(scene);
  const double seconds = SecondsSince(start);
  EXPECT_EQ(status.error_code(), grpc::StatusCode::RESOURCE_EXHAUSTED) << status.error_message();
  EXPECT_THAT(status.error_message(), AllOf(HasSubstr("claim60k.png: 60000 x 60000 cells need about"),
                                            HasSubstr("(--scene-cache-mb)")));
  // The status is the proof that nothing was decoded (a decode of an IHDR without IDAT
  // would be INVALID_ARGUMENT "does not decode"); the time is a figure, not a check.
  std::printf("hostile: b refused in %.3f s\n", seconds);
  ExpectServerSurvived("b 60000x60000 IHDR", CodeName(status.error_code()));
}

// A compressed ancillary chunk that inflates to 1 GiB: the server drops ancillary chunks
// before libpng sees them, so the scene loads and memory stays where it was.
void ExpectBombIgnored(ServerProcess& server, RenderClient& client, const std::string& name, const std::string& png) {
  ASSERT_LT(png.size(), 2 * kMiB) << "1 GiB of zeros deflates to ~1 MB";
  const uint64_t resident_before = server.ResidentBytes();
  v1::SceneInfo info;
  const grpc::Status status = client.LoadScene(TerrainScene("bomb.png", png, std::string(kSidecarYaml)), &info);
  EXPECT_EQ(status.error_code(), grpc::StatusCode::OK) << status.error_message();
  EXPECT_EQ(info.triangle_count(), 2u * 63 * 63) << "the 64 x 64 heightmap, two triangles per cell";
  // Inflating the chunk would touch 1 GiB; the PNG, its copies and the mesh are a few MiB.
  const uint64_t peak = server.PeakResidentBytes();
  EXPECT_LT(peak, resident_before + 128 * kMiB) << name << ": VmHWM " << peak / kMiB << " MiB from "
                                                << resident_before / kMiB << " MiB";
}

TEST_F(HostileCase, C_ZtxtBombIsIgnored) {
  ExpectBombIgnored(server(), client(), "zTXt", Inputs().ztxt_bomb_png);
  ExpectServerSurvived("c zTXt 1 GiB bomb", "OK");
}

TEST_F(HostileCase, C_IccpBombIsIgnored) {
  ExpectBombIgnored(server(), client(), "iCCP", Inputs().iccp_bomb_png);
  ExpectServerSurvived("c iCCP 1 GiB bomb", "OK");
}

TEST_F(HostileCase, D_AsciiHeaderOfATrillionCellsIsRefusedAtOnce) {
  const Clock::time_point start = Clock::now();
  const grpc::Status status = client().LoadScene(TerrainScene("huge.asc", Inputs().huge_header_asc));
  const double seconds = SecondsSince(start);
  EXPECT_EQ(status.error_code(), grpc::StatusCode::INVALID_ARGUMENT) << status.error_message();
  EXPECT_THAT(status.error_message(),
              AllOf(HasSubstr("huge.asc"), HasSubstr("grid of 1000000 x 1000000 cells is larger than the limit of "
                                                     "100000000 cells")));
  // Refused by the header's cell count before any row is read; the time is a figure.
  std::printf("hostile: d refused in %.3f s\n", seconds);
  ExpectServerSurvived("d asc 1e6 x 1e6 header", CodeName(status.error_code()));
}

TEST_F(HostileCase, E_TruncatedAsciiGridOverTheCellLimit) {
  const grpc::Status status = client().LoadScene(TerrainScene("trunc20k.asc", Inputs().truncated_20k_asc));
  EXPECT_THAT(status.error_code(),
              AnyOf(grpc::StatusCode::INVALID_ARGUMENT, grpc::StatusCode::RESOURCE_EXHAUSTED))
      << status.error_message();
  EXPECT_THAT(status.error_message(), AllOf(HasSubstr("trunc20k.asc"), HasSubstr("20000 x 20000")));
  ExpectServerSurvived("e asc 20000^2 truncated", CodeName(status.error_code()));
}

// At the cell limit, with 800 KB of rows: admission bounds the grid by the file's size
// (a value takes at least two bytes), and the reader stops at the file's end without
// reserving the header's 10^8 cells.
TEST_F(HostileCase, E_TruncatedAsciiGridAtTheCellLimit) {
  const grpc::Status status = client().LoadScene(TerrainScene("trunc10k.asc", Inputs().truncated_10k_asc));
  EXPECT_EQ(status.error_code(), grpc::StatusCode::INVALID_ARGUMENT) << status.error_message();
  EXPECT_THAT(status.error_message(),
              AllOf(HasSubstr("trunc10k.asc"), HasSubstr("file ends after 20 of nrows = 10000 rows (truncated?)")));
  ExpectServerSurvived("e asc 10000^2 truncated", CodeName(status.error_code()));
}

TEST_F(HostileCase, F_EmptyBundle) {
  const grpc::Status status = client().Upload({UnhashedUploadChunk(0, "x")});
  EXPECT_EQ(status.error_code(), grpc::StatusCode::INVALID_ARGUMENT) << status.error_message();
  EXPECT_THAT(status.error_message(), HasSubstr("scene_upload.total_bytes 0 (empty bundle)"));
  ExpectServerSurvived("f total_bytes 0", CodeName(status.error_code()));
}

TEST_F(HostileCase, F_TerabyteBundle) {
  const grpc::Status status = client().Upload({UnhashedUploadChunk(1ull << 40, "x")});
  EXPECT_EQ(status.error_code(), grpc::StatusCode::RESOURCE_EXHAUSTED) << status.error_message();
  EXPECT_THAT(status.error_message(), AllOf(HasSubstr("scene_upload.total_bytes 1099511627776"),
                                            HasSubstr("exceeds the server's limit of 1073741824 bytes")));
  ExpectServerSurvived("f total_bytes 2^40", CodeName(status.error_code()));
}

// An upload promises twice its total_bytes (the bytes, then the description parsed from
// them), so a bundle just under the budget cannot be admitted at all.
TEST_F(HostileCase, F_TenUploadsJustUnderTheBudget) {
  const uint64_t budget = server().scene_budget_bytes();
  ASSERT_GT(budget, 64 * kMiB) << "no scene budget in the banner: " << server().banner();
  UploadHolders holders(client(), 10, budget - kMiB);
  const int admitted = holders.WaitForRefusals();
  const std::vector<grpc::Status> refusals = holders.Refusals();
  EXPECT_EQ(admitted, 0);
  for (const grpc::Status& status : refusals) {
    EXPECT_EQ(status.error_code(), grpc::StatusCode::RESOURCE_EXHAUSTED) << status.error_message();
    EXPECT_THAT(status.error_message(), AllOf(HasSubstr("scene_upload of"), HasSubstr("to assemble"),
                                              HasSubstr("(--scene-cache-mb)")));
  }
  if (!refusals.empty()) std::printf("hostile: e.g. %s\n", refusals.front().error_message().c_str());
  holders.Cancel();
  ExpectServerSurvived("f 10 x (budget - 1 MiB) held", std::to_string(refusals.size()) + " x RESOURCE_EXHAUSTED");
}

// Ten uploads of a seventh of the budget each (a reservation of 2/7): three fit, the rest
// are refused while those hold; once they cancel, the budget is whole again.
TEST_F(HostileCase, F_TenConcurrentUploadsShareTheBudget) {
  const uint64_t budget = server().scene_budget_bytes();
  ASSERT_GT(budget, 64 * kMiB) << "no scene budget in the banner: " << server().banner();
  const uint64_t total_bytes = budget / 7;
  int admitted_rounds[2] = {0, 0};
  std::string first_refusal;
  for (int round = 0; round < 2; ++round) {
    UploadHolders holders(client(), 10, total_bytes);
    const int admitted = holders.WaitForRefusals();
    admitted_rounds[round] = admitted;
    EXPECT_GE(admitted, 1) << "round " << round;
    EXPECT_LE(static_cast<uint64_t>(admitted) * 2 * total_bytes, budget) << "round " << round;
    for (const grpc::Status& status : holders.Refusals()) {
      EXPECT_EQ(status.error_code(), grpc::StatusCode::RESOURCE_EXHAUSTED) << status.error_message();
      EXPECT_THAT(status.error_message(), HasSubstr("promised to uploads and builds in progress"))
          << "round " << round;
      if (first_refusal.empty()) first_refusal = status.error_message();
    }
    holders.Cancel();
    // The server notices the cancel on its next read; give it a moment before round 2.
    std::this_thread::sleep_for(std::chrono::milliseconds(500));
  }
  EXPECT_EQ(admitted_rounds[1], admitted_rounds[0]) << "cancelled uploads must return their reservations";
  std::printf("hostile: admitted %d then %d of 10 uploads of %.0f MiB (budget %.0f MiB); e.g. %s\n",
              admitted_rounds[0], admitted_rounds[1], static_cast<double>(total_bytes) / kMiB,
              static_cast<double>(budget) / kMiB, first_refusal.c_str());
  ExpectServerSurvived("f 10 x budget/7 held",
                       std::to_string(admitted_rounds[0]) + " held, " + std::to_string(10 - admitted_rounds[0]) +
                           " x RESOURCE_EXHAUSTED");
}

// n calls of `call` (a Status(int i)) at once, each on its own thread.
template <typename Call>
std::vector<grpc::Status> CallConcurrently(int n, const Call& call) {
  std::vector<grpc::Status> statuses(n);
  std::vector<std::thread> threads;
  for (int i = 0; i < n; ++i) threads.emplace_back([&, i] { statuses[i] = call(i); });
  for (std::thread& thread : threads) thread.join();
  return statuses;
}

// "3 x OK, 13 x RESOURCE_EXHAUSTED".
std::string CountCodes(const std::vector<grpc::Status>& statuses) {
  std::map<std::string, int> counts;
  for (const grpc::Status& status : statuses) ++counts[CodeName(status.error_code())];
  std::string text;
  for (const auto& [code, n] : counts) text += (text.empty() ? "" : ", ") + std::to_string(n) + " x " + code;
  return text;
}

// A good side-scan frame whose water carries `points` sound-speed points (~20 B each
// on the wire), depths 1 mm apart.
v1::SideScanRequest ProfileRequest(const std::string& scene_id, int points) {
  v1::SideScanRequest request = FlatSideScanRequest(scene_id, 3);
  auto* profile = request.mutable_spec()->mutable_signal()->mutable_water()->mutable_sound_speed_profile();
  profile->Reserve(points);
  for (int i = 0; i < points; ++i) {
    v1::SoundSpeedPoint* point = profile->Add();
    point->set_depth_m(i * 1e-3);
    point->set_speed_mps(1500.0);
  }
  return request;
}

grpc::Status RenderSideScan(RenderClient& client, const v1::SideScanRequest& request) {
  grpc::ClientContext context;
  RenderClient::Prepare(&context, std::chrono::seconds(120));
  v1::SideScanResult result;
  return client.render().RenderSideScan(&context, request, &result);
}

grpc::Status LoadSceneRequest(RenderClient& client, const v1::LoadSceneRequest& request) {
  grpc::ClientContext context;
  RenderClient::Prepare(&context, std::chrono::seconds(120));
  v1::SceneInfo info;
  return client.render().LoadScene(&context, request, &info);
}

// The largest message the server takes from a client under this cap: 1/64 of its
// memory limit (24 MiB at 1.5 GiB), at least 4 MiB, at most 256 MiB
// (render_server_runner.cpp): gRPC parses a message before any handler can admit it.
uint64_t MaxReceiveBytes(const ServerProcess& server) {
  return std::clamp<uint64_t>(server.memory_limit_bytes() / 64, 4 * kMiB, 256 * kMiB);
}

// A LoadSceneRequest of a .asc whose content is `bytes` zeros (no header: a bad grid).
v1::LoadSceneRequest ZerosSceneRequest(const std::string& name, uint64_t bytes) {
  v1::LoadSceneRequest request;
  request.mutable_scene()->mutable_terrain()->mutable_file()->set_name(name);
  request.mutable_scene()->mutable_terrain()->mutable_file()->set_content(std::string(bytes, '0'));
  return request;
}

// 5 M points are 100 MB on the wire: over the receive limit, refused by gRPC unparsed.
constexpr int kProfilePoints = 5'000'000;
// 1 M points are 20 MB: under it, parsed, then refused by validation naming the field.
constexpr int kParsedProfilePoints = 1'000'000;

TEST_F(HostileCase, G_FiveMillionPointSoundSpeedProfile) {
  v1::SceneInfo flat;
  ASSERT_TRUE(client().LoadFlatScene(&flat).ok());
  const grpc::Status status = RenderSideScan(client(), ProfileRequest(flat.scene_id(), kProfilePoints));
  EXPECT_EQ(status.error_code(), grpc::StatusCode::RESOURCE_EXHAUSTED) << status.error_message();
  EXPECT_THAT(status.error_message(), HasSubstr("larger than max"));
  ExpectServerSurvived("g 5M-point sound speed profile", CodeName(status.error_code()));
}

TEST_F(HostileCase, G_OneMillionPointSoundSpeedProfile) {
  v1::SceneInfo flat;
  ASSERT_TRUE(client().LoadFlatScene(&flat).ok());
  const v1::SideScanRequest request = ProfileRequest(flat.scene_id(), kParsedProfilePoints);
  ASSERT_LT(request.ByteSizeLong(), MaxReceiveBytes(server()));
  const grpc::Status status = RenderSideScan(client(), request);
  EXPECT_EQ(status.error_code(), grpc::StatusCode::INVALID_ARGUMENT) << status.error_message();
  EXPECT_THAT(status.error_message(), AllOf(HasSubstr("spec.signal.water.sound_speed_profile has 1000000 points"),
                                            HasSubstr("at most 4096")));
  ExpectServerSurvived("g 1M-point sound speed profile", CodeName(status.error_code()));
}

// 200 MiB is far over the server's max receive (24 MiB under this cap).
TEST_F(HostileCase, G_LoadSceneOverTheMessageLimit) {
  constexpr uint64_t kContentBytes = 200 * kMiB;
  ASSERT_GT(kContentBytes, MaxReceiveBytes(server()));
  const grpc::Status status = LoadSceneRequest(client(), ZerosSceneRequest("oversize.asc", kContentBytes));
  EXPECT_EQ(status.error_code(), grpc::StatusCode::RESOURCE_EXHAUSTED) << status.error_message();
  EXPECT_THAT(status.error_message(), HasSubstr("larger than max"));
  std::printf("hostile: %s\n", status.error_message().c_str());
  ExpectServerSurvived("g 200 MiB LoadSceneRequest", CodeName(status.error_code()));
}

// Messages under the size limit are held and parsed by gRPC before any handler admits
// them: many at once near the limit (each alone is refused as a bad grid) must not add
// up past the cap. With a limit of 1/8 of the ceiling, three of 184 MiB ended the server
// with std::bad_alloc; the receive limit is now 1/64, so sixteen fit.
TEST_F(HostileCase, G_SixteenConcurrentLoadScenesNearTheMessageLimit) {
  const v1::LoadSceneRequest request = ZerosSceneRequest("near_limit.asc", MaxReceiveBytes(server()) - kMiB);
  const std::vector<grpc::Status> statuses =
      CallConcurrently(16, [&](int) { return LoadSceneRequest(client(), request); });
  for (const grpc::Status& status : statuses) {
    EXPECT_THAT(status.error_code(), AnyOf(grpc::StatusCode::INVALID_ARGUMENT, grpc::StatusCode::RESOURCE_EXHAUSTED))
        << status.error_message();
  }
  std::printf("hostile: e.g. %s\n", statuses.front().error_message().c_str());
  ExpectServerSurvived("g 16 x LoadScene of 23 MiB", CountCodes(statuses));
}

v1::CameraRequest FlatCameraRequest(const std::string& scene_id, uint32_t width_px, uint32_t height_px) {
  v1::CameraRequest request;
  request.mutable_context()->set_scene_id(scene_id);
  *request.mutable_context()->mutable_vehicle_pose_ned() =
      MakePoseProto({200.0, 200.0, kVehicleDepthM}, RollPitchYaw{0.0, -0.4, 0.0});
  v1::CameraSpec* spec = request.mutable_spec();
  // Optical z forward (body x), x starboard (body y), y down (body z).
  Eigen::Matrix3d R_BC;
  R_BC << 0, 0, 1, 1, 0, 0, 0, 1, 0;
  ToProto(MakeTransform(Eigen::Vector3d::Zero(), Eigen::Quaterniond(R_BC)), spec->mutable_mount_body());
  spec->set_width_px(width_px);
  spec->set_height_px(height_px);
  spec->set_horizontal_fov_deg(70.0);
  spec->set_near_m(0.1);
  spec->set_far_m(100.0);
  spec->set_want_depth(true);
  spec->set_want_mask(true);
  return request;
}

// 16 camera frames with depth and mask at once: each ends OK (with its image) or
// RESOURCE_EXHAUSTED naming the request memory. Returns the statuses.
std::vector<grpc::Status> SixteenCameraFrames(RenderClient& client, uint32_t side_px) {
  v1::SceneInfo flat;
  EXPECT_TRUE(client.LoadFlatScene(&flat).ok());
  const v1::CameraRequest request = FlatCameraRequest(flat.scene_id(), side_px, side_px);
  const uint64_t pixels = static_cast<uint64_t>(side_px) * side_px;
  std::vector<grpc::Status> statuses = CallConcurrently(16, [&](int) {
    grpc::ClientContext context;
    RenderClient::Prepare(&context, std::chrono::seconds(180));
    v1::CameraResult result;
    grpc::Status status = client.render().RenderCamera(&context, request, &result);
    if (status.ok() && (result.depth().size() != 4 * pixels || result.mask().size() != 2 * pixels)) {
      return grpc::Status(grpc::StatusCode::DATA_LOSS, "depth or mask of the wrong size");
    }
    return status;
  });
  for (const grpc::Status& status : statuses) {
    if (status.ok()) continue;
    EXPECT_EQ(status.error_code(), grpc::StatusCode::RESOURCE_EXHAUSTED) << status.error_message();
    EXPECT_THAT(status.error_message(), AnyOf(HasSubstr("server busy"), HasSubstr("request memory")));
  }
  const auto refusal = std::find_if(statuses.begin(), statuses.end(), [](const grpc::Status& s) { return !s.ok(); });
  if (refusal != statuses.end()) std::printf("hostile: e.g. %s\n", refusal->error_message().c_str());
  return statuses;
}

grpc::Status RenderCamera(RenderClient& client, const v1::CameraRequest& request) {
  grpc::ClientContext context;
  RenderClient::Prepare(&context, std::chrono::seconds(120));
  v1::CameraResult result;
  return client.render().RenderCamera(&context, request, &result);
}

// The same through a repeated field: 20 MB on the wire parse to ~70 MiB of messages
// before validation counts the points, eight at once. The server must survive them and
// then render what it rendered before (a 2048 x 2048 frame, ~170 MiB admitted), not keep
// the burst's memory (which malloc keeps for reuse) counted against its limit and refuse
// that frame.
TEST_F(HostileCase, G_EightConcurrentMillionPointProfiles) {
  v1::SceneInfo flat;
  ASSERT_TRUE(client().LoadFlatScene(&flat).ok());
  const v1::CameraRequest camera = FlatCameraRequest(flat.scene_id(), 2048, 2048);
  const grpc::Status before = RenderCamera(client(), camera);
  ASSERT_TRUE(before.ok()) << before.error_message();
  const uint64_t virtual_before = server().VirtualBytes();
  const v1::SideScanRequest request = ProfileRequest(flat.scene_id(), kParsedProfilePoints);
  const std::vector<grpc::Status> statuses = CallConcurrently(8, [&](int) { return RenderSideScan(client(), request); });
  for (const grpc::Status& status : statuses) {
    EXPECT_THAT(status.error_code(), AnyOf(grpc::StatusCode::INVALID_ARGUMENT, grpc::StatusCode::RESOURCE_EXHAUSTED))
        << status.error_message();
  }
  const grpc::Status after = RenderCamera(client(), camera);
  EXPECT_TRUE(after.ok()) << CodeName(after.error_code()) << " " << after.error_message();
  std::printf("hostile: address space %.0f MiB before the burst, %.0f MiB after; RSS after %.0f MiB\n",
              static_cast<double>(virtual_before) / kMiB, static_cast<double>(server().VirtualBytes()) / kMiB,
              static_cast<double>(server().ResidentBytes()) / kMiB);
  ExpectServerSurvived("g 8 x 1M-point profile", CountCodes(statuses) + ", then camera " + CodeName(after.error_code()));
}

TEST_F(HostileCase, H_SixteenConcurrentMaximalCameraFrames) {
  const std::vector<grpc::Status> statuses = SixteenCameraFrames(client(), 4096);
  ExpectServerSurvived("h 16 x camera 4096^2 depth+mask", CountCodes(statuses));
}

// A quarter of the pixels fits the request memory a few times over: frames render (the
// two workers take them in turn, each reserving its memory) or are refused as busy.
TEST_F(HostileCase, H_SixteenConcurrentLargeCameraFrames) {
  const std::vector<grpc::Status> statuses = SixteenCameraFrames(client(), 2048);
  EXPECT_GE(std::count_if(statuses.begin(), statuses.end(), [](const grpc::Status& s) { return s.ok(); }), 1);
  ExpectServerSurvived("h 16 x camera 2048^2 depth+mask", CountCodes(statuses));
}

// 100 000 '[' are over the 64 KiB sidecar limit already; 60 000 reach the YAML parser,
// whose depth guard must refuse them without a stack overflow.
TEST_F(HostileCase, I_DeeplyNestedSidecar) {
  const struct {
    const std::string* sidecar;
    const char* reason;
  } cases[] = {{&Inputs().deep_sidecar_100k, "sidecar of 100000 bytes; at most 65536 bytes"},
               {&Inputs().deep_sidecar_60k, "YAML does not parse"}};
  for (const auto& c : cases) {
    const grpc::Status status = client().LoadScene(TerrainScene("big.png", Inputs().small_png, *c.sidecar));
    EXPECT_EQ(status.error_code(), grpc::StatusCode::INVALID_ARGUMENT) << status.error_message();
    EXPECT_THAT(status.error_message(), AllOf(HasSubstr("big.png.yaml"), HasSubstr(c.reason)));
    std::printf("hostile: %zu x '[': %s\n", c.sidecar->size(), status.error_message().c_str());
    ExpectServerSurvived("i sidecar " + std::to_string(c.sidecar->size()) + " x '['", CodeName(status.error_code()));
  }
}

TEST_F(HostileCase, I_OneMebibyteSidecar) {
  ASSERT_EQ(Inputs().long_sidecar_1mib.size(), kMiB);
  const grpc::Status status = client().LoadScene(TerrainScene("big.png", Inputs().small_png, Inputs().long_sidecar_1mib));
  EXPECT_EQ(status.error_code(), grpc::StatusCode::INVALID_ARGUMENT) << status.error_message();
  EXPECT_THAT(status.error_message(),
              AllOf(HasSubstr("big.png.yaml"), HasSubstr("sidecar of 1048576 bytes; at most 65536 bytes")));
  ExpectServerSurvived("i sidecar of 1 MiB", CodeName(status.error_code()));
}

}  // namespace
}  // namespace bathyray::hostile
