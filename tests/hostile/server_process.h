// Child processes for the hostile suite: a real render_server under an address-space cap
// (prlimit --as), watched from outside through /proc (peak and current RSS) and waitpid,
// and one-shot commands (dynamics_client render) with their exit code or signal.
//
// prlimit sets RLIMIT_AS on itself and execs the command, so the spawned pid is the
// server's pid once the port file appears.
//
// Thread safety: ServerProcess's readers (/proc) may be called from any thread; Start,
// Alive and Stop from one.
#pragma once

#include <sys/types.h>

#include <chrono>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

namespace bathyray::hostile {

// The binaries under test, from the command line (main).
struct ToolPaths {
  std::string render_server;
  std::string dynamics_client;
};
ToolPaths& Tools();

// A fresh directory under TEST_TMPDIR (or /tmp), removed by the caller.
std::filesystem::path MakeTempDir(const std::string& prefix);

// "1.5 GiB", "768 MiB", "512 B" (FormatBytes' output) to bytes; 0 when it is none.
uint64_t ParseFormattedBytes(const std::string& text);

inline constexpr uint64_t kMiB = 1ull << 20;
inline constexpr uint64_t kGiB = 1ull << 30;

class ServerProcess {
 public:
  // Spawns `prlimit --as=address_space_bytes -- render_server --listen 127.0.0.1:0
  // --port-file DIR/port --threads 2` (stdout and stderr to files in dir) and waits up
  // to a minute for the port file. Throws std::runtime_error, with the server's stderr,
  // when it does not come up.
  ServerProcess(const std::string& binary, std::filesystem::path dir, uint64_t address_space_bytes);
  ~ServerProcess();  // Stop()
  ServerProcess(const ServerProcess&) = delete;
  ServerProcess& operator=(const ServerProcess&) = delete;

  pid_t pid() const { return pid_; }
  int port() const { return port_; }
  std::string address() const { return "127.0.0.1:" + std::to_string(port_); }
  // The first stdout line, and what it states (0 where it does not).
  const std::string& banner() const { return banner_; }
  uint64_t memory_limit_bytes() const { return memory_limit_bytes_; }
  uint64_t scene_budget_bytes() const { return scene_budget_bytes_; }
  uint64_t request_memory_bytes() const { return request_memory_bytes_; }

  // waitpid(WNOHANG): false once the process ended; ExitText() then says how.
  bool Alive();
  std::string ExitText() const { return exit_text_; }

  // From /proc/PID/status: VmHWM, VmRSS, VmSize (0 when unreadable).
  uint64_t PeakResidentBytes() const;
  uint64_t ResidentBytes() const;
  uint64_t VirtualBytes() const;
  // Resets VmHWM to the current RSS (/proc/PID/clear_refs "5"), so a case's peak is its
  // own; false where the kernel refuses.
  bool ResetPeak() const;

  // The last bytes of the server's stderr, for failure messages.
  std::string StderrTail(size_t bytes = 4000) const;

  // SIGTERM, up to 15 s to drain, then SIGKILL.
  void Stop();

 private:
  uint64_t StatusField(const char* key) const;

  std::filesystem::path dir_;
  pid_t pid_ = -1;
  int port_ = 0;
  bool exited_ = false;
  std::string exit_text_;
  std::string banner_;
  uint64_t memory_limit_bytes_ = 0;
  uint64_t scene_budget_bytes_ = 0;
  uint64_t request_memory_bytes_ = 0;
};

struct CommandResult {
  int exit_code = -1;   // when it exited
  int signal = 0;       // when a signal ended it
  bool timed_out = false;
  double seconds = 0;
  uint64_t peak_resident_bytes = 0;  // ru_maxrss of wait4
  std::string out;      // stdout
  std::string err;      // stderr
};

// Runs argv (argv[0] through PATH), stdout and stderr to files in dir; SIGKILL after
// timeout.
CommandResult RunCommand(const std::vector<std::string>& argv, const std::filesystem::path& dir,
                         std::chrono::seconds timeout);

}  // namespace bathyray::hostile
