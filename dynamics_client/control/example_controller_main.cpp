// example_controller: a controller in its own process for the control port of
// `dynamics_client run --control-port` (proto/bathyray/v1/vehicle_service.proto).
// It holds a depth and follows waypoints with a fin-steered torpedo (one propeller,
// a rudder and a stern plane, e.g. REMUS 100) from the port's sensor readings alone:
//   position   dead reckoning from the launch point (--start): DVL velocities (sensor
//              frame = body frame, bottom or water track) rotated by the AHRS/compass
//              yaw, p_N += (cos psi vx - sin psi vy) dt, p_E += (sin psi vx + cos psi vy) dt,
//              reset by a GPS fix when one is valid;
//   heading    AHRS or compass yaw psi, IMU gyro z as yaw rate r;
//   depth      pressure-depth sensor z, AHRS pitch theta, IMU gyro y as pitch rate q.
// Control (simple PIDs, gains for REMUS-sized vehicles; signs of remus100.yaml as the
// plant flies it: a positive rudder turns to starboard, a positive stern plane pitches
// the nose down):
//   psi_d = atan2(E_wp - E, N_wp - N);  rudder = kp_psi wrap(psi_d - psi) - kd_psi r
//   theta_d = clamp(-kp_z (z_d - z) - ki_z int(z_d - z), +-max_pitch)
//   stern = -kp_theta (theta_d - theta) + kd_theta q;   propeller = --rpm
// A waypoint counts as reached when the dead-reckoned position is within --accept.
//
// Lock-step: every StepReady is answered with a command and advance_steps = --advance.
// Real time: a command is sent after every depth reading (after every reading when
// timing); with --latency-samples N the controller times, for N commands, the round trip command -> ack (transport) and
// command -> first sensor reading stamped with that command (the vehicle acted on it),
// and prints their median and p99.
//
// Prints one JSON line at the end: waypoints reached, depth statistics (sensor), the
// number of commands and any latency figures.
#include <grpcpp/grpcpp.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <map>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "bathyray/v1/vehicle_service.grpc.pb.h"

namespace {

using Clock = std::chrono::steady_clock;

double Wrap(double angle_rad) {
  while (angle_rad > std::numbers::pi) angle_rad -= 2.0 * std::numbers::pi;
  while (angle_rad <= -std::numbers::pi) angle_rad += 2.0 * std::numbers::pi;
  return angle_rad;
}

double Clamp(double value, double limit) { return std::clamp(value, -limit, limit); }

struct Waypoint {
  double north_m = 0.0, east_m = 0.0;
};

std::vector<Waypoint> ParseWaypoints(const std::string& text) {
  std::vector<Waypoint> waypoints;
  std::stringstream stream(text);
  std::string item;
  while (std::getline(stream, item, ';')) {
    Waypoint w;
    if (std::sscanf(item.c_str(), "%lf,%lf", &w.north_m, &w.east_m) != 2) {
      throw std::invalid_argument("--waypoints: expected N,E;N,E..., got '" + item + "'");
    }
    waypoints.push_back(w);
  }
  if (waypoints.empty()) throw std::invalid_argument("--waypoints: none given");
  return waypoints;
}

// The latest value of every column of every sensor, by name.
class Readings {
 public:
  void Add(const bathyray::v1::SensorReading& reading) {
    std::vector<std::string>& columns = columns_[reading.sensor()];
    if (reading.columns_size() > 0) columns.assign(reading.columns().begin(), reading.columns().end());
    if (!reading.valid()) return;
    for (int i = 0; i < reading.values_size() && i < static_cast<int>(columns.size()); ++i) {
      values_[columns[static_cast<size_t>(i)]] = reading.values(i);
    }
  }
  bool Has(const bathyray::v1::SensorReading& reading, const std::string& column) const {
    const auto it = columns_.find(reading.sensor());
    return it != columns_.end() && std::find(it->second.begin(), it->second.end(), column) !=
                                       it->second.end();
  }
  double Value(const std::string& column, double fallback = 0.0) const {
    const auto it = values_.find(column);
    return it == values_.end() ? fallback : it->second;
  }

