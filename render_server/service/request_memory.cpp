#include "render_server/service/request_memory.h"

#include <algorithm>
#include <chrono>
#include <cmath>

#include "render_server/acoustic/imaging_sonar.h"
#include "render_server/acoustic/multibeam.h"
#include "render_server/acoustic/range_bins.h"
#include "render_server/acoustic/side_scan.h"
#include "render_server/scene/scene_memory_estimate.h"

namespace bathyray {
namespace {

// Per ray: its packet slot, hit record and per-ray sample while a batch is accumulated.
constexpr double kRayScratchBytes = 128;
// Every reply: message overhead, names, timings.
constexpr double kReplyBaseBytes = 64 << 10;
// Reservations below this skip the ceiling's check (it reads /proc every few ms).
constexpr uint64_t kCeilingCheckBytes = 1u << 20;
constexpr auto kPollInterval = std::chrono::milliseconds(50);
// A stream waits at most this long for memory before the frame is refused.
constexpr auto kMaxWait = std::chrono::seconds(30);

// A result is held once by the worker and once as the serialized reply.
uint64_t Served(double result_bytes, double scratch_bytes) {
  return SaturatedBytes(2.0 * (kReplyBaseBytes + result_bytes) + scratch_bytes);
}

}  // namespace

uint64_t RequestMemoryBytes(const v1::EchoSounderRequest& request) {
  const v1::EchoSounderSpec& spec = request.spec();
  const double bins = RangeBinCount(spec.max_range_m(), spec.range_resolution_m());
  // Envelope (float) in the result, energy per bin (double) while accumulating.
  return Served(4.0 * bins, 8.0 * bins + kRayScratchBytes * spec.ray_count());
}

uint64_t RequestMemoryBytes(const v1::SideScanRequest& request) {
  const v1::SideScanSpec& spec = request.spec();
  const double samples = 2.0 * spec.samples_per_channel();
  // dB (float) and quantised (uint32) per sample; with truth a SampleTruth message each.
  const double per_sample = 4.0 + 4.0 + (spec.ground_truth() ? 160.0 : 0.0);
  const double rays = static_cast<double>(SideScanRayBudget(spec.rays_per_sample(), spec.samples_per_channel()));
  return Served(samples * per_sample, samples * 16.0 + kRayScratchBytes * rays);
}

uint64_t RequestMemoryBytes(const v1::MultibeamRequest& request) {
  const v1::MultibeamSpec& spec = request.spec();
  const double beams = spec.beam_count();
  const double bins = RangeBinCount(spec.max_range_m(), spec.range_resolution_m());
  const double rays = beams * (spec.rays_per_beam() == 0 ? kDefaultRaysPerBeam : spec.rays_per_beam());
  // A MultibeamBeam message per beam; the water column image (float) and its accumulator.
  const double image = spec.water_column() ? beams * bins * 4.0 : 0.0;
  return Served(beams * 256.0 + image, image * 2.0 + bins * 8.0 + kRayScratchBytes * rays);
}

uint64_t RequestMemoryBytes(const v1::ImagingSonarRequest& request) {
  const v1::ImagingSonarSpec& spec = request.spec();
  const double beams = spec.beam_count();
  const double cells = beams * RangeBinCount(spec.max_range_m(), spec.range_resolution_m());
  const double rays = beams * AzimuthRaysOf(spec.azimuth_rays()) * (ElevationRaysOf(spec.elevation_rays()) + 1.0);
  // The image (float) and, with truth, an id and an elevation per cell; the accumulators
  // (intensity, and with truth elevation sum, strongest, id).
  const double result = cells * (4.0 + (spec.truth() ? 8.0 : 0.0)) + beams * 8.0;
  return Served(result, cells * (8.0 + (spec.truth() ? 20.0 : 0.0)) + kRayScratchBytes * rays);
}

uint64_t RequestMemoryBytes(const v1::ScanningSonarRequest& request) {
  const v1::ScanningSonarSpec& spec = request.spec();
  const double bins = RangeBinCount(spec.max_range_m(), spec.range_resolution_m());
  const double rays = AzimuthRaysOf(spec.azimuth_rays()) * (ElevationRaysOf(spec.elevation_rays()) + 1.0);
  return Served(bins * 4.0, bins * 16.0 + kRayScratchBytes * rays);
}

uint64_t RequestMemoryBytes(const v1::CameraRequest& request) {
  const v1::CameraSpec& spec = request.spec();
  const double pixels = static_cast<double>(spec.width_px()) * static_cast<double>(spec.height_px());
  // Result: RGB8 (raw or an encoding no larger), float32 depth, uint16 mask. Scratch: the
  // RGBA8 / float / uint16 read-backs, and the context's render targets (colour, depth,
  // mask, z: 14 B per pixel), which it keeps for the next frame of that size. The
  // exposure model reads back float RGB instead (+8 B), renders into RGBA32F (+12 B) and
  // remaps a float copy for distortion (+12 B).
  const double result = pixels * (3.0 + (spec.want_depth() ? 4.0 : 0.0) + (spec.want_mask() ? 2.0 : 0.0));
  const double exposure = spec.has_exposure() ? 8.0 + 12.0 + 12.0 : 0.0;
  // Lamp shadows: one float depth layer of shadow_map_px^2 per lamp, kept by the context.
  const double shadow_px = spec.shadow_map_px() == 0 ? 1024.0 : spec.shadow_map_px();
  const double shadows = spec.lamp_shadows() ? 4.0 * shadow_px * shadow_px * spec.lamps_size() : 0.0;
  return Served(result, pixels * (4.0 + 4.0 + 2.0 + 14.0 + exposure) + shadows);
}

uint64_t RequestMemoryBytes(const v1::RenderRequest& request) {
  switch (request.sensor_case()) {
    case v1::RenderRequest::kEchoSounder: return RequestMemoryBytes(request.echo_sounder());
    case v1::RenderRequest::kSideScan: return RequestMemoryBytes(request.side_scan());
    case v1::RenderRequest::kMultibeam: return RequestMemoryBytes(request.multibeam());
    case v1::RenderRequest::kCamera: return RequestMemoryBytes(request.camera());
    case v1::RenderRequest::kFls: return RequestMemoryBytes(request.fls());
    case v1::RenderRequest::kScanningSonar: return RequestMemoryBytes(request.scanning_sonar());
    case v1::RenderRequest::SENSOR_NOT_SET: break;
  }
  return SaturatedBytes(kReplyBaseBytes);
}

RequestMemoryBudget::RequestMemoryBudget(uint64_t capacity_bytes, const MemoryCeiling* ceiling)
    : capacity_bytes_(capacity_bytes), ceiling_(ceiling) {}

RequestMemoryBudget::Reservation::~Reservation() { budget_->Release(bytes_); }

void RequestMemoryBudget::Release(uint64_t bytes) {
  {
    std::lock_guard lock(mutex_);
    reserved_bytes_ -= bytes;
  }
  released_.notify_all();
}

uint64_t RequestMemoryBudget::reserved_bytes() const {
  std::lock_guard lock(mutex_);
  return reserved_bytes_;
}

grpc::Status RequestMemoryBudget::CheckFits(uint64_t bytes, const std::string& what) const {
  if (bytes <= capacity_bytes_) return grpc::Status::OK;
  return grpc::Status(grpc::StatusCode::RESOURCE_EXHAUSTED,
                      what + " needs about " + FormatBytes(bytes) + " to render and reply; the server's " +
                          "request memory is " + FormatBytes(capacity_bytes_) +
                          " (--memory-limit-mb less --scene-cache-mb and the server's own)");
}

grpc::Status RequestMemoryBudget::TryReserve(uint64_t bytes, const std::string& what,
                                             std::shared_ptr<Reservation>* out) {
  grpc::Status status = CheckFits(bytes, what);
  if (!status.ok()) return status;
  if (ceiling_ != nullptr && bytes >= kCeilingCheckBytes) {
    const std::string refused = ceiling_->Check(bytes, what + " needs about " + FormatBytes(bytes));
    if (!refused.empty()) return grpc::Status(grpc::StatusCode::RESOURCE_EXHAUSTED, "server busy: " + refused);
  }
  std::lock_guard lock(mutex_);
  if (reserved_bytes_ + bytes > capacity_bytes_) {
    return grpc::Status(grpc::StatusCode::RESOURCE_EXHAUSTED,
                        "server busy: " + what + " needs about " + FormatBytes(bytes) + ", but requests in " +
                            "flight hold " + FormatBytes(reserved_bytes_) + " of the request memory of " +
                            FormatBytes(capacity_bytes_) + "; try again shortly");
  }
  reserved_bytes_ += bytes;
  *out = std::make_shared<Reservation>(this, bytes);
  return grpc::Status::OK;
}

grpc::Status RequestMemoryBudget::ReserveWaiting(uint64_t bytes, const std::function<bool()>& stop,
                                                 std::shared_ptr<Reservation>* out) {
  bytes = std::min(bytes, capacity_bytes_);
  const auto give_up = std::chrono::steady_clock::now() + kMaxWait;
  std::unique_lock lock(mutex_);
  for (;;) {
    std::string refused;
    if (ceiling_ != nullptr && bytes >= kCeilingCheckBytes) {
      refused = ceiling_->Check(bytes, "the next frame needs about " + FormatBytes(bytes));
    }
    if (refused.empty() && reserved_bytes_ + bytes <= capacity_bytes_) break;
    if (stop()) return grpc::Status(grpc::StatusCode::CANCELLED, "stream cancelled while waiting for memory");
    if (std::chrono::steady_clock::now() > give_up) {
      if (refused.empty()) {
        refused = "requests in flight held " + FormatBytes(reserved_bytes_) + " of the request memory of " +
                  FormatBytes(capacity_bytes_);
      }
      return grpc::Status(grpc::StatusCode::RESOURCE_EXHAUSTED,
                          "server busy for " + std::to_string(kMaxWait.count()) + " s: " + refused);
    }
    released_.wait_for(lock, kPollInterval);
  }
  reserved_bytes_ += bytes;
  lock.unlock();
  *out = std::make_shared<Reservation>(this, bytes);
  return grpc::Status::OK;
}

}  // namespace bathyray
