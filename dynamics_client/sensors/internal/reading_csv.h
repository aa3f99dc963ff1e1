// CSV logs of the internal sensors: one header per kind and the row of each reading,
// columns named with their units. Every sample is a row: t_s, then valid (1 when the
// reading was delivered, 0 when dropped, out of range or without fix/lock), then the
// values. Values that were not delivered are nan; flags are 0/1. Rows are kept as
// doubles (InternalSensor::LastRow) and written with CsvWriter's shortest exact form.
//
//   imu             t_s,valid,ax_mps2,ay_mps2,az_mps2,wx_radps,wy_radps,wz_radps
//                   (specific force and angular velocity in S; valid = both parts,
//                   a dropped part alone is nan)
//   inclinometer    t_s,valid,roll_rad,pitch_rad
//   compass         t_s,valid,yaw_rad
//   ahrs            t_s,valid,roll_rad,pitch_rad,yaw_rad (valid = both parts)
//   pressure_depth  t_s,valid,depth_m   or   t_s,valid,pressure_pa
//   velocimeter     t_s,valid,speed_mps
//   dvl             t_s,valid,bottom_lock,vx_mps,vy_mps,vz_mps,altitude_m,beams_locked,
//                   range0_m,range1_m,range2_m,range3_m  (velocity in S; altitude nan
//                   in water track; per-beam measured slant ranges, nan = no return)
//   gps             t_s,valid,fix,x_m,y_m  (north, east of the antenna in W)
//   contact         t_s,valid,collision,clearance_m,nearest_ray  (clearance inf and
//                   nearest_ray -1 without any return)
#pragma once

#include <span>
#include <string_view>
#include <vector>

#include "dynamics_client/output/csv_writer.h"
#include "dynamics_client/sensors/internal/ahrs.h"
#include "dynamics_client/sensors/internal/compass.h"
#include "dynamics_client/sensors/internal/contact.h"
#include "dynamics_client/sensors/internal/dvl.h"
#include "dynamics_client/sensors/internal/gps.h"
#include "dynamics_client/sensors/internal/imu.h"
#include "dynamics_client/sensors/internal/inclinometer.h"
#include "dynamics_client/sensors/internal/pressure_depth.h"
#include "dynamics_client/sensors/internal/velocimeter.h"

namespace bathyray {

inline constexpr std::string_view kImuCsvHeader =
    "t_s,valid,ax_mps2,ay_mps2,az_mps2,wx_radps,wy_radps,wz_radps";
inline constexpr std::string_view kInclinometerCsvHeader = "t_s,valid,roll_rad,pitch_rad";
inline constexpr std::string_view kCompassCsvHeader = "t_s,valid,yaw_rad";
inline constexpr std::string_view kAhrsCsvHeader = "t_s,valid,roll_rad,pitch_rad,yaw_rad";
inline constexpr std::string_view kDepthCsvHeader = "t_s,valid,depth_m";
inline constexpr std::string_view kPressureCsvHeader = "t_s,valid,pressure_pa";
inline constexpr std::string_view kVelocimeterCsvHeader = "t_s,valid,speed_mps";
inline constexpr std::string_view kDvlCsvHeader =
    "t_s,valid,bottom_lock,vx_mps,vy_mps,vz_mps,altitude_m,beams_locked,"
    "range0_m,range1_m,range2_m,range3_m";
inline constexpr std::string_view kGpsCsvHeader = "t_s,valid,fix,x_m,y_m";
inline constexpr std::string_view kContactCsvHeader =
    "t_s,valid,collision,clearance_m,nearest_ray";

// Each replaces *row with the reading's row in its header's column order. After the
// first call the vector's capacity suffices: no allocation per sample.
void ToCsvRow(const ImuReading& reading, std::vector<double>* row);
void ToCsvRow(const InclinometerReading& reading, std::vector<double>* row);
void ToCsvRow(const CompassReading& reading, std::vector<double>* row);
void ToCsvRow(const AhrsReading& reading, std::vector<double>* row);
void ToCsvRow(const PressureDepthReading& reading, std::vector<double>* row);
void ToCsvRow(const VelocimeterReading& reading, std::vector<double>* row);
void ToCsvRow(const DvlReading& reading, std::vector<double>* row);
void ToCsvRow(const GpsReading& reading, std::vector<double>* row);
void ToCsvRow(const ContactReading& reading, std::vector<double>* row);

// Writes one row (every column through CsvWriter::Add(double)) and ends it.
void WriteCsvRow(std::span<const double> row, CsvWriter* csv);

}  // namespace bathyray