 private:
  std::map<std::string, std::vector<std::string>> columns_;
  std::map<std::string, double> values_;
};

double Percentile(std::vector<double> values, double p) {
  if (values.empty()) return std::nan("");
  std::sort(values.begin(), values.end());
  const auto index = static_cast<size_t>(std::ceil(p * static_cast<double>(values.size())) - 1);
  return values[std::min(index, values.size() - 1)];
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Example controller for the dynamics client's control port: holds a depth "
               "and follows waypoints from the port's sensor readings."};
  std::string target = "127.0.0.1:50070", waypoints_text, start_text = "0,0";
  double depth_m = 5.0, rpm = 1200.0, accept_m = 5.0;
  uint64_t advance = 10;
  int latency_samples = 0;
  std::string propeller = "propeller", rudder = "rudder", stern = "stern";
  double kp_psi = 1.0, kd_psi = 1.0, kp_z = 0.12, ki_z = 0.005, kp_theta = 2.0, kd_theta = 1.0;
  double max_pitch_rad = 0.35;
  app.add_option("--target", target, "control port HOST:PORT")->capture_default_str();
  app.add_option("--waypoints", waypoints_text, "waypoints N,E;N,E;... (m, NED)")->required();
  app.add_option("--start", start_text, "launch position N,E (m) for dead reckoning")
      ->capture_default_str();
  app.add_option("--depth", depth_m, "depth to hold, m")->capture_default_str();
  app.add_option("--rpm", rpm, "propeller command, rpm")->capture_default_str();
  app.add_option("--accept", accept_m, "waypoint acceptance radius, m")->capture_default_str();
  app.add_option("--advance", advance, "lock-step: plant steps per command")->capture_default_str();
  app.add_option("--latency-samples", latency_samples,
                 "real time: time this many command round trips, then stop");
  app.add_option("--kp-heading", kp_psi)->capture_default_str();
  app.add_option("--kd-heading", kd_psi)->capture_default_str();
  app.add_option("--kp-depth", kp_z)->capture_default_str();
  app.add_option("--ki-depth", ki_z)->capture_default_str();
  app.add_option("--kp-pitch", kp_theta)->capture_default_str();
  app.add_option("--kd-pitch", kd_theta)->capture_default_str();
  CLI11_PARSE(app, argc, argv);

  std::vector<Waypoint> waypoints;
  double north_m = 0.0, east_m = 0.0;
  try {
    waypoints = ParseWaypoints(waypoints_text);
    if (std::sscanf(start_text.c_str(), "%lf,%lf", &north_m, &east_m) != 2) {
      throw std::invalid_argument("--start: expected N,E, got '" + start_text + "'");
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "example_controller: %s\n", e.what());
    return 2;
  }

  auto channel = grpc::CreateChannel(target, grpc::InsecureChannelCredentials());
  if (!channel->WaitForConnected(std::chrono::system_clock::now() + std::chrono::seconds(10))) {
    std::fprintf(stderr, "example_controller: cannot reach %s\n", target.c_str());
    return 1;
  }
  auto stub = bathyray::v1::VehicleService::NewStub(channel);
  grpc::ClientContext context;
  auto stream = stub->Control(&context);

  bathyray::v1::VehicleUpdate update;
  if (!stream->Read(&update) || !update.has_hello()) {
    std::fprintf(stderr, "example_controller: no hello from %s\n", target.c_str());
    return 1;
  }
  const bathyray::v1::Hello hello = update.hello();
  const bool lock_step = hello.mode() == "lock-step";
  std::fprintf(stderr, "example_controller: %s (%s), %s, step %g s\n", hello.scenario().c_str(),
               hello.vehicle().c_str(), hello.mode().c_str(), hello.step_s());

  Readings readings;
  size_t active = 0;
  double last_dvl_t_s = std::nan("");
  double depth_integral = 0.0, last_control_t_s = std::nan("");
  double depth_sum = 0.0, depth_sq_sum = 0.0, depth_max_error = 0.0;
  uint64_t depth_samples = 0, commands = 0;
  double t_s = 0.0;
  std::vector<double> ack_rtt_us, reading_rtt_us;
  uint64_t timed_id = 0;
  Clock::time_point timed_send;
  bool timed_acked = false;
  bool stop_requested = false;

  const auto send_command = [&](double now_s) {
    const double psi = readings.Value("yaw_rad");
    const double r = readings.Value("wz_radps");
    const double theta = readings.Value("pitch_rad");
    const double q = readings.Value("wy_radps");
    const double z = readings.Value("depth_m", depth_m);
    const double dt = std::isnan(last_control_t_s) ? 0.0 : now_s - last_control_t_s;
    last_control_t_s = now_s;
    if (active < waypoints.size() &&
        std::hypot(waypoints[active].north_m - north_m, waypoints[active].east_m - east_m) <
            accept_m) {
      std::fprintf(stderr, "example_controller: t=%.1f s reached waypoint %zu (%.1f, %.1f)\n",
                   now_s, active, north_m, east_m);
      ++active;
    }
    const Waypoint& goal = waypoints[std::min(active, waypoints.size() - 1)];
    const double psi_d = std::atan2(goal.east_m - east_m, goal.north_m - north_m);
    const double rudder_rad = Clamp(kp_psi * Wrap(psi_d - psi) - kd_psi * r, 0.5);
    const double depth_error_m = depth_m - z;
    depth_integral = std::clamp(depth_integral + depth_error_m * dt, -20.0, 20.0);
    const double theta_d = Clamp(-kp_z * depth_error_m - ki_z * depth_integral, max_pitch_rad);
    const double stern_rad = Clamp(-kp_theta * (theta_d - theta) + kd_theta * q, 0.5);

    bathyray::v1::ControlMessage message;
    message.set_command_id(++commands);
    auto* actuators = message.mutable_actuators();
    (*actuators->mutable_thruster_command())[propeller] = rpm;
    (*actuators->mutable_fin_angle_rad())[rudder] = rudder_rad;
    (*actuators->mutable_fin_angle_rad())[stern] = stern_rad;
    if (lock_step) message.set_advance_steps(advance);
    if (!lock_step && latency_samples > 0 && timed_id == 0) {
      timed_id = message.command_id();
      timed_send = Clock::now();
      timed_acked = false;
    }
    return stream->Write(message);
  };

