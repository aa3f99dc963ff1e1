#include "dynamics_client/dataset/progress_meter.h"

#include <cmath>

namespace bathyray {

ProgressMeter::ProgressMeter(std::FILE* out, bool terminal, uint64_t total, uint64_t already_done)
    : out_(out), terminal_(terminal), total_(total), done_(already_done),
      start_(std::chrono::steady_clock::now()) {}

double ProgressMeter::elapsed_s() const {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
}

double ProgressMeter::items_per_minute() const {
  const double elapsed = elapsed_s();
  return elapsed > 0.0 ? 60.0 * static_cast<double>(done_here_) / elapsed : 0.0;
}

std::string ProgressMeter::StatusText() const {
  char text[160];
  const double rate = items_per_minute();
  const uint64_t left = total_ > done_ ? total_ - done_ : 0;
  if (rate > 0.0) {
    const double eta_s = 60.0 * static_cast<double>(left) / rate;
    if (eta_s >= 3600.0) {
      std::snprintf(text, sizeof(text), "%llu/%llu samples  %.2f/min  ETA %.1f h",
                    static_cast<unsigned long long>(done_), static_cast<unsigned long long>(total_),
                    rate, eta_s / 3600.0);
    } else if (eta_s >= 60.0) {
      std::snprintf(text, sizeof(text), "%llu/%llu samples  %.2f/min  ETA %.0f min",
                    static_cast<unsigned long long>(done_), static_cast<unsigned long long>(total_),
                    rate, std::ceil(eta_s / 60.0));
    } else {
      std::snprintf(text, sizeof(text), "%llu/%llu samples  %.2f/min  ETA %.0f s",
                    static_cast<unsigned long long>(done_), static_cast<unsigned long long>(total_),
                    rate, std::ceil(eta_s));
    }
  } else {
    std::snprintf(text, sizeof(text), "%llu/%llu samples  ETA --",
                  static_cast<unsigned long long>(done_), static_cast<unsigned long long>(total_));
  }
  return text;
}

void ProgressMeter::ItemDone(const std::string& note) {
  ++done_;
  ++done_here_;
  if (terminal_) {
    Redraw();
    return;
  }
  std::fprintf(out_, "dataset: %s%s%s\n", StatusText().c_str(), note.empty() ? "" : "  ", note.c_str());
  std::fflush(out_);
}

void ProgressMeter::Redraw() {
  if (!terminal_) return;
  constexpr int kBarWidth = 30;
  const int filled = total_ > 0 ? static_cast<int>(kBarWidth * done_ / total_) : kBarWidth;
  std::string bar(static_cast<size_t>(filled), '#');
  bar.append(static_cast<size_t>(kBarWidth - filled), '.');
  std::fprintf(out_, "\r[%s] %s   ", bar.c_str(), StatusText().c_str());
  std::fflush(out_);
}

void ProgressMeter::Finish() {
  if (terminal_) {
    Redraw();
    std::fprintf(out_, "\n");
    std::fflush(out_);
  }
}

}  // namespace bathyray
