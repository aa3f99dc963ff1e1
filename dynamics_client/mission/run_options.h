// How a run is flown beyond its setup (mission_runner.h): render streams, sensor log
// factory, stop flag and control port. A plain struct without behaviour; the pointers
// it holds are the caller's and must outlive the run, and the run reads them from its
// own thread only (stop may be set from any thread).
#pragma once

#include <atomic>
#include <cstddef>
#include <functional>
#include <memory>
#include <string>

#include "bathyray/v1/sensors.pb.h"
#include "dynamics_client/output/sensor_log.h"

namespace bathyray {

class ControlHook;

struct RunOptions {
  // Render streams kept open (0: two per server).
  size_t lanes = 0;
  // Makes each rendered sensor's log; empty: MakeSensorLog (output/sensor_log.h).
  std::function<std::unique_ptr<SensorLog>(const v1::SensorConfig& config,
                                           const std::string& base_path)>
      make_sensor_log;
  // Checked every step; once true the run stops and RunMission throws RunInterrupted.
  const std::atomic<bool>* stop = nullptr;
  // The control port (control/control_hook.h): drives the first vehicle; null = none.
  ControlHook* control = nullptr;
  // Each step waits for the frames requested so far before the control port's turn, so
  // what a lock-step controller is sent at a step does not depend on timing.
  bool wait_for_frames = false;
};

}  // namespace bathyray
