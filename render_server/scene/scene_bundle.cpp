#include "render_server/scene/scene_bundle.h"

#include <algorithm>
#include <stdexcept>

#include "render_server/scene/text_scan.h"

namespace bathyray {
namespace {

std::string CheckFile(const v1::SceneFile& file, const std::string& field, bool wants_sidecar) {
  if (file.name().empty()) return field + ".name must be set";
  if (file.content().empty()) {
    return field + " '" + file.name() +
           "' has no content (a bundle carries file bytes, not server-side names)";
  }
  if (wants_sidecar && file.sidecar_content().empty()) {
    return field + ".sidecar_content of '" + file.name() +
           "' is empty (a .png heightmap needs its sidecar YAML inline in a bundle)";
  }
  return {};
}

}  // namespace

SceneHashMismatch::SceneHashMismatch(const std::string& field, std::string expected_id,
                                     std::string actual_id)
    : SceneInputError(field + " '" + expected_id +
                      "' does not match the scene's content, which hashes to '" + actual_id + "'"),
      expected_id_(std::move(expected_id)),
      actual_id_(std::move(actual_id)) {}

bool IsSceneId(const std::string& id) {
  return id.size() == 64 && std::all_of(id.begin(), id.end(), [](char c) {
           return (c >= '0' && c <= '9') || (c >= 'a' && c <= 'f');
         });
}

std::string FindFileWithoutContent(const v1::SceneDescription& scene) {
  const v1::SceneFile& terrain = scene.terrain().file();
  std::string error =
      CheckFile(terrain, "scene.terrain.file", LowercaseExtension(terrain.name()) == ".png");
  if (error.empty() && scene.terrain().has_material_map()) {
    error = CheckFile(scene.terrain().material_map().file(), "scene.terrain.material_map.file", false);
  }
  for (int i = 0; error.empty() && i < scene.objects_size(); ++i) {
    error =
        CheckFile(scene.objects(i).mesh(), "scene.objects[" + std::to_string(i) + "].mesh", false);
  }
  return error;
}

std::vector<v1::SceneUploadChunk> ChunkSceneBundle(const v1::SceneDescription& scene,
                                                   const std::string& scene_id,
                                                   size_t chunk_bytes) {
  if (chunk_bytes == 0) throw std::invalid_argument("ChunkSceneBundle: chunk_bytes must be >= 1");
  if (!IsSceneId(scene_id)) {
    throw std::invalid_argument("scene_id '" + scene_id + "' is not 64 lower-case hex characters");
  }
  if (std::string error = FindFileWithoutContent(scene); !error.empty()) {
    throw std::invalid_argument(error);
  }
  const std::string bytes = scene.SerializeAsString();
  std::vector<v1::SceneUploadChunk> chunks;
  chunks.reserve((bytes.size() + chunk_bytes - 1) / chunk_bytes);
  for (size_t offset = 0; offset < bytes.size(); offset += chunk_bytes) {
    v1::SceneUploadChunk& chunk = chunks.emplace_back();
    chunk.set_scene_id(scene_id);
    chunk.set_total_bytes(bytes.size());
    chunk.set_offset(offset);
    chunk.set_data(bytes.substr(offset, chunk_bytes));
  }
  return chunks;
}

SceneBundleAssembler::SceneBundleAssembler(uint64_t max_bundle_bytes,
                                           std::function<void(uint64_t total_bytes)> admit)
    : max_bundle_bytes_(max_bundle_bytes), admit_(std::move(admit)) {}

void SceneBundleAssembler::CheckUsable() const {
  if (spent_) {
    throw SceneInputError("scene_upload: bundle '" + scene_id_ +
                          "' was refused or finished already; start a new bundle");
  }
}

bool SceneBundleAssembler::Add(const v1::SceneUploadChunk& chunk) {
  CheckUsable();
  spent_ = true;  // until this chunk is accepted
  const uint64_t received = received_bytes_;
  if (total_bytes_ == 0) {
    if (!IsSceneId(chunk.scene_id())) {
      throw SceneInputError("scene_upload.scene_id '" + chunk.scene_id() +
                            "' is not 64 lower-case hex characters");
    }
    if (chunk.total_bytes() == 0) {
      throw SceneInputError("scene_upload.total_bytes 0 (empty bundle)");
    }
    if (chunk.total_bytes() > max_bundle_bytes_) {
      throw SceneBundleTooLarge("scene_upload.total_bytes " + std::to_string(chunk.total_bytes()) +
                                " exceeds the server's limit of " +
                                std::to_string(max_bundle_bytes_) + " bytes");
    }
    if (admit_) admit_(chunk.total_bytes());  // before the buffer is reserved
    scene_id_ = chunk.scene_id();
    total_bytes_ = chunk.total_bytes();
    buffer_.reserve(total_bytes_);
  } else {
    if (received == total_bytes_) {
      throw SceneInputError("scene_upload.offset " + std::to_string(chunk.offset()) + ": bundle '" +
                            scene_id_ + "' is complete already (" + std::to_string(total_bytes_) +
                            " bytes)");
    }
    if (chunk.scene_id() != scene_id_) {
      throw SceneInputError("scene_upload.scene_id '" + chunk.scene_id() + "' != '" + scene_id_ +
                            "' announced by the bundle's first chunk");
    }
    if (chunk.total_bytes() != total_bytes_) {
      throw SceneInputError("scene_upload.total_bytes " + std::to_string(chunk.total_bytes()) +
                            " != " + std::to_string(total_bytes_) +
                            " announced by the bundle's first chunk");
    }
  }
  if (chunk.offset() != received) {
    throw SceneInputError("scene_upload.offset " + std::to_string(chunk.offset()) +
                          " != " + std::to_string(received) + " expected");
  }
  if (chunk.data().empty()) {
    throw SceneInputError("scene_upload.data is empty at offset " + std::to_string(received));
  }
  if (chunk.data().size() > total_bytes_ - received) {
    throw SceneInputError("scene_upload.data of " + std::to_string(chunk.data().size()) +
                          " bytes at offset " + std::to_string(received) +
                          " runs past total_bytes " + std::to_string(total_bytes_));
  }
  buffer_.append(chunk.data());
  received_bytes_ += chunk.data().size();
  spent_ = false;
  return received_bytes_ == total_bytes_;
}

v1::SceneDescription SceneBundleAssembler::Finish() {
  CheckUsable();
  spent_ = true;
  if (!complete()) {
    throw SceneInputError("scene_upload: bundle '" + scene_id_ +
                          "' is incomplete: " + std::to_string(received_bytes_) + " of " +
                          std::to_string(total_bytes_) + " bytes received");
  }
  v1::SceneDescription scene;
  const bool parsed = scene.ParseFromString(buffer_);
  std::string().swap(buffer_);
  if (!parsed) {
    throw SceneInputError("scene_upload.data: bundle '" + scene_id_ + "' (" +
                          std::to_string(total_bytes_) +
                          " bytes) does not parse as a bathyray.v1.SceneDescription");
  }
  if (std::string error = FindFileWithoutContent(scene); !error.empty()) {
    throw SceneInputError(error);
  }
  if (std::string error = ValidateSceneDescription(scene); !error.empty()) {
    throw SceneInputError(error);
  }
  std::string actual_id = ComputeSceneId(scene);
  if (actual_id != scene_id_) {
    throw SceneHashMismatch("scene_upload.scene_id", scene_id_, std::move(actual_id));
  }
  return scene;
}

}  // namespace bathyray
