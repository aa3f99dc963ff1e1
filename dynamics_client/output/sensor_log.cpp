#include "dynamics_client/output/sensor_log.h"

#include <google/protobuf/util/json_util.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <optional>
#include <stdexcept>

#include "dynamics_client/output/camera_log.h"
#include "dynamics_client/output/csv_writer.h"
#include "dynamics_client/output/image_codec.h"
#include "dynamics_client/output/side_scan_waterfall.h"
#include "dynamics_client/output/sonar_fan_image.h"
#include "proto/number_text.h"
#include "proto/ply_header.h"

namespace bathyray {
namespace {

// Every frame's full result as protobuf JSON, one per line.
class JsonlWriter {
 public:
  explicit JsonlWriter(const std::string& path) : path_(path), out_(path) {
    if (!out_) throw std::runtime_error(path + ": cannot open for writing");
    options_.preserve_proto_field_names = true;
    options_.always_print_primitive_fields = true;
  }
  void Add(const google::protobuf::Message& message) {
    line_.clear();
    (void)google::protobuf::util::MessageToJsonString(message, &line_, options_);
    out_ << line_ << '\n';
  }
  void Close() {
    out_.close();
    if (!out_) throw std::runtime_error(path_ + ": write failed");
  }

 private:
  std::string path_;
  std::ofstream out_;
  google::protobuf::util::JsonPrintOptions options_;
  std::string line_;
};

// Running min / mean / max of ranges.
struct RangeStats {
  uint64_t count = 0;
  double sum_m = 0.0;
  void Add(double range_m, SensorSummary* s) {
    s->min_range_m = count == 0 ? range_m : std::min(s->min_range_m, range_m);
    s->max_range_m = count == 0 ? range_m : std::max(s->max_range_m, range_m);
    sum_m += range_m;
    ++count;
  }
  void Finish(SensorSummary* s) const {
    if (count > 0) s->mean_range_m = sum_m / static_cast<double>(count);
  }
};

// The parts every kind shares: CSV, JSONL and the counts.
class LogBase : public SensorLog {
 protected:
  LogBase(const v1::SensorConfig& config, const std::string& base_path, const char* kind,
          const char* header)
      : base_(base_path), csv_(base_path + ".csv", header), jsonl_(base_path + ".jsonl") {
    summary_.name = config.name();
    summary_.kind = kind;
  }
  void Count(const v1::RenderResult& frame, bool late) {
    ++summary_.frames;
    if (frame.status_code() != 0) ++summary_.failed;
    if (late) ++summary_.late;
    jsonl_.Add(frame);
  }
  SensorSummary FinishBase() {
    csv_.Close();
    jsonl_.Close();
    return summary_;
  }
  std::string base_;
  CsvWriter csv_;
  JsonlWriter jsonl_;
  SensorSummary summary_;
};

class EchoSounderLog final : public LogBase {
 public:
  EchoSounderLog(const v1::SensorConfig& config, const std::string& base)
      : LogBase(config, base, "echo_sounder", kEchoSounderCsvHeader) {}

  void Add(const v1::RenderResult& frame, bool late) override {
    Count(frame, late);
    const v1::EchoSounderResult& echo = frame.echo_sounder();
    if (echo.has_return()) {
      ranges_.Add(echo.range_m(), &summary_);
      ++summary_.returns;
    }
    csv_.Add(echo.t_s()).Add(frame.sequence()).Add(static_cast<uint64_t>(frame.status_code()))
        .Add(static_cast<uint64_t>(echo.has_return() ? 1 : 0)).Add(echo.range_m())
        .Add(echo.two_way_travel_time_s());
    for (int k = 0; k < 3; ++k) {
      if (echo.hit_ned_m_size() == 3) {
        csv_.Add(echo.hit_ned_m(k));
      } else {
        csv_.Add(std::string_view{});  // no return: no hit point
      }
    }
    csv_.Add(static_cast<uint64_t>(echo.object_id())).Add(static_cast<uint64_t>(echo.rays_hit()))
        .Add(static_cast<uint64_t>(late ? 1 : 0));
    csv_.EndRow();
  }

