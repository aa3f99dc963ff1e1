// Writing one rendered sensor's frames of a run into the output folder as they arrive,
// by sensor kind:
//   echo-sounder: NAME.csv (EchoSounderCsvHeader), NAME.jsonl
//   side-scan:    NAME.csv (SideScanCsvHeader), NAME_waterfall.png, NAME.jsonl
//   multibeam:    NAME.csv (MultibeamCsvHeader), NAME.ply, NAME.jsonl
//   fls:          NAME.csv (FlsCsvHeader), NAME.png (the last frame's fan), NAME.jsonl
//   msis:         NAME.csv (ScanCsvHeader), NAME.png (the scan: every head angle's
//                 latest ping, drawn head-centred, so vehicle motion smears it), NAME.jsonl
//   profiler:     the same files as msis; the CSV rows are the profile points
// NAME.jsonl holds every frame's full result (protobuf JSON), one per line. Rows are
// written as frames are added, so a long run holds no frames in memory (side-scan keeps
// one 8-bit waterfall row per ping; multibeam spools its PLY body to disk).
#pragma once

#include <cstdint>
#include <memory>
#include <span>
#include <string>

#include "bathyray/v1/render_service.pb.h"
#include "bathyray/v1/sensors.pb.h"

namespace bathyray {

struct SensorSummary {
  std::string name;
  std::string kind;
  uint64_t frames = 0;
  // Frames with a return (echo), with a rendered ping (side-scan), with at least one
  // valid beam (multibeam), rendered (camera).
  uint64_t returns = 0;
  // Frames whose status was not OK.
  uint64_t failed = 0;
  // Frames that arrived after their deadline (real-time pacing only).
  uint64_t late = 0;
  // Echo: first-return ranges; multibeam: valid beam ranges; side-scan: unused (0).
  double min_range_m = 0.0;
  double mean_range_m = 0.0;
  double max_range_m = 0.0;
};

// The last column, late, is 1 for a frame that arrived after its deadline under
// real-time pacing, else 0.
inline constexpr const char* kEchoSounderCsvHeader =
    "t_s,sequence,status_code,has_return,range_m,two_way_travel_time_s,hit_x_m,hit_y_m,"
    "hit_z_m,object_id,rays_hit,late";
inline constexpr const char* kSideScanCsvHeader =
    "t_s,sequence,status_code,samples_per_channel,sample_spacing_m,rays_traced,late";
inline constexpr const char* kMultibeamCsvHeader =
    "t_s,sequence,status_code,beams,valid_beams,min_depth_m,max_depth_m,rays_traced,late";

inline constexpr const char* kFlsCsvHeader =
    "t_s,sequence,status_code,beams,bins,bin_size_m,max_level_db,rays_traced,late";
inline constexpr const char* kScanCsvHeader =
    "t_s,sequence,status_code,ping_index,head_angle_rad,detected,range_m,north_m,east_m,"
    "down_m,rays_traced,late";

// One rendered sensor's log. Not thread safe; one writer per sensor.
class SensorLog {
 public:
  virtual ~SensorLog() = default;
  // One frame, in time order (failed frames carry their status and t_s in the
  // result's sensor message when known). late: arrived after its deadline.
  virtual void Add(const v1::RenderResult& frame, bool late) = 0;
  // The same, with the vehicle pose X_WB the frame was requested from; logs that
  // need it (the dataset tool's) override this, the rest ignore the pose.
  virtual void AddWithVehiclePose(const v1::RenderResult& frame, bool late,
                                  const v1::Pose& /*X_WB*/) {
    Add(frame, late);
  }
  // Closes the files and returns the summary. Throws std::runtime_error when a file
  // cannot be written.
  virtual SensorSummary Finish() = 0;
};

// base_path: the folder and sensor name, without extension. Throws
// std::invalid_argument for a sensor kind that is not rendered, std::runtime_error
// when a file cannot be opened.
std::unique_ptr<SensorLog> MakeSensorLog(const v1::SensorConfig& config,
                                         const std::string& base_path);

// All of a sensor's frames at once (none late): MakeSensorLog, Add each, Finish.
SensorSummary WriteSensorLog(const v1::SensorConfig& config,
                             std::span<const v1::RenderResult* const> frames,
                             const std::string& base_path);

}  // namespace bathyray
