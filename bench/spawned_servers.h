// render_server child processes for load_bench --spawn-servers: K servers on loopback
// port 0, each writing its bound port to a --port-file; started before the parent has
// any threads (fork), stopped with SIGTERM (then SIGKILL) when the owner is destroyed,
// and killed with the parent (PR_SET_PDEATHSIG). SampleProcess reads a process's RSS,
// peak RSS and CPU time from /proc.
//
// Thread safety: one owner thread. Throws std::runtime_error when a child cannot be
// started or does not write its port within 60 s (with the child's log).
#pragma once

#include <fcntl.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

namespace bathyray::load {


struct ProcessSample {
  uint64_t rss_bytes = 0;
  uint64_t hwm_bytes = 0;
  double cpu_s = 0.0;  // user + system
};

inline ProcessSample SampleProcess(pid_t pid) {
  ProcessSample s;
  std::ifstream status("/proc/" + std::to_string(pid) + "/status");
  std::string key;
  while (status >> key) {
    uint64_t kb = 0;
    if (key == "VmRSS:") {
      status >> kb;
      s.rss_bytes = kb * 1024;
    } else if (key == "VmHWM:") {
      status >> kb;
      s.hwm_bytes = kb * 1024;
    }
    status.ignore(1 << 16, '\n');
  }
  std::ifstream stat("/proc/" + std::to_string(pid) + "/stat");
  std::string text((std::istreambuf_iterator<char>(stat)), std::istreambuf_iterator<char>());
  // Fields after the parenthesised command name: state is field 3, utime 14, stime 15.
  const size_t close = text.rfind(')');
  if (close != std::string::npos) {
    std::istringstream fields(text.substr(close + 2));
    std::string field;
    double ticks = 0.0;
    for (int i = 3; i <= 15 && fields >> field; ++i) {
      if (i >= 14) ticks += std::stod(field);
    }
    s.cpu_s = ticks / static_cast<double>(sysconf(_SC_CLK_TCK));
  }
  return s;
}

struct ServerProcess {
  pid_t pid = -1;
  std::string address;
  std::filesystem::path log;
  ProcessSample started, loaded, window_begin, window_end, ended;
};

// K render_server children on loopback port 0; killed (TERM, then KILL) when destroyed.
// They die with this process too (PR_SET_PDEATHSIG).
class SpawnedServers {
 public:
  SpawnedServers(const std::filesystem::path& binary, int count, int threads) {
    char dir_template[] = "/tmp/load_bench_XXXXXX";
    if (mkdtemp(dir_template) == nullptr) throw std::runtime_error("mkdtemp failed");
    dir_ = dir_template;
    try {
      for (int i = 0; i < count; ++i) Start(binary, i, threads);
      WaitForPorts(binary);
    } catch (...) {
      Stop();
      throw;
    }
  }

  ~SpawnedServers() { Stop(); }
  SpawnedServers(const SpawnedServers&) = delete;
  SpawnedServers& operator=(const SpawnedServers&) = delete;

  std::vector<ServerProcess>& servers() { return servers_; }

 private:
  void Start(const std::filesystem::path& binary, int i, int threads) {
    ServerProcess p;
    const std::string port_file = (dir_ / ("port" + std::to_string(i))).string();
    p.log = dir_ / ("server" + std::to_string(i) + ".log");
    std::vector<std::string> args = {binary.string(), "--listen", "127.0.0.1:0", "--port-file",
                                     port_file, "--threads", std::to_string(threads)};
    std::vector<char*> argv;
    for (std::string& a : args) argv.push_back(a.data());
    argv.push_back(nullptr);
    const pid_t parent = getpid();
    p.pid = fork();
    if (p.pid < 0) throw std::runtime_error("fork failed");
    if (p.pid == 0) {
      prctl(PR_SET_PDEATHSIG, SIGTERM);
      if (getppid() != parent) _exit(127);
      const int fd = open(p.log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
      if (fd >= 0) {
        dup2(fd, 1);
        dup2(fd, 2);
      }
      execv(argv[0], argv.data());
      _exit(127);
    }
    servers_.push_back(p);
  }

  void WaitForPorts(const std::filesystem::path& binary) {
    const auto give_up = std::chrono::steady_clock::now() + std::chrono::seconds(60);
    for (size_t i = 0; i < servers_.size(); ++i) {
      const std::filesystem::path port_file = dir_ / ("port" + std::to_string(i));
      while (!std::filesystem::exists(port_file)) {
        int wstatus = 0;
        if (waitpid(servers_[i].pid, &wstatus, WNOHANG) == servers_[i].pid) {
          servers_[i].pid = -1;
          throw std::runtime_error("render_server " + binary.string() +
                                   " exited at start-up; its log:\n" + ReadLog(i));
        }
        if (std::chrono::steady_clock::now() > give_up) {
          throw std::runtime_error("render_server did not write " +
                                   port_file.string() + " within 60 s; its log:\n" + ReadLog(i));
        }
        std::this_thread::sleep_for(std::chrono::milliseconds(20));
      }
      int port = 0;
      std::ifstream(port_file) >> port;
      servers_[i].address = "127.0.0.1:" + std::to_string(port);
      servers_[i].started = SampleProcess(servers_[i].pid);
    }
  }

  void Stop() {
    for (ServerProcess& p : servers_) {
      if (p.pid > 0) kill(p.pid, SIGTERM);
    }
    for (ServerProcess& p : servers_) {
      if (p.pid <= 0) continue;
      const auto give_up = std::chrono::steady_clock::now() + std::chrono::seconds(15);
      int wstatus = 0;
      while (waitpid(p.pid, &wstatus, WNOHANG) == 0) {
        if (std::chrono::steady_clock::now() > give_up) {
          kill(p.pid, SIGKILL);
          waitpid(p.pid, &wstatus, 0);
          break;
        }
        std::this_thread::sleep_for(std::chrono::milliseconds(20));
      }
      p.pid = -1;
    }
    std::error_code ignored;
    std::filesystem::remove_all(dir_, ignored);
  }

  std::string ReadLog(size_t i) const {
    std::ifstream in(servers_[i].log);
    return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  }

  std::filesystem::path dir_;
  std::vector<ServerProcess> servers_;
};

}  // namespace bathyray::load
