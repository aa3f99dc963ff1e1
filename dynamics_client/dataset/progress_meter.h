// Progress of a long job: on a terminal a bar redrawn in place ("[####....] 12/100
// samples  3.2/min  ETA 27 min"), otherwise one plain log line per finished item.
// Rate and ETA count only the items done in this run (resumed ones are skipped).
#pragma once

#include <chrono>
#include <cstdint>
#include <cstdio>
#include <string>

namespace bathyray {

class ProgressMeter {
 public:
  // total: items of the job; already_done: skipped (resumed) items.
  ProgressMeter(std::FILE* out, bool terminal, uint64_t total, uint64_t already_done);
  // One item finished; note is appended to its log line (plain mode).
  void ItemDone(const std::string& note);
  // Terminal mode: redraws the bar (call a few times per second).
  void Redraw();
  // Ends the bar's line.
  void Finish();
  double elapsed_s() const;
  double items_per_minute() const;

 private:
  std::string StatusText() const;
  std::FILE* out_;
  bool terminal_;
  uint64_t total_;
  uint64_t done_;
  uint64_t done_here_ = 0;
  std::chrono::steady_clock::time_point start_;
};

}  // namespace bathyray
