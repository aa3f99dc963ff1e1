// The render server's own memory ceiling (render_server --memory-limit-mb): what the
// process uses now (/proc/self/statm), what the machine and the kernel allow it
// (physical memory, a cgroup's memory.max, RLIMIT_AS as `prlimit --as` sets it), and the
// check every admission makes before it promises memory to work: the scene store before a
// scene is uploaded or built, the service before a frame is rendered.
//
// The budgets (scene_store.h, memory_budget.h) count what they promised; the ceiling also
// sees what they cannot count (scratch kept by workers, scenes evicted while a request
// still holds them, fragmentation), so a server refuses work instead of being killed.
//
// Thread safety: all functions and MemoryCeiling's methods may be called concurrently.
#pragma once

#include <atomic>
#include <cstdint>
#include <optional>
#include <string>

namespace bathyray {

struct ProcessMemory {
  uint64_t resident_bytes = 0;  // RSS
  uint64_t virtual_bytes = 0;   // address space (what RLIMIT_AS limits)
};

// This process's use now; zeros where /proc is unreadable.
ProcessMemory ReadProcessMemory();
// The same less the free memory malloc holds for reuse (mallinfo2's fordblks): what
// live allocations take. MemoryCeiling checks this.
ProcessMemory ReadProcessMemoryInUse();
// Peak resident bytes so far (VmHWM of /proc/self/status); 0 where unreadable.
uint64_t ReadPeakResidentBytes();

uint64_t PhysicalMemoryBytes();
// The soft RLIMIT_AS, when one is set.
std::optional<uint64_t> AddressSpaceLimitBytes();
// The memory.max of this process's cgroup (v2) or memory.limit_in_bytes (v1), when set.
std::optional<uint64_t> CgroupMemoryLimitBytes();

// The default --memory-limit-mb: three quarters of what the process may use, the least
// of physical memory, the cgroup's limit and RLIMIT_AS.
uint64_t DefaultMemoryLimitBytes();

class MemoryCeiling {
 public:
  // limit_bytes: resident memory the process must stay under. Throws
  // std::invalid_argument when 0.
  explicit MemoryCeiling(uint64_t limit_bytes);

  // "" when `bytes` more fit now (ReadProcessMemoryInUse), under limit_bytes (resident) and, where RLIMIT_AS is
  // set, under it (address space, less a margin for thread stacks and libraries); else
  // why, naming the limit and the use: `what` ("x.png: 10 x 10 cells need about 2.0 MiB
  // to build") followed by ", but the server uses ...". Readings
  // are at most kRefreshMs old (a statm read per request would cost more than an echo).
  std::string Check(uint64_t bytes, const std::string& what) const;

  uint64_t limit_bytes() const { return limit_bytes_; }

  static constexpr int64_t kRefreshMs = 50;
  // Address space kept free under RLIMIT_AS for what admission does not see.
  static constexpr uint64_t kAddressSpaceMarginBytes = 128ull << 20;

 private:
  ProcessMemory Reading() const;

  uint64_t limit_bytes_;
  std::optional<uint64_t> address_space_limit_;
  mutable std::atomic<int64_t> read_at_ms_{-1000};
  mutable std::atomic<uint64_t> resident_bytes_{0};
  mutable std::atomic<uint64_t> virtual_bytes_{0};
};

}  // namespace bathyray
