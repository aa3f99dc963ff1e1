#include "dynamics_client/sensors/internal/reading_csv.h"

#include <limits>

namespace bathyray {
namespace {

constexpr double kNan = std::numeric_limits<double>::quiet_NaN();

double Flag(bool on) { return on ? 1.0 : 0.0; }
double If(bool valid, double value) { return valid ? value : kNan; }

}  // namespace

void ToCsvRow(const ImuReading& r, std::vector<double>* row) {
  const bool a = r.accelerometer_valid;
  const bool g = r.gyroscope_valid;
  row->assign({r.t_s, Flag(a && g), If(a, r.f_S_mps2.x()), If(a, r.f_S_mps2.y()),
               If(a, r.f_S_mps2.z()), If(g, r.w_S_radps.x()), If(g, r.w_S_radps.y()),
               If(g, r.w_S_radps.z())});
}

void ToCsvRow(const InclinometerReading& r, std::vector<double>* row) {
  row->assign({r.t_s, Flag(r.valid), If(r.valid, r.roll_rad), If(r.valid, r.pitch_rad)});
}

void ToCsvRow(const CompassReading& r, std::vector<double>* row) {
  row->assign({r.t_s, Flag(r.valid), If(r.valid, r.yaw_rad)});
}

void ToCsvRow(const AhrsReading& r, std::vector<double>* row) {
  const bool a = r.attitude_valid;
  const bool h = r.heading_valid;
  row->assign({r.t_s, Flag(a && h), If(a, r.roll_rad), If(a, r.pitch_rad), If(h, r.yaw_rad)});
}

void ToCsvRow(const PressureDepthReading& r, std::vector<double>* row) {
  row->assign({r.t_s, Flag(r.valid), If(r.valid, r.value)});
}

void ToCsvRow(const VelocimeterReading& r, std::vector<double>* row) {
  row->assign({r.t_s, Flag(r.valid), If(r.valid, r.speed_mps)});
}

void ToCsvRow(const DvlReading& r, std::vector<double>* row) {
  const bool v = r.valid;
  const bool lock = v && r.bottom_lock;
  row->assign({r.t_s, Flag(v), Flag(lock), If(v, r.v_S_mps.x()), If(v, r.v_S_mps.y()),
               If(v, r.v_S_mps.z()), If(lock, r.altitude_m),
               If(v, static_cast<double>(r.beams_locked)), If(v, r.range_m[0]),
               If(v, r.range_m[1]), If(v, r.range_m[2]), If(v, r.range_m[3])});
}

void ToCsvRow(const GpsReading& r, std::vector<double>* row) {
  row->assign({r.t_s, Flag(r.valid), Flag(r.fix), If(r.valid, r.x_m), If(r.valid, r.y_m)});
}

void ToCsvRow(const ContactReading& r, std::vector<double>* row) {
  row->assign({r.t_s, Flag(r.valid), Flag(r.valid && r.collision), If(r.valid, r.clearance_m),
               If(r.valid, static_cast<double>(r.nearest_ray))});
}

void WriteCsvRow(std::span<const double> row, CsvWriter* csv) {
  for (const double value : row) csv->Add(value);
  csv->EndRow();
}

}  // namespace bathyray