  SensorSummary Finish() override {
    ranges_.Finish(&summary_);
    return FinishBase();
  }

 private:
  RangeStats ranges_;
};

// The waterfall (output/side_scan_waterfall.h): rows are pings in time order; port on the
// left (far to near), starboard on the right (near to far), so nadir is in the middle.
// Grey levels map the spec's quantisation range of dB linearly onto 0..255 (kDivide);
// failed pings are black rows. PNG with OpenCV's default compression, as it always was.
class SideScanLog final : public LogBase {
 public:
  SideScanLog(const v1::SensorConfig& config, const std::string& base)
      : LogBase(config, base, "side_scan", kSideScanCsvHeader),
        grey_(config.side_scan().signal().quantisation_min_db(),
              std::max(1e-9, config.side_scan().signal().quantisation_max_db() -
                                 config.side_scan().signal().quantisation_min_db()),
              8, DbGreyScale::Fraction::kDivide) {
    if (config.side_scan().samples_per_channel() > 0) {
      waterfall_.emplace(config.side_scan().samples_per_channel());
    }
  }

  void Add(const v1::RenderResult& frame, bool late) override {
    Count(frame, late);
    const v1::SideScanResult& ping = frame.side_scan();
    if (frame.status_code() == 0) ++summary_.returns;
    csv_.Add(ping.t_s()).Add(frame.sequence()).Add(static_cast<uint64_t>(frame.status_code()))
        .Add(static_cast<uint64_t>(ping.port_size())).Add(ping.sample_spacing_m())
        .Add(ping.rays_traced()).Add(static_cast<uint64_t>(late ? 1 : 0));
    csv_.EndRow();
    if (!waterfall_) return;
    const size_t n = waterfall_->samples_per_channel();
    if (static_cast<size_t>(ping.port_size()) != n || static_cast<size_t>(ping.starboard_size()) != n) {
      waterfall_->AddBlankRow();
      return;
    }
    waterfall_->AddPing(std::span<const float>(ping.port().data(), n),
                        std::span<const float>(ping.starboard().data(), n), grey_);
  }

  SensorSummary Finish() override {
    SensorSummary summary = FinishBase();
    if (waterfall_ && waterfall_->rows() > 0) {
      WritePngFile(base_ + "_waterfall.png", waterfall_->View());
    }
    return summary;
  }

 private:
  DbGreyScale grey_;
  std::optional<WaterfallImage<uint8_t>> waterfall_;
};

// NAME.ply: ASCII PLY of every valid detection in NED: x north, y east, z down
// (metres), the beam's intensity (dB), its ping index and beam index. The vertex
// count is known only at the end, so the body is spooled to NAME.ply.part first.
class MultibeamLog final : public LogBase {
 public:
  MultibeamLog(const v1::SensorConfig& config, const std::string& base)
      : LogBase(config, base, "multibeam", kMultibeamCsvHeader),
        body_path_(base + ".ply.part"), body_(body_path_) {
    if (!body_) throw std::runtime_error(body_path_ + ": cannot open for writing");
  }

