// Scene bundles: a SceneDescription with every file's bytes inline, serialized and cut
// into SceneUploadChunk slices (render_service.proto) so a client can bring its scene to
// a farm node that lacks it. The client cuts (ChunkSceneBundle); the server assembles
// the slices in order, parses, validates and checks the content hash against the id the
// client announced (SceneBundleAssembler).
//
// A bundle names no server-side files: every SceneFile carries its content (and a .png
// heightmap its sidecar_content), so the id the server computes is the client's.
//
// Errors: SceneInputError (INVALID_ARGUMENT) naming the field and the offending value;
// its subclasses SceneHashMismatch (content does not hash to the announced id) and
// SceneBundleTooLarge (RESOURCE_EXHAUSTED: over the server's bundle limit).
// Thread safety: ChunkSceneBundle is pure; one assembler belongs to one stream.
#pragma once

#include <cstddef>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "bathyray/v1/render_service.pb.h"
#include "bathyray/v1/scene.pb.h"
#include "proto/scene_upload.h"
#include "render_server/scene/scene_builder.h"

namespace bathyray {

// The announced id and the content's id differ. `field` names where the announced id
// came from ("scene_upload.scene_id", "scene_id").
class SceneHashMismatch : public SceneInputError {
 public:
  SceneHashMismatch(const std::string& field, std::string expected_id, std::string actual_id);
  const std::string& expected_id() const { return expected_id_; }
  const std::string& actual_id() const { return actual_id_; }

 private:
  std::string expected_id_;
  std::string actual_id_;
};

// The bundle announces more bytes than the server accepts (map to RESOURCE_EXHAUSTED).
class SceneBundleTooLarge : public SceneInputError {
 public:
  using SceneInputError::SceneInputError;
};

// Server side: assembles one bundle's chunks, arriving in order, into a description.
// Memory: at most max_bundle_bytes are reserved, once, after the limit is checked; the
// chunks are appended without further copies. After any exception the assembler is
// spent: every later Add/Finish throws SceneInputError.
class SceneBundleAssembler {
 public:
  // admit (optional) is called with the announced total_bytes once they passed the
  // bundle limit and before any buffer is reserved: the service promises the memory
  // there (SceneStore::Reserve), and an exception it throws refuses the bundle.
  explicit SceneBundleAssembler(uint64_t max_bundle_bytes,
                                std::function<void(uint64_t total_bytes)> admit = {});

  // Adds one chunk; true when the bundle is complete. Throws SceneInputError naming the
  // field: scene_id not 64 lower-case hex chars; total_bytes 0 (empty bundle);
  // total_bytes over the limit (SceneBundleTooLarge); scene_id or total_bytes changing
  // between chunks; offset not where the previous chunk ended; empty data; a chunk past
  // total_bytes or after the bundle was complete.
  bool Add(const v1::SceneUploadChunk& chunk);

  // Parses the complete bundle, checks every file has content, validates it
  // (ValidateSceneDescription) and recomputes ComputeSceneId. Throws SceneInputError when
  // the bundle is incomplete, does not parse or is invalid, SceneHashMismatch when the
  // id differs from the announced one. Releases the assembled bytes; call once.
  v1::SceneDescription Finish();

  // The id announced by the first chunk ("" before it).
  const std::string& scene_id() const { return scene_id_; }
  uint64_t total_bytes() const { return total_bytes_; }
  uint64_t bytes_received() const { return received_bytes_; }
  bool complete() const { return total_bytes_ > 0 && received_bytes_ == total_bytes_; }

 private:
  void CheckUsable() const;

  uint64_t max_bundle_bytes_;
  std::function<void(uint64_t)> admit_;
  std::string scene_id_;
  uint64_t total_bytes_ = 0;
  uint64_t received_bytes_ = 0;
  std::string buffer_;
  bool spent_ = false;
};

}  // namespace bathyray
