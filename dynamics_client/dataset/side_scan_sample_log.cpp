#include "dynamics_client/dataset/side_scan_sample_log.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>
#include <numbers>
#include <optional>
#include <span>
#include <stdexcept>

#include <nlohmann/json.hpp>

#include "dynamics_client/dataset/dataset_json.h"
#include "dynamics_client/dataset/mask_instances.h"
#include "dynamics_client/dataset/waterfall_image.h"
#include "dynamics_client/dataset/xtf_writer.h"
#include "dynamics_client/dataset/yolo_writer.h"
#include "proto/frames.h"
#include "proto/geodesy.h"
#include "proto/proto_conversions.h"
#include "render_server/acoustic/seawater.h"

namespace bathyray {
namespace {

using std::numbers::pi;

struct PingRecord {
  double t_s = 0.0;
  v1::Pose X_WB;
  v1::Pose port_pose_ned;
  v1::Pose starboard_pose_ned;
  double altitude_m = 0.0;
};

// The mask value of one sample: the object id hit, 0 the seabed, 65535 nothing hit
// (the water column before the first bottom return, beyond the seabed's reach).
uint16_t TruthId(const v1::SampleTruth& truth) {
  if (truth.hit_ned_m_size() == 0) return 65535;
  return static_cast<uint16_t>(std::min<uint32_t>(truth.object_id(), 65534));
}

class SideScanSampleLog : public SensorLog {
 public:
  SideScanSampleLog(const v1::SensorConfig& config, const SampleContext& context)
      : config_(config),
        context_(context),
        spec_(config.side_scan()),
        waterfall_(spec_.samples_per_channel()) {
    port_ids_.resize(spec_.samples_per_channel());
    starboard_ids_.resize(spec_.samples_per_channel());
    std::filesystem::create_directories(context_.Absolute("sensors"));
  }

  void Add(const v1::RenderResult& frame, bool late) override {
    AddWithVehiclePose(frame, late, v1::Pose());
  }

  void AddWithVehiclePose(const v1::RenderResult& frame, bool /*late*/,
                          const v1::Pose& X_WB) override {
    ++frames_;
    if (frame.status_code() != 0 || !frame.has_side_scan()) {
      ++failed_;
      ++context_.outputs->frames_failed;
      return;
    }
    const v1::SideScanResult& ping = frame.side_scan();
    const size_t n = spec_.samples_per_channel();
    if (static_cast<size_t>(ping.port_size()) != n || static_cast<size_t>(ping.starboard_size()) != n) {
      throw std::runtime_error(config_.name() + ": a ping has " + std::to_string(ping.port_size()) +
                               " samples, the spec " + std::to_string(n));
    }
    for (size_t k = 0; k < n; ++k) {
      port_ids_[k] = k < static_cast<size_t>(ping.truth().port_size()) ? TruthId(ping.truth().port(static_cast<int>(k))) : 65535;
      starboard_ids_[k] = k < static_cast<size_t>(ping.truth().starboard_size())
                              ? TruthId(ping.truth().starboard(static_cast<int>(k)))
                              : 65535;
    }
    waterfall_.AddPing({ping.port().data(), n}, {ping.starboard().data(), n}, port_ids_, starboard_ids_);
    sample_spacing_m_ = ping.sample_spacing_m();
    PingRecord record;
    record.t_s = ping.t_s();
    record.X_WB = X_WB;
    record.port_pose_ned = ping.port_pose_ned();
    record.starboard_pose_ned = ping.starboard_pose_ned();
    const Eigen::Vector3d p = ToEigen(X_WB.position_m());
    record.altitude_m = context_.world->SeabedDepthAt(p.x(), p.y()) - p.z();
    pings_.push_back(record);
    quantised_port_.insert(quantised_port_.end(), ping.port_quantised().begin(), ping.port_quantised().end());
    quantised_starboard_.insert(quantised_starboard_.end(), ping.starboard_quantised().begin(),
                                ping.starboard_quantised().end());
    if (static_cast<size_t>(ping.port_quantised_size()) != n) has_quantised_ = false;
  }

