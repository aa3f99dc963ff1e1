// What the hostile tests share: one render_server under a 2 GiB address-space cap for
// the whole run (started by the environment, restarted by a case that finds it dead),
// the hostile inputs (generated once), and the case table printed at the end.
//
// Every case ends with HostileCase::ExpectServerSurvived: the process is alive, health
// answers SERVING, a flat-scene echo and side-scan ping render, and the case's peak RSS
// (VmHWM, reset at the case's start) stays under the cap.
#pragma once

#include <gtest/gtest.h>

#include <filesystem>
#include <memory>
#include <string>

#include "tests/hostile/render_client.h"
#include "tests/hostile/server_process.h"

namespace bathyray::hostile {

// The cap prlimit puts on the server's (and the embedded client's) address space.
inline constexpr uint64_t kAddressSpaceCapBytes = 2 * kGiB;

// Inputs shared by the cases and the soak. Generated on first use (about 5 s: the
// zTXt/iCCP payload deflates 1 GiB of zeros).
struct HostileInputs {
  std::string big_png;             // 10000 x 10000 16-bit, one value (~220 KB)
  std::string claimed_60k_png;     // IHDR 60000 x 60000, tiny IDAT
  std::string small_png;           // 64 x 64 16-bit, valid
  std::string ztxt_bomb_png;       // small_png + zTXt inflating to 1 GiB
  std::string iccp_bomb_png;       // small_png + iCCP inflating to 1 GiB
  std::string huge_header_asc;     // ncols = nrows = 1000000, three values
  std::string truncated_20k_asc;   // 20000 x 20000 declared, 20 rows
  std::string truncated_10k_asc;   // 10000 x 10000 declared (at the cell limit), 20 rows
  std::string deep_sidecar_100k;   // 100 000 '['
  std::string deep_sidecar_60k;    // 60 000 '[' (under the sidecar size limit)
  std::string long_sidecar_1mib;   // a valid sidecar padded with a 1 MiB comment
};
const HostileInputs& Inputs();

// The suite's server, started by the environment.
class HostileEnvironment : public ::testing::Environment {
 public:
  void SetUp() override;
  void TearDown() override;

  bool has_server() const { return server_ != nullptr; }
  ServerProcess& server() { return *server_; }
  RenderClient& client() { return *client_; }
  const std::filesystem::path& dir() const { return dir_; }
  // Starts a fresh server (after one died); the old one's files stay for the report.
  void Restart();
  // Appends one row to the table printed at the end, and prints it now. start_bytes:
  // RSS when the case began (VmHWM cannot fall below it: the server keeps freed memory;
  // 0 for a case without a server, printed as "-").
  void Record(const std::string& name, const std::string& status, uint64_t start_bytes, uint64_t peak_bytes);

 private:
  std::filesystem::path dir_;
  int generation_ = 0;
  std::unique_ptr<ServerProcess> server_;
  std::unique_ptr<RenderClient> client_;
  std::string table_;
};
HostileEnvironment& Env();

class HostileCase : public ::testing::Test {
 protected:
  void SetUp() override;
  void TearDown() override;

  ServerProcess& server() { return Env().server(); }
  RenderClient& client() { return Env().client(); }

  // The checks after every case (see the file comment); records `name` with `status`
  // (what the case observed, e.g. "RESOURCE_EXHAUSTED") in the table. A server that
  // died or no longer serves is a failure of this case; TearDown then restarts it.
  void ExpectServerSurvived(const std::string& name, const std::string& status);

  // The server's RSS when the case began.
  uint64_t start_bytes_ = 0;
};

// A fresh directory under the suite's, for one case's files.
std::filesystem::path CaseDir(const std::string& name);

}  // namespace bathyray::hostile
