#include "render_server/scene/scene_bundle.h"

#include <algorithm>
#include <stdexcept>

#include "proto/text_scan.h"

namespace bathyray {
namespace {

}  // namespace

SceneHashMismatch::SceneHashMismatch(const std::string& field, std::string expected_id,
                                     std::string actual_id)
    : SceneInputError(field + " '" + expected_id +
                      "' does not match the scene's content, which hashes to '" + actual_id + "'"),
      expected_id_(std::move(expected_id)),
      actual_id_(std::move(actual_id)) {}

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