  void Add(const v1::RenderResult& frame, bool late) override {
    Count(frame, late);
    const v1::MultibeamResult& ping = frame.multibeam();
    uint64_t valid = 0;
    double min_depth = 0.0, max_depth = 0.0;
    for (int b = 0; b < ping.beams_size(); ++b) {
      const v1::MultibeamBeam& beam = ping.beams(b);
      if (!beam.valid() || beam.point_ned_m_size() != 3) continue;
      const double depth = beam.point_ned_m(2);
      min_depth = valid == 0 ? depth : std::min(min_depth, depth);
      max_depth = valid == 0 ? depth : std::max(max_depth, depth);
      ranges_.Add(beam.range_m(), &summary_);
      ++valid;
      // intensity_db is a float written through double, as the file always has.
      body_ << ExactNumber(beam.point_ned_m(0)) << ' ' << ExactNumber(beam.point_ned_m(1)) << ' '
            << ExactNumber(beam.point_ned_m(2)) << ' '
            << ExactNumber(static_cast<double>(beam.intensity_db())) << ' '
            << ping_index_ << ' ' << b << '\n';
    }
    ++ping_index_;
    points_ += valid;
    if (valid > 0) ++summary_.returns;
    csv_.Add(ping.t_s()).Add(frame.sequence()).Add(static_cast<uint64_t>(frame.status_code()))
        .Add(static_cast<uint64_t>(ping.beams_size())).Add(valid);
    if (valid > 0) {
      csv_.Add(min_depth).Add(max_depth);
    } else {
      csv_.Add(std::string_view{}).Add(std::string_view{});
    }
    csv_.Add(ping.rays_traced()).Add(static_cast<uint64_t>(late ? 1 : 0));
    csv_.EndRow();
  }

  SensorSummary Finish() override {
    ranges_.Finish(&summary_);
    SensorSummary summary = FinishBase();
    body_.close();
    if (!body_) throw std::runtime_error(body_path_ + ": write failed");
    const std::string path = base_ + ".ply";
    std::ofstream ply(path, std::ios::binary);
    ply << PlyVertexHeader("ascii", "Bathyray multibeam detections, NED metres", points_,
                           {{"double", "x"},
                            {"double", "y"},
                            {"double", "z"},
                            {"float", "intensity_db"},
                            {"uint", "ping"},
                            {"uint", "beam"}});
    std::ifstream body(body_path_, std::ios::binary);
    if (points_ > 0) ply << body.rdbuf();
    body.close();
    ply.close();
    if (!ply) throw std::runtime_error(path + ": write failed");
    std::error_code ignored;
    std::filesystem::remove(body_path_, ignored);
    return summary;
  }

 private:
  std::string body_path_;
  std::ofstream body_;
  uint64_t points_ = 0;
  uint64_t ping_index_ = 0;
  RangeStats ranges_;
};

// NAME.png: the fan of the last rendered frame (every frame is in NAME.jsonl).
class FlsLog final : public LogBase {
 public:
  FlsLog(const v1::SensorConfig& config, const std::string& base)
      : LogBase(config, base, "fls", kFlsCsvHeader), style_(FanStyleOf(config.fls().signal())) {}

  void Add(const v1::RenderResult& frame, bool late) override {
    Count(frame, late);
    const v1::ImagingSonarResult& image = frame.fls();
    const bool ok = frame.status_code() == 0 && image.image_db_size() > 0;
    float max_db = 0.0f;
    if (ok) {
      ++summary_.returns;
      max_db = *std::max_element(image.image_db().begin(), image.image_db().end());
      last_ = image;
    }
    csv_.Add(image.t_s()).Add(frame.sequence()).Add(static_cast<uint64_t>(frame.status_code()))
        .Add(static_cast<uint64_t>(image.bearings_rad_size())).Add(static_cast<uint64_t>(image.bin_count()))
        .Add(image.bin_size_m());
    if (ok) {
      csv_.Add(static_cast<double>(max_db));
    } else {
      csv_.Add(std::string_view{});
    }
    csv_.Add(image.rays_traced()).Add(static_cast<uint64_t>(late ? 1 : 0));
    csv_.EndRow();
  }

  SensorSummary Finish() override {
    SensorSummary summary = FinishBase();
    if (last_.image_db_size() > 0) WriteFanPng(DrawFan(FanImageOf(last_), style_), base_ + ".png");
    return summary;
  }

 private:
  FanStyle style_;
  v1::ImagingSonarResult last_;
};

// MSIS and profiler: a CSV row per ping (its first return), the scan image at the end.
class ScanLog final : public LogBase {
 public:
  ScanLog(const v1::SensorConfig& config, const std::string& base, const v1::ScanningSonarSpec& spec,
          const char* kind)
      : LogBase(config, base, kind, kScanCsvHeader), spec_(spec), style_(FanStyleOf(spec.signal())) {}

