#include "proto/sibling_tool.h"

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <csignal>
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <stdexcept>
#include <system_error>

extern char** environ;

namespace bathyray {
namespace {

bool IsExecutableFile(const std::string& path) {
  std::error_code error;
  return std::filesystem::is_regular_file(path, error) && access(path.c_str(), X_OK) == 0;
}

std::vector<char*> ArgvPointers(const std::vector<std::string>& argv) {
  std::vector<char*> pointers;
  pointers.reserve(argv.size() + 1);
  for (const std::string& arg : argv) pointers.push_back(const_cast<char*>(arg.c_str()));
  pointers.push_back(nullptr);
  return pointers;
}

std::string FromPath(const std::string& name) {
  const char* path = std::getenv("PATH");
  if (path == nullptr) return {};
  std::string dirs = path;
  size_t begin = 0;
  while (begin <= dirs.size()) {
    const size_t end = std::min(dirs.find(':', begin), dirs.size());
    const std::string dir = dirs.substr(begin, end - begin);
    if (!dir.empty()) {
      const std::string candidate = (std::filesystem::path(dir) / name).string();
      if (IsExecutableFile(candidate)) return candidate;
    }
    begin = end + 1;
  }
  return {};
}

}  // namespace

std::string ExecutableDir() {
  std::error_code error;
  const std::filesystem::path exe = std::filesystem::read_symlink("/proc/self/exe", error);
  return error ? std::string() : exe.parent_path().string();
}

std::vector<std::string> SiblingToolCandidates(const std::string& name) {
  std::vector<std::string> paths;
  const std::filesystem::path exe_dir = ExecutableDir();
  if (!exe_dir.empty()) paths.push_back((exe_dir / name).string());
  const std::string build_path = (std::filesystem::path(BATHYRAY_TOOLS_DIR) / name).string();
  if (paths.empty() || paths.front() != build_path) paths.push_back(build_path);
  paths.push_back("PATH");
  return paths;
}

std::string FindSiblingTool(const std::string& name) {
  for (const std::string& candidate : SiblingToolCandidates(name)) {
    if (candidate == "PATH") return FromPath(name);
    if (IsExecutableFile(candidate)) return candidate;
  }
  return {};
}

std::string RequireSiblingTool(const std::string& name, const std::string& purpose) {
  std::string path = FindSiblingTool(name);
  if (!path.empty()) return path;
  std::string looked;
  for (const std::string& candidate : SiblingToolCandidates(name)) looked += "\n  " + candidate;
  throw std::runtime_error(purpose + " needs the executable " + name +
                           ", which is not installed (looked for:" + looked +
                           "\n); install it beside dynamics_client");
}

int RunToolCapture(const std::string& path, const std::vector<std::string>& argv, std::string* out) {
  int fds[2];
  if (pipe2(fds, O_CLOEXEC) != 0) {
    throw std::runtime_error(path + ": cannot make a pipe: " + std::strerror(errno));
  }
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_adddup2(&actions, fds[1], STDOUT_FILENO);
  std::vector<char*> args = ArgvPointers(argv);
  pid_t pid = 0;
  const int spawned = posix_spawn(&pid, path.c_str(), &actions, nullptr, args.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  close(fds[1]);
  if (spawned != 0) {
    close(fds[0]);
    throw std::runtime_error(path + ": cannot be started: " + std::strerror(spawned));
  }
  out->clear();
  char buffer[1 << 16];
  for (;;) {
    const ssize_t n = read(fds[0], buffer, sizeof buffer);
    if (n > 0) {
      out->append(buffer, static_cast<size_t>(n));
    } else if (n == 0 || errno != EINTR) {
      break;
    }
  }
  close(fds[0]);
  int status = 0;
  while (waitpid(pid, &status, 0) < 0) {
    if (errno != EINTR) throw std::runtime_error(path + ": lost: " + std::strerror(errno));
  }
  if (WIFSIGNALED(status)) return 128 + WTERMSIG(status);
  return WEXITSTATUS(status);
}

int RunTool(const std::string& path, const std::vector<std::string>& argv) {
  posix_spawnattr_t attributes;
  posix_spawnattr_init(&attributes);
  sigset_t defaults;
  sigemptyset(&defaults);
  sigaddset(&defaults, SIGINT);
  sigaddset(&defaults, SIGTERM);
  posix_spawnattr_setsigdefault(&attributes, &defaults);
  posix_spawnattr_setflags(&attributes, POSIX_SPAWN_SETSIGDEF);
  struct sigaction ignore {}, old_int {}, old_term {};
  ignore.sa_handler = SIG_IGN;
  sigemptyset(&ignore.sa_mask);
  sigaction(SIGINT, &ignore, &old_int);
  sigaction(SIGTERM, &ignore, &old_term);
  std::vector<char*> args = ArgvPointers(argv);
  pid_t pid = 0;
  const int spawned = posix_spawn(&pid, path.c_str(), nullptr, &attributes, args.data(), environ);
  posix_spawnattr_destroy(&attributes);
  int status = 0;
  if (spawned == 0) {
    while (waitpid(pid, &status, 0) < 0 && errno == EINTR) {
    }
  }
  sigaction(SIGINT, &old_int, nullptr);
  sigaction(SIGTERM, &old_term, nullptr);
  if (spawned != 0) throw std::runtime_error(path + ": cannot be started: " + std::strerror(spawned));
  if (WIFSIGNALED(status)) return 128 + WTERMSIG(status);
  return WEXITSTATUS(status);
}

void ExecSiblingTool(const std::string& path, const std::vector<std::string>& argv) {
  std::vector<char*> args = ArgvPointers(argv);
  execv(path.c_str(), args.data());
  throw std::runtime_error(path + ": cannot be started: " + std::strerror(errno));
}

}  // namespace bathyray
