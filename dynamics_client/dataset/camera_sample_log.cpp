#include "dynamics_client/dataset/camera_sample_log.h"

#include <cstdio>
#include <cstring>
#include <filesystem>
#include <stdexcept>

#include <nlohmann/json.hpp>

#include "dynamics_client/dataset/dataset_json.h"
#include "dynamics_client/dataset/mask_instances.h"
#include "dynamics_client/dataset/yolo_writer.h"
#include "dynamics_client/output/camera_log.h"

namespace bathyray {
namespace {

std::string FrameName(uint64_t frame) {
  char name[32];
  std::snprintf(name, sizeof(name), "%06llu", static_cast<unsigned long long>(frame));
  return name;
}

class CameraSampleLog : public SensorLog {
 public:
  CameraSampleLog(const v1::SensorConfig& config, const SampleContext& context)
      : config_(config), context_(context), folder_("sensors/" + config.name()) {
    std::filesystem::create_directories(context_.Absolute(folder_));
    for (const WorldObject& object : context_.world->objects) {
      class_index_[object.object_id] = object.category_id - 1;
    }
  }

  void Add(const v1::RenderResult& frame, bool late) override {
    AddWithVehiclePose(frame, late, v1::Pose());
  }

  void AddWithVehiclePose(const v1::RenderResult& frame, bool /*late*/,
                          const v1::Pose& X_WB) override {
    const uint64_t number = frames_++;
    if (frame.status_code() != 0 || !frame.has_camera()) {
      ++failed_;
      ++context_.outputs->frames_failed;
      return;
    }
    const v1::CameraResult& camera = frame.camera();
    const uint32_t width = camera.width_px(), height = camera.height_px();
    const std::string stem = folder_ + "/" + FrameName(number);
    const std::string image = stem + "." + ImageExtension(camera.encoding());
    const std::string depth = stem + "_depth.tiff", mask = stem + "_mask.png", labels = stem + ".txt";
    WriteImageBytes(camera.image(), context_.Absolute(image));
    WriteDepthImage(camera.depth(), width, height, context_.Absolute(depth));
    WriteMaskImage(camera.mask(), width, height, context_.Absolute(mask));

    const size_t pixels = static_cast<size_t>(width) * height;
    if (camera.mask().size() != pixels * 2) {
      throw std::runtime_error(config_.name() + ": frame " + std::to_string(number) + " mask holds " +
                               std::to_string(camera.mask().size()) + " bytes, expected " +
                               std::to_string(pixels * 2));
    }
    mask_ids_.resize(pixels);
    std::memcpy(mask_ids_.data(), camera.mask().data(), pixels * 2);  // little-endian host
    const std::vector<MaskInstance> all = FindMaskInstances(mask_ids_, width, height, 1);
    std::vector<MaskInstance> labelled;
    nlohmann::ordered_json seen = nlohmann::ordered_json::array();
    for (const MaskInstance& instance : all) {
      const WorldObject* object = context_.FindObject(instance.object_id);
      if (object == nullptr) continue;
      const bool enough = instance.pixel_count >= context_.min_label_pixels();
      if (enough) labelled.push_back(instance);
      seen.push_back({{"object_id", instance.object_id},
                      {"class_name", object->class_name},
                      {"pixels", instance.pixel_count},
                      {"bbox",
                       {instance.x_min, instance.y_min, instance.x_max - instance.x_min + 1,
                        instance.y_max - instance.y_min + 1}},
                      {"status", enough ? "labelled" : "too_few_pixels"}});
    }
    WriteYoloLabels(context_.Absolute(labels), labelled,
                    [this](uint32_t id) { return class_index_.at(id); }, width, height);

    SampleOutputs& outputs = *context_.outputs;
    const nlohmann::json extra = {{"sample", context_.sample_index},
                                  {"sensor", config_.name()},
                                  {"kind", "camera"},
                                  {"frame", number},
                                  {"t_s", camera.t_s()}};
    const uint64_t image_id = outputs.camera_coco.AddImage(context_.Relative(image), width, height, extra);
    for (const MaskInstance& instance : labelled) {
      const WorldObject& object = *context_.FindObject(instance.object_id);
      outputs.camera_coco.AddAnnotation(
          image_id, object.category_id, instance,
          MaskRle(mask_ids_, width, height, instance),
          ObjectAnnotationExtra(object, context_.sample_index));
      ++outputs.labels_per_class[object.class_name];
    }
    ++outputs.images;
    outputs.manifest_rows.push_back(ManifestRow(
        {std::to_string(context_.sample_index), config_.name(), "camera", std::to_string(number),
         FormatJsonDouble(camera.t_s()), context_.Relative(image), context_.Relative(mask),
         context_.Relative(depth), context_.Relative(labels),
         context_.Relative("sensors/" + config_.name() + ".json"), std::to_string(width),
         std::to_string(height), std::to_string(labelled.size())}));
    frames_json_.push_back({{"frame", number},
                            {"t_s", camera.t_s()},
                            {"image", image},
                            {"depth", depth},
                            {"mask", mask},
                            {"labels", labels},
                            {"vehicle_pose_ned", PoseJson(X_WB)},
                            {"camera_pose_ned", PoseJson(camera.camera_pose_ned())},
                            {"objects", seen}});
    ++rendered_;
  }

  SensorSummary Finish() override {
    nlohmann::ordered_json json;
    json["sample"] = context_.sample_index;
    json["sensor"] = config_.name();
    json["kind"] = "camera";
    json["spec"] = ProtoToJson(config_);
    json["frames"] = frames_json_;
    WriteJsonFile(json, context_.Absolute("sensors/" + config_.name() + ".json"));
    SensorSummary summary;
    summary.name = config_.name();
    summary.kind = "camera";
    summary.frames = frames_;
    summary.returns = rendered_;
    summary.failed = failed_;
    return summary;
  }

 private:
  v1::SensorConfig config_;
  SampleContext context_;
  std::string folder_;
  std::map<uint32_t, uint32_t> class_index_;
  std::vector<uint16_t> mask_ids_;
  nlohmann::ordered_json frames_json_ = nlohmann::ordered_json::array();
  uint64_t frames_ = 0, rendered_ = 0, failed_ = 0;
};

}  // namespace

std::unique_ptr<SensorLog> MakeCameraSampleLog(const v1::SensorConfig& config,
                                               const SampleContext& context) {
  return std::make_unique<CameraSampleLog>(config, context);
}

}  // namespace bathyray