  void Add(const v1::RenderResult& frame, bool late) override {
    Count(frame, late);
    const v1::ScanningSonarResult& ping = frame.scanning_sonar();
    const bool ok = frame.status_code() == 0;
    if (ok && ping.detected()) {
      ++summary_.returns;
      ranges_.Add(ping.first_return_range_m(), &summary_);
    }
    csv_.Add(ping.t_s()).Add(frame.sequence()).Add(static_cast<uint64_t>(frame.status_code()))
        .Add(ping.ping_index()).Add(ping.head_angle_rad())
        .Add(static_cast<uint64_t>(ping.detected() ? 1 : 0));
    if (ping.detected() && ping.first_return_ned_m_size() == 3) {
      csv_.Add(ping.first_return_range_m());
      for (double v : ping.first_return_ned_m()) csv_.Add(v);
    } else {
      for (int i = 0; i < 4; ++i) csv_.Add(std::string_view{});
    }
    csv_.Add(ping.rays_traced()).Add(static_cast<uint64_t>(late ? 1 : 0));
    csv_.EndRow();
    if (!ok || ping.echo_db_size() == 0) return;
    if (!scan_) scan_.emplace(spec_.sector_start_rad(), spec_.step_angle_rad(), ping.bin_count(), ping.bin_size_m());
    scan_->AddPing(ping.head_angle_rad(), std::span<const float>(ping.echo_db().data(), ping.echo_db_size()));
  }

  SensorSummary Finish() override {
    ranges_.Finish(&summary_);
    SensorSummary summary = FinishBase();
    if (scan_ && scan_->pings() > 0) WriteFanPng(DrawScan(scan_->View(), style_), base_ + ".png");
    return summary;
  }

 private:
  v1::ScanningSonarSpec spec_;
  FanStyle style_;
  std::optional<ScanImage> scan_;
  RangeStats ranges_;
};

// Camera frames: numbered image files and a CSV (output/camera_log.h).
class CameraSensorLog final : public SensorLog {
 public:
  CameraSensorLog(const v1::SensorConfig& config, const std::string& base)
      : log_(config, base) {}
  void Add(const v1::RenderResult& frame, bool late) override {
    if (late) ++late_;
    log_.Add(frame);
  }
  SensorSummary Finish() override {
    SensorSummary summary = log_.Finish();
    summary.late = late_;
    return summary;
  }

 private:
  CameraLog log_;
  uint64_t late_ = 0;
};

}  // namespace

std::unique_ptr<SensorLog> MakeSensorLog(const v1::SensorConfig& config,
                                         const std::string& base_path) {
  switch (config.spec_case()) {
    case v1::SensorConfig::kEchoSounder:
      return std::make_unique<EchoSounderLog>(config, base_path);
    case v1::SensorConfig::kSideScan:
      return std::make_unique<SideScanLog>(config, base_path);
    case v1::SensorConfig::kMultibeam:
      return std::make_unique<MultibeamLog>(config, base_path);
    case v1::SensorConfig::kCamera:
      return std::make_unique<CameraSensorLog>(config, base_path);
    case v1::SensorConfig::kFls:
      return std::make_unique<FlsLog>(config, base_path);
    case v1::SensorConfig::kMsis:
      return std::make_unique<ScanLog>(config, base_path, config.msis(), "msis");
    case v1::SensorConfig::kProfiler:
      return std::make_unique<ScanLog>(config, base_path, config.profiler(), "profiler");
    default:
      break;
  }
  throw std::invalid_argument("sensor '" + config.name() + "' is not a rendered sensor kind");
}

SensorSummary WriteSensorLog(const v1::SensorConfig& config,
                             std::span<const v1::RenderResult* const> frames,
                             const std::string& base_path) {
  auto log = MakeSensorLog(config, base_path);
  for (const v1::RenderResult* frame : frames) log->Add(*frame, /*late=*/false);
  return log->Finish();
}

}  // namespace bathyray
