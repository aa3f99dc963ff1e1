#include "dynamics_client/ui/console_history.h"

namespace bathyray {
namespace {

constexpr size_t kMaxTrackPoints = 20000;

}  // namespace

ConsoleHistory::ConsoleHistory(size_t max_states, size_t max_waterfall_rows)
    : max_states_(max_states), max_waterfall_rows_(max_waterfall_rows) {}

void ConsoleHistory::ClearInterfaces() { interfaces_.clear(); }

void ConsoleHistory::AddInterface(const std::string& name) {
  index_[name] = interfaces_.size();
  interfaces_.push_back({name, {}, {}, std::nullopt});
}

ConsoleHistory::PerInterface* ConsoleHistory::Find(const std::string& name) {
  const auto it = index_.find(name);
  return it == index_.end() ? nullptr : &interfaces_[it->second];
}

void ConsoleHistory::Keep(const v1::ConsoleUpdate& update) {
  switch (update.update_case()) {
    case v1::ConsoleUpdate::kState:
      states_.push_back(update.state());
      while (states_.size() > max_states_) states_.pop_front();
      break;
    case v1::ConsoleUpdate::kTrack:
      track_.push_back(update.track());
      if (track_.size() > kMaxTrackPoints) {
        // Keep every other point of the older half: the whole run stays on the map.
        std::vector<v1::TrackPoint> thinned;
        for (size_t i = 0; i < track_.size(); ++i) {
          if (i >= track_.size() / 2 || i % 2 == 0) thinned.push_back(track_[i]);
        }
        track_ = std::move(thinned);
      }
      break;
    case v1::ConsoleUpdate::kCoverage:
      coverage_.push_back(update.coverage());
      break;
    case v1::ConsoleUpdate::kLog:
      log_.push_back(update.log());
      break;
    case v1::ConsoleUpdate::kWaterfall:
      KeepWaterfall(update.waterfall());
      break;
    case v1::ConsoleUpdate::kCamera:
      if (PerInterface* camera = Find(update.camera().sensor())) camera->last_camera = update.camera();
      break;
    default:
      break;
  }
}

void ConsoleHistory::KeepWaterfall(const v1::WaterfallRows& rows) {
  PerInterface* sensor = Find(rows.sensor());
  if (sensor == nullptr) return;
  const size_t width = 2 * static_cast<size_t>(rows.samples());
  if (!sensor->waterfall_rows.empty() && sensor->waterfall_rows.back().size() != width) {
    sensor->waterfall_rows.clear();
    sensor->waterfall_t_s.clear();
  }
  for (int r = 0; r < rows.t_s_size(); ++r) {
    const char* bytes = rows.rows().data() + static_cast<size_t>(r) * width;
    sensor->waterfall_rows.emplace_back(bytes, bytes + width);
    sensor->waterfall_t_s.push_back(rows.t_s(r));
  }
  while (sensor->waterfall_rows.size() > max_waterfall_rows_) {
    sensor->waterfall_rows.pop_front();
    sensor->waterfall_t_s.pop_front();
  }
}

void ConsoleHistory::Fill(v1::ConsoleHistory* history) const {
  for (const v1::TrackPoint& point : track_) *history->add_track() = point;
  for (const v1::CoverageSegment& segment : coverage_) *history->add_coverage() = segment;
  for (const v1::LogEntry& entry : log_) *history->add_log() = entry;
  for (const v1::ConsoleState& state : states_) *history->add_states() = state;
  for (const PerInterface& sensor : interfaces_) {
    if (!sensor.waterfall_rows.empty()) {
      v1::WaterfallRows* rows = history->add_waterfall();
      rows->set_sensor(sensor.name);
      rows->set_samples(static_cast<uint32_t>(sensor.waterfall_rows.back().size() / 2));
      for (size_t r = 0; r < sensor.waterfall_rows.size(); ++r) {
        rows->add_t_s(sensor.waterfall_t_s[r]);
        rows->mutable_rows()->append(reinterpret_cast<const char*>(sensor.waterfall_rows[r].data()),
                                     sensor.waterfall_rows[r].size());
      }
    }
    if (sensor.last_camera) *history->add_cameras() = *sensor.last_camera;
  }
}

}  // namespace bathyray
