#include "tests/hostile/hostile_suite.h"

#include <chrono>
#include <cstdio>
#include <exception>
#include <mutex>
#include <thread>

#include "tests/hostile/hostile_inputs.h"

namespace bathyray::hostile {
namespace {

HostileInputs MakeInputs() {
  HostileInputs in;
  in.big_png = UniformGrey16Png(10000, 10000, 1000);
  in.claimed_60k_png = ClaimedSizePng(60000, 60000);
  in.small_png = UniformGrey16Png(64, 64, 1000);
  // 1 GiB of zeros deflates to ~1 MB; one stream serves both chunk kinds.
  const std::string bomb = DeflatedZeros(kGiB, 9);
  in.ztxt_bomb_png = UniformGrey16Png(64, 64, 1000, ZtxtChunk(bomb));
  in.iccp_bomb_png = UniformGrey16Png(64, 64, 1000, IccpChunk(bomb));
  in.huge_header_asc = AsciiGrid(1000000, 1000000, 0, "1 2 3\n");
  in.truncated_20k_asc = AsciiGrid(20000, 20000, 20);
  in.truncated_10k_asc = AsciiGrid(10000, 10000, 20);
  in.deep_sidecar_100k = std::string(100000, '[');
  in.deep_sidecar_60k = std::string(60000, '[');
  in.long_sidecar_1mib = std::string(kSidecarYaml) + "# " + std::string(kMiB, 'x') + "\n";
  in.long_sidecar_1mib.resize(kMiB - 1);
  in.long_sidecar_1mib += "\n";
  return in;
}

HostileEnvironment* g_environment = nullptr;

}  // namespace

const HostileInputs& Inputs() {
  static const HostileInputs inputs = MakeInputs();
  return inputs;
}

HostileEnvironment& Env() { return *g_environment; }

void HostileEnvironment::SetUp() {
  g_environment = this;
  if (Tools().render_server.empty() || Tools().dynamics_client.empty()) {
    FAIL() << "hostile_tests needs --render-server PATH and --dynamics-client PATH "
              "(or BATHYRAY_RENDER_SERVER and BATHYRAY_DYNAMICS_CLIENT)";
  }
  dir_ = MakeTempDir("hostile-");
  try {
    Restart();
  } catch (const std::exception& e) {
    FAIL() << e.what();
  }
  std::printf("hostile: %s\n", server_->banner().c_str());
  std::printf("hostile: server VmSize at start %.0f MiB under a cap of %.0f MiB\n",
              static_cast<double>(server_->VirtualBytes()) / kMiB,
              static_cast<double>(kAddressSpaceCapBytes) / kMiB);
}

void HostileEnvironment::Restart() {
  const std::filesystem::path server_dir = dir_ / ("server" + std::to_string(generation_++));
  std::filesystem::create_directories(server_dir);
  client_.reset();
  if (server_) server_->Stop();
  server_ = std::make_unique<ServerProcess>(Tools().render_server, server_dir, kAddressSpaceCapBytes);
  client_ = std::make_unique<RenderClient>(server_->address());
}

void HostileEnvironment::TearDown() {
  client_.reset();
  if (server_) {
    const bool alive = server_->Alive();
    server_->Stop();
    if (!alive) ADD_FAILURE() << "render_server was dead at the end: " << server_->ExitText();
  }
  std::printf("hostile: case table (status; server RSS at the case's start and VmHWM during it)\n%s",
              table_.c_str());
  std::fflush(stdout);
  if (!::testing::UnitTest::GetInstance()->Failed()) std::filesystem::remove_all(dir_);
}

void HostileEnvironment::Record(const std::string& name, const std::string& status, uint64_t start_bytes,
                                uint64_t peak_bytes) {
  char start[32] = "    -";
  if (start_bytes > 0) std::snprintf(start, sizeof(start), "%5.0f", static_cast<double>(start_bytes) / kMiB);
  char line[256];
  std::snprintf(line, sizeof(line), "  %-32s %-44s RSS at start %s MiB, VmHWM %5.0f MiB\n", name.c_str(),
                status.c_str(), start, static_cast<double>(peak_bytes) / kMiB);
  static std::mutex mutex;
  std::lock_guard lock(mutex);
  table_ += line;
  std::printf("hostile case:%s", line);
  std::fflush(stdout);
}

void HostileCase::SetUp() {
  ASSERT_TRUE(g_environment != nullptr && g_environment->has_server()) << "no render_server to test";
  if (!server().Alive()) {
    ADD_FAILURE() << "render_server was dead before this case (" << server().ExitText()
                  << "); restarting it. Its stderr:\n"
                  << server().StderrTail();
    try {
      Env().Restart();
    } catch (const std::exception& e) {
      FAIL() << "restart failed: " << e.what();
    }
  }
  // Each case's VmHWM is its own, not the run's so far.
  ASSERT_TRUE(server().ResetPeak()) << "cannot write /proc/" << server().pid() << "/clear_refs";
  start_bytes_ = server().ResidentBytes();
}

void HostileCase::ExpectServerSurvived(const std::string& name, const std::string& status) {
  const uint64_t peak_bytes = server().PeakResidentBytes();
  const std::string serving = client().CheckServing();
  if (!serving.empty() || peak_bytes == 0) {
    // A server ending in std::terminate is still waitable for a while (the kernel tears
    // down its address space); wait, so its death is this case's, not the next one's.
    const auto give_up = std::chrono::steady_clock::now() + std::chrono::seconds(10);
    while (server().Alive() && std::chrono::steady_clock::now() < give_up) {
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
  }
  if (!server().Alive()) {
    Env().Record(name, status + " (server died)", start_bytes_, 0);
    ADD_FAILURE() << name << ": render_server " << server().ExitText() << "; stderr:\n" << server().StderrTail();
    return;
  }
  Env().Record(name, status, start_bytes_, peak_bytes);
  const std::string frames = client().RenderFlatFrames();
  EXPECT_EQ(serving, "") << name;
  EXPECT_EQ(frames, "") << name << " (server RSS now " << server().ResidentBytes() / kMiB << " MiB, address space "
                        << server().VirtualBytes() / kMiB << " MiB)";
  EXPECT_LT(peak_bytes, kAddressSpaceCapBytes) << name;
  EXPECT_GT(peak_bytes, 0u) << name << ": no VmHWM in /proc/" << server().pid() << "/status";
}

void HostileCase::TearDown() {
  // After a failed case the server may be dead, or alive and refusing: the next case
  // gets a fresh one, so it is judged on its own.
  if (!HasFailure() || !Env().has_server()) return;
  try {
    Env().Restart();
  } catch (const std::exception& e) {
    ADD_FAILURE() << "restart failed: " << e.what();
  }
}

std::filesystem::path CaseDir(const std::string& name) {
  const std::filesystem::path dir = Env().dir() / name;
  std::filesystem::create_directories(dir);
  return dir;
}

}  // namespace bathyray::hostile
