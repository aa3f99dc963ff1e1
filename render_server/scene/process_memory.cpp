#include "render_server/scene/process_memory.h"

#include <malloc.h>
#include <sys/resource.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <stdexcept>
#include <string>

#include "render_server/scene/scene_memory_estimate.h"

namespace bathyray {
namespace {

int64_t NowMs() {
  return std::chrono::duration_cast<std::chrono::milliseconds>(
             std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

std::optional<uint64_t> ReadLimitFile(const std::string& path) {
  std::ifstream in(path);
  std::string text;
  if (!(in >> text) || text == "max") return std::nullopt;
  try {
    const uint64_t value = std::stoull(text);
    // cgroup v1 writes "no limit" as a huge page-aligned number.
    if (value >= (1ull << 60)) return std::nullopt;
    return value;
  } catch (const std::exception&) {
    return std::nullopt;
  }
}

}  // namespace

ProcessMemory ReadProcessMemory() {
  ProcessMemory memory;
  std::FILE* file = std::fopen("/proc/self/statm", "r");
  if (file == nullptr) return memory;
  unsigned long long size_pages = 0, resident_pages = 0;
  if (std::fscanf(file, "%llu %llu", &size_pages, &resident_pages) == 2) {
    const uint64_t page = static_cast<uint64_t>(sysconf(_SC_PAGESIZE));
    memory.virtual_bytes = size_pages * page;
    memory.resident_bytes = resident_pages * page;
  }
  std::fclose(file);
  return memory;
}

uint64_t ReadPeakResidentBytes() {
  std::ifstream in("/proc/self/status");
  std::string key;
  while (in >> key) {
    if (key == "VmHWM:") {
      uint64_t kib = 0;
      in >> kib;
      return kib << 10;
    }
    in.ignore(1 << 12, '\n');
  }
  return 0;
}

uint64_t PhysicalMemoryBytes() {
  return static_cast<uint64_t>(sysconf(_SC_PHYS_PAGES)) * static_cast<uint64_t>(sysconf(_SC_PAGESIZE));
}

std::optional<uint64_t> AddressSpaceLimitBytes() {
  rlimit limit{};
  if (getrlimit(RLIMIT_AS, &limit) != 0 || limit.rlim_cur == RLIM_INFINITY) return std::nullopt;
  return static_cast<uint64_t>(limit.rlim_cur);
}

std::optional<uint64_t> CgroupMemoryLimitBytes() {
  // /proc/self/cgroup: "0::/path" (v2) or "N:memory:/path" (v1).
  std::ifstream in("/proc/self/cgroup");
  std::string line;
  while (std::getline(in, line)) {
    const auto first = line.find(':');
    const auto second = line.find(':', first + 1);
    if (first == std::string::npos || second == std::string::npos) continue;
    const std::string controllers = line.substr(first + 1, second - first - 1);
    const std::string path = line.substr(second + 1);
    if (controllers.empty()) {
      if (auto limit = ReadLimitFile("/sys/fs/cgroup" + path + "/memory.max")) return limit;
    } else if (controllers.find("memory") != std::string::npos) {
      if (auto limit = ReadLimitFile("/sys/fs/cgroup/memory" + path + "/memory.limit_in_bytes")) return limit;
    }
  }
  return std::nullopt;
}

uint64_t DefaultMemoryLimitBytes() {
  uint64_t allowed = PhysicalMemoryBytes();
  if (auto cgroup = CgroupMemoryLimitBytes()) allowed = std::min(allowed, *cgroup);
  if (auto address_space = AddressSpaceLimitBytes()) allowed = std::min(allowed, *address_space);
  return allowed / 4 * 3;
}

MemoryCeiling::MemoryCeiling(uint64_t limit_bytes)
    : limit_bytes_(limit_bytes), address_space_limit_(AddressSpaceLimitBytes()) {
  if (limit_bytes_ == 0) throw std::invalid_argument("memory limit must be > 0 bytes");
}

ProcessMemory ReadProcessMemoryInUse() {
  ProcessMemory memory = ReadProcessMemory();
  // Freed memory that malloc keeps (render_server's mallopt thresholds keep a lot, on
  // purpose) is resident and mapped, but the next allocations reuse it.
  const struct mallinfo2 info = mallinfo2();
  memory.resident_bytes -= std::min<uint64_t>(memory.resident_bytes, info.fordblks);
  memory.virtual_bytes -= std::min<uint64_t>(memory.virtual_bytes, info.fordblks);
  return memory;
}

ProcessMemory MemoryCeiling::Reading() const {
  const int64_t now_ms = NowMs();
  if (now_ms - read_at_ms_.load(std::memory_order_relaxed) >= kRefreshMs) {
    const ProcessMemory fresh = ReadProcessMemoryInUse();
    resident_bytes_.store(fresh.resident_bytes, std::memory_order_relaxed);
    virtual_bytes_.store(fresh.virtual_bytes, std::memory_order_relaxed);
    read_at_ms_.store(now_ms, std::memory_order_relaxed);
  }
  return {resident_bytes_.load(std::memory_order_relaxed), virtual_bytes_.load(std::memory_order_relaxed)};
}

std::string MemoryCeiling::Check(uint64_t bytes, const std::string& what) const {
  const ProcessMemory use = Reading();
  if (use.resident_bytes + bytes > limit_bytes_) {
    return what + ", but the server uses " +
           FormatBytes(use.resident_bytes) + " of its memory limit of " + FormatBytes(limit_bytes_) +
           " (--memory-limit-mb)";
  }
  if (address_space_limit_ &&
      use.virtual_bytes + bytes + kAddressSpaceMarginBytes > *address_space_limit_) {
    return what + ", but the server's address space holds " +
           FormatBytes(use.virtual_bytes) + " of its limit of " + FormatBytes(*address_space_limit_) +
           " (RLIMIT_AS)";
  }
  return {};
}

}  // namespace bathyray