  SensorSummary Finish() override {
    SensorSummary summary;
    summary.name = config_.name();
    summary.kind = "side_scan";
    summary.frames = frames_;
    summary.returns = pings_.size();
    summary.failed = failed_;
    if (pings_.empty()) return summary;

    const v1::DatasetOutput& out = *context_.output;
    const uint32_t bits = out.side_scan_bits() == 16 ? 16 : 8;
    const double min_db = context_.image_min_db();
    const double max_db = context_.image_max_db();
    const std::string base = "sensors/" + config_.name();
    const std::string image = base + "_waterfall.png", mask = base + "_mask.png",
                      db = base + "_db.npy", labels = base + "_waterfall.txt",
                      xtf = base + ".xtf", sidecar = base + ".json";
    waterfall_.WritePng(context_.Absolute(image), bits, min_db, max_db);
    waterfall_.WriteMaskPng(context_.Absolute(mask));
    waterfall_.WriteDbNpy(context_.Absolute(db));
    const bool write_xtf = !out.has_xtf() || out.xtf();
    if (write_xtf) WriteXtfFile(context_.Absolute(xtf));

    const uint32_t width = static_cast<uint32_t>(waterfall_.width());
    const uint32_t height = static_cast<uint32_t>(waterfall_.rows());
    const std::vector<MaskInstance> all = FindMaskInstances(waterfall_.ids(), width, height, 1);
    std::vector<MaskInstance> labelled;
    for (const MaskInstance& instance : all) {
      if (instance.pixel_count >= context_.min_label_pixels() && context_.FindObject(instance.object_id)) {
        labelled.push_back(instance);
      }
    }
    std::map<uint32_t, uint32_t> class_index;
    for (const WorldObject& object : context_.world->objects) class_index[object.object_id] = object.category_id - 1;
    WriteYoloLabels(context_.Absolute(labels), labelled,
                    [&](uint32_t id) { return class_index.at(id); }, width, height);

    nlohmann::json image_extra = {{"sample", context_.sample_index},
                                  {"sensor", config_.name()},
                                  {"kind", "side_scan"},
                                  {"pings", height},
                                  {"sample_spacing_m", sample_spacing_m_}};
    SampleOutputs& outputs = *context_.outputs;
    const uint64_t image_id = outputs.side_scan_coco.AddImage(context_.Relative(image), width, height, image_extra);
    for (const MaskInstance& instance : labelled) {
      const WorldObject& object = *context_.FindObject(instance.object_id);
      outputs.side_scan_coco.AddAnnotation(
          image_id, object.category_id, instance,
          MaskRle(waterfall_.ids(), width, height, instance),
          ObjectAnnotationExtra(object, context_.sample_index));
      ++outputs.labels_per_class[object.class_name];
    }
    ++outputs.images;
    outputs.manifest_rows.push_back(ManifestRow(
        {std::to_string(context_.sample_index), config_.name(), "side_scan", "0",
         FormatJsonDouble(pings_.front().t_s), context_.Relative(image), context_.Relative(mask),
         context_.Relative(db) + (write_xtf ? ";" + context_.Relative(xtf) : std::string()),
         context_.Relative(labels), context_.Relative(sidecar), std::to_string(width),
         std::to_string(height), std::to_string(labelled.size())}));

    WriteSidecar(context_.Absolute(sidecar), all, image, mask, db, write_xtf ? xtf : "", bits, min_db, max_db);
    return summary;
  }

 private:
  // Where an object stands for this sensor: see the header's rule.
  std::string ObjectStatus(const WorldObject& object, const std::vector<MaskInstance>& all) const {
    for (const MaskInstance& instance : all) {
      if (instance.object_id == object.object_id && instance.pixel_count >= context_.min_label_pixels()) {
        return "labelled";
      }
    }
    const double half_length_m = 0.5 * std::hypot(object.extent_m.x(), object.extent_m.y());
    const double along_half_rad = 0.5 * spec_.along_track().beamwidth_rad();
    for (const PingRecord& ping : pings_) {
      for (int side = 0; side < 2; ++side) {
        const v1::Pose& pose = side == 0 ? ping.port_pose_ned : ping.starboard_pose_ned;
        const Eigen::Vector3d p_WS = ToEigen(pose.position_m());
        const Eigen::Quaterniond q_WB = ToEigen(ping.X_WB.orientation());
        // Object centre in the body axes, from the transducer.
        const Eigen::Vector3d d_B = q_WB.conjugate() * (object.centre_ned_m - p_WS);
        const double range_m = d_B.norm();
        const bool on_side = side == 0 ? d_B.y() < 0.0 : d_B.y() > 0.0;
        if (!on_side || range_m - half_length_m > spec_.max_range_m()) continue;
        if (std::abs(d_B.x()) <= half_length_m + range_m * std::tan(along_half_rad) + 0.5) {
          return "shadowed";
        }
      }
    }
    return "out_of_swath";
  }

