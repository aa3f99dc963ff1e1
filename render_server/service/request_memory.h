// Per-request memory: what one render request may need while it is served (its result,
// the reply's serialized copy, its rays' and bins' scratch), estimated from its validated
// spec before any work starts, and the budget that the requests in flight share.
//
// The budget is the server's memory limit less the scene budget and what the process
// held when it started (render_service.h). A request larger than the whole budget is
// refused with RESOURCE_EXHAUSTED naming the request and the limit; while requests in
// flight hold the budget, a unary call is refused at once (RESOURCE_EXHAUSTED, server
// busy) and a stream waits before reading on (flow control), so the sum stays bounded.
//
// Thread safety: RequestMemoryBudget's methods may be called concurrently.
#pragma once

#include <condition_variable>
#include <cstdint>
#include <functional>
#include <memory>
#include <mutex>
#include <string>

#include <grpcpp/support/status.h>

#include "bathyray/v1/render_service.pb.h"
#include "render_server/scene/process_memory.h"

namespace bathyray {

// Bytes each request needs while served; the spec must be valid (Validate*Request).
uint64_t RequestMemoryBytes(const v1::EchoSounderRequest& request);
uint64_t RequestMemoryBytes(const v1::SideScanRequest& request);
uint64_t RequestMemoryBytes(const v1::MultibeamRequest& request);
uint64_t RequestMemoryBytes(const v1::ImagingSonarRequest& request);
uint64_t RequestMemoryBytes(const v1::ScanningSonarRequest& request);
uint64_t RequestMemoryBytes(const v1::CameraRequest& request);
// The sensor's, or a small constant when none is set. The sensor's spec must be valid.
uint64_t RequestMemoryBytes(const v1::RenderRequest& request);

class RequestMemoryBudget {
 public:
  // capacity_bytes: what the requests in flight may hold together; ceiling (optional,
  // must outlive the budget) is also asked for every reservation of 1 MiB or more.
  RequestMemoryBudget(uint64_t capacity_bytes, const MemoryCeiling* ceiling);

  // Returned to the budget when destroyed.
  class Reservation {
   public:
    explicit Reservation(RequestMemoryBudget* budget, uint64_t bytes) : budget_(budget), bytes_(bytes) {}
    ~Reservation();
    Reservation(const Reservation&) = delete;
    Reservation& operator=(const Reservation&) = delete;
    uint64_t bytes() const { return bytes_; }

   private:
    RequestMemoryBudget* budget_;
    uint64_t bytes_;
  };

  // OK and *out set, or RESOURCE_EXHAUSTED naming `what` (e.g. "side_scan.spec: 2 x 4096
  // samples") and the limit: bytes over the whole capacity, or over what is free now.
  grpc::Status TryReserve(uint64_t bytes, const std::string& what, std::shared_ptr<Reservation>* out);
  // Waits (polling stop every 50 ms) until bytes are free; bytes over the whole capacity
  // are clamped to it, so a stream's oversized request is read and then refused by its
  // worker. CANCELLED when stop() turns true first, RESOURCE_EXHAUSTED after 30 s.
  grpc::Status ReserveWaiting(uint64_t bytes, const std::function<bool()>& stop,
                              std::shared_ptr<Reservation>* out);
  // RESOURCE_EXHAUSTED when bytes alone exceed the capacity, else OK.
  grpc::Status CheckFits(uint64_t bytes, const std::string& what) const;

  uint64_t capacity_bytes() const { return capacity_bytes_; }
  uint64_t reserved_bytes() const;

 private:
  void Release(uint64_t bytes);

  uint64_t capacity_bytes_;
  const MemoryCeiling* ceiling_;
  mutable std::mutex mutex_;
  std::condition_variable released_;
  uint64_t reserved_bytes_ = 0;
};

}  // namespace bathyray
