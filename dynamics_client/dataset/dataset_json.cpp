#include "dynamics_client/dataset/dataset_json.h"

#include <filesystem>
#include <fstream>
#include <stdexcept>

#include <google/protobuf/util/json_util.h>

namespace bathyray {

nlohmann::json ProtoToJson(const google::protobuf::Message& message) {
  google::protobuf::util::JsonPrintOptions options;
  options.preserve_proto_field_names = true;
  std::string text;
  const auto status = google::protobuf::util::MessageToJsonString(message, &text, options);
  if (!status.ok()) throw std::runtime_error("cannot print " + message.GetTypeName() + " as JSON");
  return nlohmann::json::parse(text);
}

nlohmann::json PoseJson(const v1::Pose& pose) {
  return {{"position_m", {pose.position_m().x(), pose.position_m().y(), pose.position_m().z()}},
          {"orientation_wxyz",
           {pose.orientation().w(), pose.orientation().x(), pose.orientation().y(),
            pose.orientation().z()}}};
}

nlohmann::json ObjectAnnotationExtra(const WorldObject& object, uint32_t sample_index) {
  return {{"object_id", object.object_id},
          {"material", object.material},
          {"burial_fraction", object.burial_fraction},
          {"sample", sample_index}};
}

void WriteTextFile(const std::string& text, const std::string& path) {
  const std::string tmp = path + ".tmp";
  {
    std::ofstream file(tmp, std::ios::binary | std::ios::trunc);
    if (!file) throw std::runtime_error(path + ": cannot be written");
    file << text;
    if (!file.flush()) throw std::runtime_error(path + ": cannot be written");
  }
  std::error_code error;
  std::filesystem::rename(tmp, path, error);
  if (error) throw std::runtime_error(path + ": cannot be written: " + error.message());
}

void WriteJsonFile(const nlohmann::ordered_json& json, const std::string& path) {
  WriteTextFile(json.dump(2) + "\n", path);
}

std::string FormatJsonDouble(double value) { return nlohmann::json(value).dump(); }

std::string ManifestRow(const std::vector<std::string>& fields) {
  std::string row;
  for (size_t i = 0; i < fields.size(); ++i) {
    if (i > 0) row.push_back(',');
    const std::string& field = fields[i];
    if (field.find_first_of(",\"\n") == std::string::npos) {
      row.append(field);
      continue;
    }
    row.push_back('"');
    for (char c : field) {
      if (c == '"') row.push_back('"');
      row.push_back(c);
    }
    row.push_back('"');
  }
  return row;
}

}  // namespace bathyray
