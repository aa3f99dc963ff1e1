// Small helpers the dataset writers share for their JSON sidecars and CSV rows, so that
// every file is the same bytes for the same inputs: protobuf messages as JSON with
// sorted keys, poses as {position_m, orientation}, doubles printed shortest round-trip.
#pragma once

#include <string>
#include <vector>

#include <google/protobuf/message.h>
#include <nlohmann/json.hpp>

#include "bathyray/v1/geometry.pb.h"
#include "dynamics_client/dataset/world_generator.h"

namespace bathyray {

// The message as protobuf JSON (proto field names), parsed into nlohmann::json, whose
// objects sort their keys (protobuf prints maps in hash order).
nlohmann::json ProtoToJson(const google::protobuf::Message& message);

nlohmann::json PoseJson(const v1::Pose& pose);

// The extra COCO annotation fields of a world object: object_id, material,
// burial_fraction, sample.
nlohmann::json ObjectAnnotationExtra(const WorldObject& object, uint32_t sample_index);

// Writes json (2-space indent, trailing newline) to path, through a temporary file
// renamed into place. Throws std::runtime_error naming the path.
void WriteJsonFile(const nlohmann::ordered_json& json, const std::string& path);
void WriteTextFile(const std::string& text, const std::string& path);

// A double as the shortest text that reads back to it.
std::string FormatJsonDouble(double value);

// One CSV row (no newline): fields with a comma, quote or newline are quoted.
std::string ManifestRow(const std::vector<std::string>& fields);

}  // namespace bathyray
