#include "tests/hostile/server_process.h"

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <stdlib.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstring>
#include <fstream>
#include <regex>
#include <sstream>
#include <stdexcept>
#include <thread>

extern char** environ;

namespace bathyray::hostile {
namespace {

std::string ReadFile(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream os;
  os << in.rdbuf();
  return os.str();
}

// posix_spawnp with stdin from /dev/null and stdout, stderr to files.
pid_t Spawn(const std::vector<std::string>& argv, const std::filesystem::path& out,
            const std::filesystem::path& err) {
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, 0, "/dev/null", O_RDONLY, 0);
  posix_spawn_file_actions_addopen(&actions, 1, out.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_addopen(&actions, 2, err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  std::vector<char*> args;
  for (const std::string& arg : argv) args.push_back(const_cast<char*>(arg.c_str()));
  args.push_back(nullptr);
  pid_t pid = -1;
  const int error = posix_spawnp(&pid, args[0], &actions, nullptr, args.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  if (error != 0) throw std::runtime_error("posix_spawnp " + argv[0] + ": " + std::strerror(error));
  return pid;
}

std::string DescribeWaitStatus(int status) {
  if (WIFEXITED(status)) return "exited with code " + std::to_string(WEXITSTATUS(status));
  if (WIFSIGNALED(status)) {
    return "killed by signal " + std::to_string(WTERMSIG(status)) + " (" + strsignal(WTERMSIG(status)) + ")";
  }
  return "wait status " + std::to_string(status);
}

}  // namespace

ToolPaths& Tools() {
  static ToolPaths paths;
  return paths;
}

std::filesystem::path MakeTempDir(const std::string& prefix) {
  const char* root = std::getenv("TEST_TMPDIR");
  std::string pattern = (root != nullptr && *root != '\0' ? std::string(root) : std::string("/tmp")) + "/" +
                        prefix + "XXXXXX";
  if (mkdtemp(pattern.data()) == nullptr) throw std::runtime_error("mkdtemp " + pattern + ": " + std::strerror(errno));
  return pattern;
}

uint64_t ParseFormattedBytes(const std::string& text) {
  static const std::regex kPattern(R"(([0-9]+(?:\.[0-9]+)?) (B|KiB|MiB|GiB|TiB))");
  std::smatch match;
  if (!std::regex_match(text, match, kPattern)) return 0;
  const std::string unit = match[2];
  const double scale = unit == "B" ? 1.0 : unit == "KiB" ? 0x1p10 : unit == "MiB" ? 0x1p20 : unit == "GiB" ? 0x1p30 : 0x1p40;
  return static_cast<uint64_t>(std::stod(match[1]) * scale);
}

ServerProcess::ServerProcess(const std::string& binary, std::filesystem::path dir, uint64_t address_space_bytes)
    : dir_(std::move(dir)) {
  const std::filesystem::path port_file = dir_ / "port";
  std::filesystem::remove(port_file);
  pid_ = Spawn({"prlimit", "--as=" + std::to_string(address_space_bytes), "--", binary, "--listen", "127.0.0.1:0",
                "--port-file", port_file.string(), "--threads", "2"},
               dir_ / "server.out", dir_ / "server.err");
  // The port file is renamed into place once the server listens; it starts in ~1 s.
  const auto give_up = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  while (!std::filesystem::exists(port_file)) {
    if (!Alive()) throw std::runtime_error("render_server " + exit_text_ + " before listening:\n" + StderrTail());
    if (std::chrono::steady_clock::now() > give_up) {
      Stop();
      throw std::runtime_error("render_server wrote no port file in 60 s:\n" + StderrTail());
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  port_ = std::stoi(ReadFile(port_file));
  // The banner is flushed before the port file is written.
  const std::string out = ReadFile(dir_ / "server.out");
  banner_ = out.substr(0, out.find('\n'));
  static const std::regex kLimits(
      R"(memory limit ([0-9.]+ [KMGT]?i?B), scene budget ([0-9.]+ [KMGT]?i?B), request memory ([0-9.]+ [KMGT]?i?B))");
  std::smatch match;
  if (std::regex_search(banner_, match, kLimits)) {
    memory_limit_bytes_ = ParseFormattedBytes(match[1]);
    scene_budget_bytes_ = ParseFormattedBytes(match[2]);
    request_memory_bytes_ = ParseFormattedBytes(match[3]);
  }
}

ServerProcess::~ServerProcess() { Stop(); }

bool ServerProcess::Alive() {
  if (exited_) return false;
  int status = 0;
  const pid_t done = waitpid(pid_, &status, WNOHANG);
  if (done == 0) return true;
  exited_ = true;
  exit_text_ = done == pid_ ? DescribeWaitStatus(status) : std::string("not waitable: ") + std::strerror(errno);
  return false;
}

uint64_t ServerProcess::StatusField(const char* key) const {
  std::ifstream in("/proc/" + std::to_string(pid_) + "/status");
  std::string name;
  while (in >> name) {
    if (name == key) {
      uint64_t kib = 0;
      in >> kib;
      return kib << 10;
    }
    in.ignore(1 << 12, '\n');
  }
  return 0;
}

uint64_t ServerProcess::PeakResidentBytes() const { return StatusField("VmHWM:"); }
uint64_t ServerProcess::ResidentBytes() const { return StatusField("VmRSS:"); }
uint64_t ServerProcess::VirtualBytes() const { return StatusField("VmSize:"); }

bool ServerProcess::ResetPeak() const {
  std::ofstream out("/proc/" + std::to_string(pid_) + "/clear_refs");
  out << "5";
  out.flush();
  return static_cast<bool>(out);
}

std::string ServerProcess::StderrTail(size_t bytes) const {
  const std::string err = ReadFile(dir_ / "server.err");
  return err.size() > bytes ? err.substr(err.size() - bytes) : err;
}

void ServerProcess::Stop() {
  if (pid_ <= 0 || !Alive()) return;
  kill(pid_, SIGTERM);
  const auto give_up = std::chrono::steady_clock::now() + std::chrono::seconds(15);
  while (Alive() && std::chrono::steady_clock::now() < give_up) {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  if (Alive()) {
    kill(pid_, SIGKILL);
    int status = 0;
    waitpid(pid_, &status, 0);
    exited_ = true;
    exit_text_ = "killed after SIGTERM did not end it in 15 s";
  }
}

CommandResult RunCommand(const std::vector<std::string>& argv, const std::filesystem::path& dir,
                         std::chrono::seconds timeout) {
  CommandResult result;
  const auto start = std::chrono::steady_clock::now();
  const pid_t pid = Spawn(argv, dir / "command.out", dir / "command.err");
  int status = 0;
  rusage usage{};
  for (;;) {
    const pid_t done = wait4(pid, &status, WNOHANG, &usage);
    if (done == pid) break;
    if (std::chrono::steady_clock::now() - start > timeout) {
      kill(pid, SIGKILL);
      wait4(pid, &status, 0, &usage);
      result.timed_out = true;
      break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  result.peak_resident_bytes = static_cast<uint64_t>(usage.ru_maxrss) << 10;
  if (WIFEXITED(status)) result.exit_code = WEXITSTATUS(status);
  if (WIFSIGNALED(status)) result.signal = WTERMSIG(status);
  result.out = ReadFile(dir / "command.out");
  result.err = ReadFile(dir / "command.err");
  return result;
}

}  // namespace bathyray::hostile
