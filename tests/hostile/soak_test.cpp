// A mixed soak: for 20 s, two clients send good sonar frames (unary, and over one
// RenderStream) while two others loop over the hostile inputs. No good frame may fail,
// every hostile one must get its own status, the server must live, and its RSS (sampled
// every second) must level off: after the first 5 s it may not rise more than 10 % above
// the highest sample of those 5 s.
//
// The hostile loop leaves out the inputs whose cost is the point of their own case (the
// 5M-point profile and the 200 MiB message, ~100-200 MiB per send, and their concurrent
// bursts; the camera frames, which hold a worker for most of a second each); its
// profile is 5000 points, over the limit all the same.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <functional>
#include <memory>
#include <mutex>
#include <thread>
#include <vector>

#include "render_server/scene/scene_builder.h"
#include "render_server/scene/scene_bundle.h"
#include "tests/hostile/hostile_inputs.h"
#include "tests/hostile/hostile_suite.h"

namespace bathyray::hostile {
namespace {

using Clock = std::chrono::steady_clock;

constexpr auto kSoakDuration = std::chrono::seconds(20);
constexpr int kWarmupSamples = 5;         // 1 s apart
constexpr double kRssGrowthTolerance = 0.10;
constexpr int kStreamWindow = 4;

// The first few failures, with their text, and a count of all.
class Failures {
 public:
  void Add(const std::string& what) {
    std::lock_guard lock(mutex_);
    if (++count_ <= 5) text_ += "  " + what + "\n";
  }
  int count() const {
    std::lock_guard lock(mutex_);
    return count_;
  }
  std::string text() const {
    std::lock_guard lock(mutex_);
    return text_;
  }

