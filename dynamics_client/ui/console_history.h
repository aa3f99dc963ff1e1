// What a browser that connects late is sent first (ConsoleHistory): every update the
// other browsers were sent, kept as it goes out (Keep) — the whole track (older half
// thinned past kMaxTrackPoints), coverage and log, the last max_states states, and per
// interface the last max_waterfall_rows side-scan rows and the newest camera image.
// So history + the updates after it is exactly what an early browser saw.
//
// Thread safety: none; ConsoleModel calls it under its mutex.
#pragma once

#include <cstdint>
#include <deque>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "bathyray/v1/console.pb.h"

namespace bathyray {

class ConsoleHistory {
 public:
  ConsoleHistory(size_t max_states, size_t max_waterfall_rows);

  // The description's interfaces, in order: per-interface history goes out in this order.
  void ClearInterfaces();
  void AddInterface(const std::string& name);

  // An update as it is sent; updates of unknown interfaces and descriptions are not kept.
  void Keep(const v1::ConsoleUpdate& update);
  // Appends everything kept to *history.
  void Fill(v1::ConsoleHistory* history) const;

  const std::vector<v1::LogEntry>& log() const { return log_; }
  const v1::ConsoleState* last_state() const { return states_.empty() ? nullptr : &states_.back(); }

 private:
  struct PerInterface {
    std::string name;
    std::deque<std::vector<uint8_t>> waterfall_rows;  // 2 x samples grey levels each
    std::deque<double> waterfall_t_s;
    std::optional<v1::CameraImage> last_camera;
  };
  PerInterface* Find(const std::string& name);
  void KeepWaterfall(const v1::WaterfallRows& rows);

  size_t max_states_;
  size_t max_waterfall_rows_;
  std::vector<v1::TrackPoint> track_;
  std::vector<v1::CoverageSegment> coverage_;
  std::vector<v1::LogEntry> log_;
  std::deque<v1::ConsoleState> states_;
  std::vector<PerInterface> interfaces_;
  std::map<std::string, size_t> index_;
};

}  // namespace bathyray
