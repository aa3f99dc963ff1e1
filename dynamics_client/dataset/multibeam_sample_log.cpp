#include "dynamics_client/dataset/multibeam_sample_log.h"

#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <set>
#include <stdexcept>

#include <nlohmann/json.hpp>

#include "dynamics_client/dataset/dataset_json.h"
#include "dynamics_client/dataset/waterfall_image.h"
#include "proto/ply_header.h"

namespace bathyray {
namespace {

template <typename T>
void AppendLittleEndian(T value, std::string* out) {
  char bytes[sizeof(T)];
  std::memcpy(bytes, &value, sizeof(T));  // the host is little-endian (x86-64, arm64)
  out->append(bytes, sizeof(T));
}

class MultibeamSampleLog : public SensorLog {
 public:
  MultibeamSampleLog(const v1::SensorConfig& config, const SampleContext& context)
      : config_(config), context_(context) {
    std::filesystem::create_directories(context_.Absolute("sensors"));
    const v1::DatasetOutput& out = *context_.output;
    water_column_ = config_.multibeam().water_column() &&
                    (!out.has_water_column_images() || out.water_column_images());
    if (water_column_) {
      std::filesystem::create_directories(context_.Absolute(WaterColumnFolder()));
    }
  }

  void Add(const v1::RenderResult& frame, bool late) override {
    AddWithVehiclePose(frame, late, v1::Pose());
  }

  void AddWithVehiclePose(const v1::RenderResult& frame, bool /*late*/,
                          const v1::Pose& X_WB) override {
    const uint64_t number = frames_++;
    if (frame.status_code() != 0 || !frame.has_multibeam()) {
      ++failed_;
      ++context_.outputs->frames_failed;
      return;
    }
    const v1::MultibeamResult& ping = frame.multibeam();
    uint32_t valid = 0;
    std::set<uint32_t> objects;
    for (int b = 0; b < ping.beams_size(); ++b) {
      const v1::MultibeamBeam& beam = ping.beams(b);
      if (!beam.valid() || beam.point_ned_m_size() != 3) continue;
      ++valid;
      for (int k = 0; k < 3; ++k) AppendLittleEndian(beam.point_ned_m(k), &vertices_);
      AppendLittleEndian(beam.intensity_db(), &vertices_);
      AppendLittleEndian(beam.object_id(), &vertices_);
      AppendLittleEndian(static_cast<uint32_t>(number), &vertices_);
      AppendLittleEndian(static_cast<uint16_t>(b), &vertices_);
      AppendLittleEndian(static_cast<uint8_t>(beam.quality()), &vertices_);
      ++vertex_count_;
      if (beam.object_id() != 0) objects.insert(beam.object_id());
    }
    nlohmann::ordered_json entry = {{"ping", number},
                                    {"t_s", ping.t_s()},
                                    {"vehicle_pose_ned", PoseJson(X_WB)},
                                    {"sensor_pose_ned", PoseJson(ping.sensor_pose_ned())},
                                    {"valid_beams", valid},
                                    {"object_ids", objects}};
    if (water_column_ && ping.bin_count() > 0 &&
        static_cast<size_t>(ping.water_column_db_size()) ==
            static_cast<size_t>(ping.beams_size()) * ping.bin_count()) {
      char name[32];
      std::snprintf(name, sizeof(name), "/%06llu.png", static_cast<unsigned long long>(number));
      const std::string file = WaterColumnFolder() + name;
      WriteWaterColumnPng(context_.Absolute(file), static_cast<uint32_t>(ping.beams_size()),
                          ping.bin_count(), {ping.water_column_db().data(), static_cast<size_t>(ping.water_column_db_size())},
                          context_.image_min_db(), context_.image_max_db());
      entry["water_column"] = file;
      entry["bin_size_m"] = ping.bin_size_m();
    }
    pings_json_.push_back(entry);
    ++rendered_;
  }

  SensorSummary Finish() override {
    const std::string ply = "sensors/" + config_.name() + ".ply";
    const std::string sidecar = "sensors/" + config_.name() + ".json";
    {
      const std::string comment = "Bathyray dataset sample " + context_.sample_name + " multibeam " +
                                  config_.name() + " (NED metres)";
      const std::string header = PlyVertexHeader(
          "binary_little_endian", comment, vertex_count_,
          {{"double", "x"}, {"double", "y"}, {"double", "z"}, {"float", "intensity_db"},
           {"uint", "object_id"}, {"uint", "ping"}, {"ushort", "beam"}, {"uchar", "quality"}});
      std::ofstream file(context_.Absolute(ply), std::ios::binary | std::ios::trunc);
      file << header << vertices_;
      if (!file.flush()) throw std::runtime_error(context_.Absolute(ply) + ": cannot be written");
    }
    nlohmann::ordered_json json;
    json["sample"] = context_.sample_index;
    json["sensor"] = config_.name();
    json["kind"] = "multibeam";
    json["spec"] = ProtoToJson(config_);
    json["point_cloud"] = ply;
    json["points"] = vertex_count_;
    if (water_column_) {
      json["water_column"] = {{"folder", WaterColumnFolder()}, {"min_db", context_.image_min_db()}, {"max_db", context_.image_max_db()},
                              {"layout", "rows = range bins (top = nearest), columns = beams (left = first)"}};
    }
    json["pings"] = pings_json_;
    WriteJsonFile(json, context_.Absolute(sidecar));
    context_.outputs->manifest_rows.push_back(ManifestRow(
        {std::to_string(context_.sample_index), config_.name(), "multibeam", "0",
         pings_json_.empty() ? "0" : FormatJsonDouble(pings_json_.front()["t_s"].get<double>()),
         water_column_ ? context_.Relative(WaterColumnFolder()) : "", "", context_.Relative(ply), "",
         context_.Relative(sidecar), "", "", "0"}));
    SensorSummary summary;
    summary.name = config_.name();
    summary.kind = "multibeam";
    summary.frames = frames_;
    summary.returns = rendered_;
    summary.failed = failed_;
    return summary;
  }

 private:
  std::string WaterColumnFolder() const { return "sensors/" + config_.name() + "_water_column"; }

  v1::SensorConfig config_;
  SampleContext context_;
  bool water_column_ = false;
  std::string vertices_;
  uint64_t vertex_count_ = 0;
  nlohmann::ordered_json pings_json_ = nlohmann::ordered_json::array();
  uint64_t frames_ = 0, rendered_ = 0, failed_ = 0;
};

}  // namespace

std::unique_ptr<SensorLog> MakeMultibeamSampleLog(const v1::SensorConfig& config,
                                                  const SampleContext& context) {
  return std::make_unique<MultibeamSampleLog>(config, context);
}

}  // namespace bathyray