  while (stream->Read(&update)) {
    if (update.has_reading()) {
      const bathyray::v1::SensorReading& reading = update.reading();
      readings.Add(reading);
      t_s = reading.t_s();
      if (timed_id != 0 && update.command_id() >= timed_id) {
        reading_rtt_us.push_back(
            std::chrono::duration<double, std::micro>(Clock::now() - timed_send).count());
        timed_id = 0;
        if (static_cast<int>(reading_rtt_us.size()) >= latency_samples) stop_requested = true;
      }
      if (!reading.valid()) continue;
      if (readings.Has(reading, "vx_mps")) {
        if (!std::isnan(last_dvl_t_s)) {
          const double dt = reading.t_s() - last_dvl_t_s;
          const double psi = readings.Value("yaw_rad");
          const double vx = readings.Value("vx_mps"), vy = readings.Value("vy_mps");
          north_m += (std::cos(psi) * vx - std::sin(psi) * vy) * dt;
          east_m += (std::sin(psi) * vx + std::cos(psi) * vy) * dt;
        }
        last_dvl_t_s = reading.t_s();
      }
      if (readings.Has(reading, "fix") && readings.Value("fix") > 0.5) {
        north_m = readings.Value("x_m");
        east_m = readings.Value("y_m");
      }
      if (readings.Has(reading, "depth_m")) {
        const double error = readings.Value("depth_m") - depth_m;
        if (reading.t_s() > 30.0) {  // after the dive
          depth_sum += error;
          depth_sq_sum += error * error;
          depth_max_error = std::max(depth_max_error, std::abs(error));
          ++depth_samples;
        }
      }
      // Real time: control at the depth sensor's rate; when timing, after every reading.
      if (!lock_step && !stop_requested &&
          (latency_samples > 0 || readings.Has(reading, "depth_m")) &&
          !send_command(reading.t_s())) {
        break;
      }
    } else if (update.has_ack()) {
      if (timed_id != 0 && update.ack().command_id() == timed_id && !timed_acked) {
        ack_rtt_us.push_back(
            std::chrono::duration<double, std::micro>(Clock::now() - timed_send).count());
        timed_acked = true;
      }
    } else if (update.has_step_ready()) {
      if (!send_command(update.step_ready().t_s())) break;
    } else if (update.has_event()) {
      std::fprintf(stderr, "example_controller: event t=%.2f %s: %s\n", update.event().t_s(),
                   update.event().kind().c_str(), update.event().message().c_str());
      if (update.event().kind() == "end") break;
    }
    if (stop_requested) break;
  }
  stream->WritesDone();
  if (stop_requested) context.TryCancel();
  const grpc::Status status = stream->Finish();

  const double n = static_cast<double>(std::max<uint64_t>(depth_samples, 1));
  std::printf("{\"waypoints_reached\": %zu, \"waypoints\": %zu, \"t_s\": %.3f, "
              "\"commands\": %llu, \"depth_error_mean_m\": %.4f, \"depth_error_rms_m\": %.4f, "
              "\"depth_error_max_m\": %.4f, \"dead_reckoned_ned_m\": [%.3f, %.3f]",
              active, waypoints.size(), t_s, static_cast<unsigned long long>(commands),
              depth_sum / n, std::sqrt(depth_sq_sum / n), depth_max_error, north_m, east_m);
  if (!reading_rtt_us.empty()) {
    std::printf(", \"latency_samples\": %zu, \"ack_rtt_median_us\": %.1f, "
                "\"ack_rtt_p99_us\": %.1f, \"command_to_reading_median_us\": %.1f, "
                "\"command_to_reading_p99_us\": %.1f",
                reading_rtt_us.size(), Percentile(ack_rtt_us, 0.5), Percentile(ack_rtt_us, 0.99),
                Percentile(reading_rtt_us, 0.5), Percentile(reading_rtt_us, 0.99));
  }
  std::printf("}\n");
  if (!status.ok() && !stop_requested) {
    std::fprintf(stderr, "example_controller: stream ended: %s\n", status.error_message().c_str());
    return 1;
  }
  return 0;
}
