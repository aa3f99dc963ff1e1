// Flies a run: integrates every vehicle at a fixed RK4 step, sends a frame request to
// the render service whenever a rendered sensor is due (over one robust stream, see
// transport/frame_stream.h), writes each result as it arrives, paces simulated time
// against the wall clock when asked, and writes the trajectories and the sensor logs
// into the output folder; the caller writes run.json and summary.json from the
// summary (run_summary.h).
//
// Output (under out_dir, or out_dir/vehicles/NAME/ per vehicle when there are several):
//   trajectory.csv       trajectory_log.h: t_s, NED position, ZYX Euler, body
//                        velocities, then one column per actuator state
//   sensors/NAME.*       per sensor kind, see output/sensor_log.h
// and once per run, under out_dir, from the summary:
//   run.json             the scenario echo, the seeds, and the summary
//   summary.json         the summary alone (as before)
// Frames are requested at t = k / rate_hz, on the first step at or after that time.
//
// The pieces: run_clock.h (step times), vehicle_runner.h (one vehicle: its motion,
// trajectory and sensors), run_seeds.h, run_summary.h; the loop that ties them together
// is RunMission. All of a run happens on the caller's thread, but for the frame
// stream's own threads.
#pragma once

#include <cstddef>
#include <stdexcept>
#include <string>

#include "dynamics_client/mission/run_options.h"
#include "dynamics_client/mission/run_seeds.h"
#include "dynamics_client/mission/run_setup.h"
#include "dynamics_client/mission/run_summary.h"
#include "dynamics_client/mission/trajectory_log.h"
#include "dynamics_client/transport/render_connection.h"

namespace bathyray {

// RunMission stopped by RunOptions::stop; its outputs are incomplete.
class RunInterrupted : public std::runtime_error {
 public:
  RunInterrupted() : std::runtime_error("run interrupted") {}
};

// Resolves the run's lat/lon inputs (geo_inputs.h) in place when it has any: uploads
// the scene once to learn its frame. RunMission does the same on a copy; `run` calls
// this first so that the console shows the areas where they are. Throws as
// ResolveGeoInputs, and std::runtime_error when the upload fails.
void ResolveRunGeoInputs(RunSetup* setup, RenderConnection& connection);


// Throws std::runtime_error when the scene cannot be loaded or outputs not written;
// frames that fail (bad request, lost server, scheduled outage) are logged with
// their status and counted, and the run goes on.
// lanes: render streams kept open (0: two per server).
RunSummary RunMission(const RunSetup& setup, RenderConnection& connection,
                      const std::string& out_dir, size_t lanes = 0);
RunSummary RunMission(const RunSetup& setup, RenderConnection& connection,
                      const std::string& out_dir, const RunOptions& options);

}  // namespace bathyray