  void WriteXtfFile(const std::string& path) const {
    const uint32_t n = spec_.samples_per_channel();
    const uint32_t bits = spec_.signal().quantisation_bits() > 0 ? spec_.signal().quantisation_bits() : 16;
    XtfFileInfo info;
    info.system_name = "Bathyray";
    info.recording_program = "bathyry";
    // A window of a georeferenced raster: positions on the Earth (NavUnits 3) through the
    // world's local tangent frame; else the local grid.
    std::optional<LocalTangentFrame> geo;
    if (context_.world->window && context_.world->window->geo_origin) {
      geo.emplace(*context_.world->window->geo_origin);
      info.nav_units = XtfNavUnits::kLatLonDegrees;
    }
    info.note = "sample " + context_.sample_name + " " + config_.name().substr(0, 16) +
                (geo ? "; WGS 84 lon/lat, deg" : "; local grid: E = NED y, N = NED x, m");
    const double frequency_khz = spec_.signal().frequency_hz() / 1000.0;
    info.ping_period_s = static_cast<float>(1.0 / config_.rate_hz());
    for (int side = 0; side < 2; ++side) {
      XtfChannel& channel = info.channels[static_cast<size_t>(side)];
      channel.name = side == 0 ? "port" : "starboard";
      channel.type_of_channel = side == 0 ? 1 : 2;
      channel.bytes_per_sample = bits <= 8 ? 1 : 2;
      channel.samples = n;
      channel.frequency_khz = static_cast<float>(frequency_khz);
      channel.horizontal_beam_angle_deg = static_cast<float>(spec_.along_track().beamwidth_rad() * 180.0 / pi);
      channel.vertical_beam_angle_deg = static_cast<float>(spec_.across_track().beamwidth_rad() * 180.0 / pi);
      const auto& transducer = side == 0 ? spec_.port() : spec_.starboard();
      channel.depression_deg = static_cast<float>(transducer.depression_angle_rad() * 180.0 / pi);
      channel.slant_range_m = spec_.max_range_m();
    }
    XtfWriter writer(path, info);
    // Mackenzie's sound speed at the sensor's depth in the sample's water.
    const v1::WaterSpec& water = spec_.signal().water();
    const double temperature_c = water.has_temperature_c() ? water.temperature_c() : 10.0;
    const double salinity_psu = water.has_salinity_psu() ? water.salinity_psu() : 35.0;
    for (size_t i = 0; i < pings_.size(); ++i) {
      const PingRecord& record = pings_[i];
      XtfPing ping;
      ping.ping_number = static_cast<uint32_t>(i + 1);
      ping.unix_time_s = kDatasetEpochUnixS + 3600.0 * context_.sample_index + record.t_s;
      const Eigen::Vector3d p = ToEigen(record.X_WB.position_m());
      if (geo) {
        Eigen::Vector3d lat_lon_height = p;
        geo->GeodeticFromNed(std::span<Eigen::Vector3d>(&lat_lon_height, 1));
        ping.sensor_x = lat_lon_height.y();
        ping.sensor_y = lat_lon_height.x();
      } else {
        ping.sensor_x = p.y();
        ping.sensor_y = p.x();
      }
      ping.ship_x = ping.sensor_x;
      ping.ship_y = ping.sensor_y;
      const RollPitchYaw rpy = RollPitchYawFromQuaternion(ToEigen(record.X_WB.orientation()));
      double heading_deg = rpy.yaw_rad * 180.0 / pi;
      if (heading_deg < 0.0) heading_deg += 360.0;
      ping.heading_deg = static_cast<float>(heading_deg);
      ping.pitch_deg = static_cast<float>(rpy.pitch_rad * 180.0 / pi);
      ping.roll_deg = static_cast<float>(rpy.roll_rad * 180.0 / pi);
      ping.altitude_m = static_cast<float>(record.altitude_m);
      ping.sensor_depth_m = static_cast<float>(p.z());
      const size_t j = i + 1 < pings_.size() ? i + 1 : (i > 0 ? i - 1 : i);
      const double dt_s = std::abs(pings_[j].t_s - record.t_s);
      const double dist_m = (ToEigen(pings_[j].X_WB.position_m()) - p).head<2>().norm();
      ping.speed_knots = static_cast<float>(dt_s > 0.0 ? dist_m / dt_s * 3600.0 / 1852.0 : 0.0);
      ping.sound_velocity_mps = static_cast<float>(
          MackenzieSoundSpeedMps(temperature_c, salinity_psu, std::max(0.0, p.z())));
      ping.port.resize(n);
      ping.starboard.resize(n);
      if (has_quantised_) {
        for (uint32_t k = 0; k < n; ++k) {
          ping.port[k] = static_cast<uint16_t>(quantised_port_[i * n + k]);
          ping.starboard[k] = static_cast<uint16_t>(quantised_starboard_[i * n + k]);
        }
      }
      writer.Add(ping);
    }
    writer.Close();
  }

