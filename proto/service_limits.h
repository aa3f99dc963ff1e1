// Explicit limits on what one request may ask of a server. Beyond them a request gets
// RESOURCE_EXHAUSTED naming the field, never an unbounded allocation.
#pragma once

#include <cstddef>
#include <cstdint>

namespace bathyray {

struct ServiceLimits {
  uint32_t max_rays_per_request = 1u << 20;
  uint32_t max_range_bins = 1u << 16;
  uint32_t max_beams = 4096;
  // Cells of one image (multibeam water column), beams x bins.
  uint64_t max_image_cells = 16u << 20;
  double max_range_m = 20000.0;
  size_t max_scenes = 64;
  // Bytes of one uploaded scene bundle (the serialized description, files inline).
  uint64_t max_scene_bundle_bytes = 1ull << 30;
  // gRPC send/receive limit for one message, bytes (scene uploads are the largest).
  int max_message_bytes = 256 << 20;
  // Pixels of one camera frame, width x height (4096 x 4096).
  uint64_t max_camera_pixels = 4096ull * 4096ull;
};

// Bytes of the largest camera result: raw RGB8, float32 depth and uint16 mask per
// pixel, plus 1 MiB for the rest of the message. The service's message-size limit is
// raised to at least this.
constexpr uint64_t CameraMessageBytes(uint64_t pixels) { return pixels * 9 + (1u << 20); }

}  // namespace bathyray