 private:
  mutable std::mutex mutex_;
  int count_ = 0;
  std::string text_;
};

// One hostile send: "" when the server answered as the case requires, else what it said.
using HostileSend = std::function<std::string(RenderClient&)>;

std::string Expect(const char* name, const grpc::Status& status, grpc::StatusCode code, const std::string& text) {
  if (status.error_code() == code && status.error_message().find(text) != std::string::npos) return {};
  return std::string(name) + ": got " + CodeName(status.error_code()) + " '" + status.error_message() + "', expected " +
         CodeName(code) + " with '" + text + "'";
}

std::vector<HostileSend> HostileSends(const std::string& flat_id) {
  const HostileInputs& in = Inputs();
  const std::string sidecar(kSidecarYaml);
  const v1::SceneDescription big = TerrainScene("big.png", in.big_png, sidecar);
  const auto big_chunks = std::make_shared<std::vector<v1::SceneUploadChunk>>(ChunkSceneBundle(big, ComputeSceneId(big)));
  v1::SideScanRequest profile = FlatSideScanRequest(flat_id, 9);
  for (int i = 0; i < 5000; ++i) {
    v1::SoundSpeedPoint* point = profile.mutable_spec()->mutable_signal()->mutable_water()->add_sound_speed_profile();
    point->set_depth_m(i);
    point->set_speed_mps(1500.0);
  }
  using grpc::StatusCode;
  std::vector<HostileSend> sends;
  sends.push_back([big](RenderClient& c) {
    return Expect("a LoadScene", c.LoadScene(big), StatusCode::RESOURCE_EXHAUSTED, "big.png: 10000 x 10000 cells need about");
  });
  sends.push_back([big_chunks](RenderClient& c) {
    return Expect("a UploadScene", c.Upload(*big_chunks), StatusCode::RESOURCE_EXHAUSTED, "big.png: 10000 x 10000 cells");
  });
  sends.push_back([scene = TerrainScene("claim60k.png", in.claimed_60k_png, sidecar)](RenderClient& c) {
    return Expect("b", c.LoadScene(scene), StatusCode::RESOURCE_EXHAUSTED, "claim60k.png: 60000 x 60000 cells");
  });
  sends.push_back([scene = TerrainScene("bomb.png", in.ztxt_bomb_png, sidecar)](RenderClient& c) {
    return Expect("c zTXt", c.LoadScene(scene), StatusCode::OK, "");
  });
  sends.push_back([scene = TerrainScene("huge.asc", in.huge_header_asc)](RenderClient& c) {
    return Expect("d", c.LoadScene(scene), StatusCode::INVALID_ARGUMENT, "huge.asc");
  });
  sends.push_back([scene = TerrainScene("trunc10k.asc", in.truncated_10k_asc)](RenderClient& c) {
    return Expect("e", c.LoadScene(scene), StatusCode::INVALID_ARGUMENT, "(truncated?)");
  });
  sends.push_back([](RenderClient& c) {
    return Expect("f 0", c.Upload({UnhashedUploadChunk(0, "x")}), StatusCode::INVALID_ARGUMENT, "(empty bundle)");
  });
  sends.push_back([](RenderClient& c) {
    return Expect("f 2^40", c.Upload({UnhashedUploadChunk(1ull << 40, "x")}), StatusCode::RESOURCE_EXHAUSTED,
                  "scene_upload.total_bytes 1099511627776");
  });
  sends.push_back([profile](RenderClient& c) {
    grpc::ClientContext context;
    RenderClient::Prepare(&context);
    v1::SideScanResult result;
    return Expect("g", c.render().RenderSideScan(&context, profile, &result), StatusCode::INVALID_ARGUMENT,
                  "water.sound_speed_profile has 5000 points");
  });
  sends.push_back([scene = TerrainScene("big.png", in.small_png, in.deep_sidecar_60k)](RenderClient& c) {
    return Expect("i deep", c.LoadScene(scene), StatusCode::INVALID_ARGUMENT, "big.png.yaml");
  });
  sends.push_back([scene = TerrainScene("big.png", in.small_png, in.long_sidecar_1mib)](RenderClient& c) {
    return Expect("i 1 MiB", c.LoadScene(scene), StatusCode::INVALID_ARGUMENT, "at most 65536 bytes");
  });
  return sends;
}

TEST_F(HostileCase, Soak_GoodFramesNeverFailBesideHostileOnes) {
  v1::SceneInfo flat;
  ASSERT_TRUE(client().LoadFlatScene(&flat).ok());
  const std::vector<HostileSend> sends = HostileSends(flat.scene_id());
  std::atomic<bool> stop{false};
  std::atomic<int> good_frames{0}, hostile_sends{0};
  Failures good_failures, hostile_failures;
  std::vector<std::thread> threads;

  threads.emplace_back([&] {  // good, unary: echo and side-scan in turn
    for (uint64_t seed = 1; !stop.load(); ++seed) {
      grpc::ClientContext context;
      RenderClient::Prepare(&context);
      std::string error;
      if (seed % 2 == 0) {
        v1::EchoSounderResult result;
        const grpc::Status status = client().render().RenderEchoSounder(&context, FlatEchoRequest(flat.scene_id(), seed), &result);
        error = status.ok() ? CheckFlatEcho(result) : "unary echo: " + CodeName(status.error_code()) + " " + status.error_message();
      } else {
        v1::SideScanResult result;
        const grpc::Status status = client().render().RenderSideScan(&context, FlatSideScanRequest(flat.scene_id(), seed), &result);
        error = status.ok() ? CheckFlatSideScan(result)
                            : "unary side-scan: " + CodeName(status.error_code()) + " " + status.error_message();
      }
      if (error.empty()) {
        ++good_frames;
      } else {
        good_failures.Add(error);
      }
    }
  });

  threads.emplace_back([&] {  // good, over one RenderStream with kStreamWindow in flight
    grpc::ClientContext context;
    RenderClient::Prepare(&context, std::chrono::seconds(120));
    auto stream = client().render().RenderStream(&context);
    uint64_t sequence = 0;
    int in_flight = 0;
    const auto read_one = [&] {
      v1::RenderResult result;
      if (!stream->Read(&result)) return false;
      --in_flight;
      std::string error;
      if (result.status_code() != 0) {
        error = "stream frame " + std::to_string(result.sequence()) + ": " + CodeName(result.status_code()) + " " +
                result.status_message();
      } else if (result.has_echo_sounder()) {
        error = CheckFlatEcho(result.echo_sounder());
      } else if (result.has_side_scan()) {
        error = CheckFlatSideScan(result.side_scan());
      } else {
        error = "stream frame " + std::to_string(result.sequence()) + " came back without a sensor";
      }
      if (error.empty()) {
        ++good_frames;
      } else {
        good_failures.Add(error);
      }
      return true;
    };
    while (!stop.load()) {
      while (in_flight < kStreamWindow) {
        v1::RenderRequest request;
        request.set_sequence(++sequence);
        if (sequence % 2 == 0) {
          *request.mutable_echo_sounder() = FlatEchoRequest(flat.scene_id(), sequence);
        } else {
          *request.mutable_side_scan() = FlatSideScanRequest(flat.scene_id(), sequence);
        }
        if (!stream->Write(request)) break;
        ++in_flight;
      }
      if (!read_one()) break;
    }
    stream->WritesDone();
    while (in_flight > 0 && read_one()) {
    }
    const grpc::Status status = stream->Finish();
    if (!status.ok()) good_failures.Add("RenderStream ended " + CodeName(status.error_code()) + " " + status.error_message());
    if (in_flight != 0) good_failures.Add(std::to_string(in_flight) + " stream frames never answered");
  });

  for (size_t hostile = 0; hostile < 2; ++hostile) {
    threads.emplace_back([&, hostile] {  // hostile, each thread starting at its own place in the list
      for (size_t i = hostile * sends.size() / 2; !stop.load(); ++i) {
        const std::string error = sends[i % sends.size()](client());
        ++hostile_sends;
        if (!error.empty()) hostile_failures.Add(error);
      }
    });
  }

  std::vector<uint64_t> rss_samples;
  bool alive = true;
  const Clock::time_point start = Clock::now();
  for (int second = 1; Clock::now() - start < kSoakDuration; ++second) {
    std::this_thread::sleep_until(start + std::chrono::seconds(second));
    alive = server().Alive();
    if (!alive) break;
    rss_samples.push_back(server().ResidentBytes());
  }
  stop.store(true);
  for (std::thread& thread : threads) thread.join();

  std::string samples_text;
  for (uint64_t rss : rss_samples) samples_text += std::to_string(rss / kMiB) + " ";
  std::printf("hostile: soak %d good frames, %d hostile sends; VmRSS MiB, 1 s apart: %s\n", good_frames.load(),
              hostile_sends.load(), samples_text.c_str());
  ASSERT_TRUE(alive) << "render_server " << server().ExitText() << " during the soak; stderr:\n" << server().StderrTail();
  EXPECT_EQ(good_failures.count(), 0) << good_failures.text();
  EXPECT_EQ(hostile_failures.count(), 0) << hostile_failures.text();
  EXPECT_GT(good_frames.load(), 100) << "the good clients barely ran";
  EXPECT_GT(hostile_sends.load(), 2 * static_cast<int>(sends.size())) << "the hostile clients barely ran";
  ASSERT_GT(rss_samples.size(), static_cast<size_t>(kWarmupSamples) + 5);
  const uint64_t level = *std::max_element(rss_samples.begin(), rss_samples.begin() + kWarmupSamples);
  const uint64_t later_peak = *std::max_element(rss_samples.begin() + kWarmupSamples, rss_samples.end());
  std::printf("hostile: soak RSS level %.0f MiB (first %d s), later peak %.0f MiB (+%.1f %%, tolerance %.0f %%)\n",
              static_cast<double>(level) / kMiB, kWarmupSamples, static_cast<double>(later_peak) / kMiB,
              100.0 * (static_cast<double>(later_peak) / static_cast<double>(level) - 1.0), 100.0 * kRssGrowthTolerance);
  EXPECT_LE(static_cast<double>(later_peak), static_cast<double>(level) * (1.0 + kRssGrowthTolerance));
  ExpectServerSurvived("4 soak 20 s", std::to_string(good_frames.load()) + " good, " +
                                          std::to_string(good_failures.count()) + " failed");
}

}  // namespace
}  // namespace bathyray::hostile