  void WriteSidecar(const std::string& path, const std::vector<MaskInstance>& all,
                    const std::string& image, const std::string& mask, const std::string& db,
                    const std::string& xtf, uint32_t bits, double min_db, double max_db) const {
    nlohmann::ordered_json json;
    json["sample"] = context_.sample_index;
    json["sensor"] = config_.name();
    json["kind"] = "side_scan";
    json["spec"] = ProtoToJson(config_);
    json["sample_spacing_m"] = sample_spacing_m_;
    json["waterfall"] = {{"image", image},
                         {"bits", bits},
                         {"min_db", min_db},
                         {"max_db", max_db},
                         {"mask", mask},
                         {"db", db},
                         {"width", waterfall_.width()},
                         {"height", waterfall_.rows()},
                         {"layout",
                          "row = ping (top = first); columns: port samples from far (left) to "
                          "near, then starboard from near to far (right); slant range"}};
    if (!xtf.empty()) json["xtf"] = xtf;
    nlohmann::ordered_json objects = nlohmann::ordered_json::array();
    for (const WorldObject& object : context_.world->objects) {
      nlohmann::ordered_json entry = {{"object_id", object.object_id},
                                      {"class_name", object.class_name},
                                      {"status", ObjectStatus(object, all)}};
      for (const MaskInstance& instance : all) {
        if (instance.object_id != object.object_id) continue;
        entry["pixels"] = instance.pixel_count;
        entry["bbox"] = {instance.x_min, instance.y_min, instance.x_max - instance.x_min + 1,
                         instance.y_max - instance.y_min + 1};
      }
      objects.push_back(entry);
    }
    json["objects"] = objects;
    nlohmann::ordered_json pings = nlohmann::ordered_json::array();
    for (const PingRecord& ping : pings_) {
      pings.push_back({{"t_s", ping.t_s},
                       {"vehicle_pose_ned", PoseJson(ping.X_WB)},
                       {"altitude_m", ping.altitude_m},
                       {"port_pose_ned", PoseJson(ping.port_pose_ned)},
                       {"starboard_pose_ned", PoseJson(ping.starboard_pose_ned)}});
    }
    json["pings"] = pings;
    WriteJsonFile(json, path);
  }

  v1::SensorConfig config_;
  SampleContext context_;
  v1::SideScanSpec spec_;
  WaterfallBuilder waterfall_;
  std::vector<uint16_t> port_ids_, starboard_ids_;
  std::vector<PingRecord> pings_;
  std::vector<uint32_t> quantised_port_, quantised_starboard_;
  bool has_quantised_ = true;
  double sample_spacing_m_ = 0.0;
  uint64_t frames_ = 0, failed_ = 0;
};

}  // namespace

std::unique_ptr<SensorLog> MakeSideScanSampleLog(const v1::SensorConfig& config,
                                                 const SampleContext& context) {
  return std::make_unique<SideScanSampleLog>(config, context);
}

}  // namespace bathyray
