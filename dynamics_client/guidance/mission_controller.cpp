#include "dynamics_client/guidance/mission_controller.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>

#include "dynamics_client/actuators/fin.h"
#include "dynamics_client/actuators/thruster.h"
#include "dynamics_client/dynamics/fossen_dynamics.h"
#include "dynamics_client/dynamics/vehicle_plant.h"
#include "dynamics_client/guidance/los_guidance.h"
#include "dynamics_client/guidance/survey_pattern.h"
#include "dynamics_client/guidance/thrust_allocator.h"
#include "proto/checks.h"
#include "proto/frames.h"

namespace bathyray {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
// A fin or thruster with less than this share of its effect on the axis is not counted.
constexpr double kAxisShare = 0.9;

// Reads a oneof vertical reference (depth >= 0 or altitude > 0) into *out; returns false
// when neither is set.
bool ReadVertical(bool has_depth, double depth_m, bool has_altitude, double altitude_m,
                  const std::string& field, MissionWaypoint* out) {
  if (has_depth) {
    RequireNonNegative(depth_m, field + ".depth_m");
    out->vertical_mode = VerticalMode::kDepth;
    out->vertical_m = depth_m;
    return true;
  }
  if (has_altitude) {
    RequirePositive(altitude_m, field + ".altitude_m");
    out->vertical_mode = VerticalMode::kAltitude;
    out->vertical_m = altitude_m;
    return true;
  }
  return false;
}

// A vehicle length for the default acceptance radius.
double VehicleLength(const VehicleModel& model) {
  if (model.has_hull && model.hull.length_m > 0.0) return model.hull.length_m;
  double extent = 0.0;
  for (const auto& t : model.thrusters) extent = std::max(extent, t.position_body_m.norm());
  for (const auto& f : model.fins) extent = std::max(extent, f.position_body_m.norm());
  return extent > 0.0 ? 2.0 * extent : 1.0;
}

// Step responses of the fin-steered plant (no current, deep water) at surge speed U with
// the propellers at the drag-balancing thrust: the mean yaw rate per rad of rudder and
// the mean pitch per rad of stern plane over the last 5 s of 30 s holds.
void IdentifyFinResponse(const VehicleModel& model, const std::vector<double>& rudder_sign,
                         const std::vector<double>& stern_sign,
                         const std::vector<double>& propeller_share, double speed_mps,
                         double water_density_kgpm3, ControlAuthority* authority) {
  EnvironmentModel environment;
  environment.water_density_kgpm3 = water_density_kgpm3;
  VehicleState start;
  start.p_WB_W_m = Eigen::Vector3d(0.0, 0.0, 100.0);
  start.nu_B(0) = speed_mps;
  Vector6d nu = Vector6d::Zero();
  nu(0) = speed_mps;
  const double drag_n = HydrodynamicForce(model, nu, water_density_kgpm3)(0);
  ActuatorCommands base;
  base.thruster.assign(model.thrusters.size(), 0.0);
  base.fin_angle_rad.assign(model.fins.size(), 0.0);
  for (size_t i = 0; i < model.thrusters.size(); ++i) {
    if (propeller_share[i] == 0.0) continue;
    const ThrusterModel& t = model.thrusters[i];
    base.thruster[i] = ThrusterCommandForThrust(t, propeller_share[i] * drag_n,
                                                t.direction_body.x() * speed_mps,
                                                water_density_kgpm3);
  }
  constexpr double kDtS = 0.01, kHoldS = 30.0, kAverageS = 5.0;
  const int steps = static_cast<int>(kHoldS / kDtS);
  const int average_from = static_cast<int>((kHoldS - kAverageS) / kDtS);
  std::vector<double> history(static_cast<size_t>(steps));
  auto hold = [&](const std::vector<double>& sign, double angle_rad, bool yaw) {
    ActuatorCommands commands = base;
    for (size_t i = 0; i < sign.size(); ++i) commands.fin_angle_rad[i] = sign[i] * angle_rad;
    VehiclePlant plant(model, environment, 1, start);
    double sum = 0.0;
    for (int k = 0; k < steps; ++k) {
      plant.Step(commands, kDtS);
      history[static_cast<size_t>(k)] =
          yaw ? plant.state().nu_B(5) : RollPitchYawFromQuaternion(plant.state().q_WB).pitch_rad;
      if (k >= average_from) sum += history[static_cast<size_t>(k)];
    }
    const double steady = sum / (steps - average_from);
    // First-order time constant: the time to 1 - 1/e of the steady value.
    double rise_s = kHoldS;
    for (int k = 0; k < steps; ++k) {
      if (std::abs(history[static_cast<size_t>(k)]) >= (1.0 - std::exp(-1.0)) * std::abs(steady)) {
        rise_s = (k + 1) * kDtS;
        break;
      }
    }
    return std::pair{steady / angle_rad, rise_s};
  };
  // Small steps: the linear response (the cross-flow drag grows with the turn rate).
  const auto [yaw_gain, yaw_time_s] = hold(rudder_sign, 0.1 * authority->rudder_max_rad, true);
  authority->yaw_rate_per_rudder_per_s = yaw_gain;
  authority->yaw_time_constant_s = yaw_time_s;
  authority->pitch_per_stern = hold(stern_sign, 0.2 * authority->stern_max_rad, false).first;
}

}  // namespace

const std::array<std::string_view, kMissionStatusColumnCount>& MissionStatusColumnNames() {
  static const std::array<std::string_view, kMissionStatusColumnCount> names = {
      "mission_waypoint",   "mission_finished",  "desired_heading_rad",
      "desired_depth_m",    "desired_altitude_m", "desired_speed_mps",
      "desired_pitch_rad",  "cross_track_error_m", "distance_to_waypoint_m"};
  return names;
}

std::array<double, kMissionStatusColumnCount> MissionStatusColumnValues(
    const MissionStatus& status) {
  return {static_cast<double>(status.active_waypoint),
          status.finished ? 1.0 : 0.0,
          status.desired_heading_rad,
          status.desired_depth_m,
          status.desired_altitude_m,
          status.desired_speed_mps,
          status.desired_pitch_rad,
          status.cross_track_error_m,
          status.distance_to_waypoint_m};
}

struct MissionController::Impl {
  const VehicleModel* model = nullptr;
  double water_density_kgpm3 = kDefaultWaterDensityKgpm3;
  std::vector<MissionWaypoint> waypoints;
  double lookahead_m = 0.0;
  ControlAuthority authority;
  AutopilotGains gains;

  ReferenceFilter heading_reference, depth_reference;
  HeadingAutopilot heading;
  DepthAutopilot depth;
  PitchAutopilot pitch;
  AltitudeAutopilot altitude;
  SpeedAutopilot speed;
  ThrustAllocator allocator;

  // Fin-steered: per fin, +1 / -1 when it serves as a rudder or stern plane (the sign
  // that makes a positive command turn to starboard / pitch nose up), 0 otherwise.
  std::vector<double> rudder_sign, stern_sign;
  // Per thruster: its share of body-x thrust for fin-steered surge (d_x / sum d_x).
  std::vector<double> propeller_share;

  // Guidance state.
  bool started = false;
  Eigen::Vector2d leg_start_NE_m = Eigen::Vector2d::Zero();
  size_t active = 0;
  VerticalMode vertical_mode = VerticalMode::kDepth;
  double vertical_m = 0.0;
  double held_heading_rad = 0.0;
  MissionStatus status;

  void ValidateAndExpand(const v1::MissionSpec& mission, const std::string& prefix);
  void FindAuthority(const std::string& field, double assumed_max_rpm);
};

void MissionController::Impl::ValidateAndExpand(const v1::MissionSpec& mission,
                                                 const std::string& prefix) {
  const double default_radius_m = std::max(2.0, 2.0 * VehicleLength(*model));
  double nominal_speed_mps = 0.0;
  switch (mission.kind_case()) {
    case v1::MissionSpec::kWaypoints: {
      const v1::WaypointMission& wm = mission.waypoints();
      const std::string f = prefix + ".waypoints";
      if (wm.waypoints_size() == 0) {
        throw std::invalid_argument(f + ".waypoints: at least one waypoint is needed, got 0");
      }
      RequireNonNegative(wm.speed_mps(), f + ".speed_mps");
      RequireNonNegative(wm.acceptance_radius_m(), f + ".acceptance_radius_m");
      RequireNonNegative(wm.lookahead_m(), f + ".lookahead_m");
      const double radius_m = wm.acceptance_radius_m() > 0.0 ? wm.acceptance_radius_m()
                                                             : default_radius_m;
      for (int i = 0; i < wm.waypoints_size(); ++i) {
        const v1::Waypoint& w = wm.waypoints(i);
        const std::string fw = f + ".waypoints[" + std::to_string(i) + "]";
        RequireFinite(w.north_m(), fw + ".north_m");
        RequireFinite(w.east_m(), fw + ".east_m");
        RequireNonNegative(w.speed_mps(), fw + ".speed_mps");
        RequireNonNegative(w.acceptance_radius_m(), fw + ".acceptance_radius_m");
        MissionWaypoint out;
        out.north_m = w.north_m();
        out.east_m = w.east_m();
        ReadVertical(w.vertical_case() == v1::Waypoint::kDepthM, w.depth_m(),
                     w.vertical_case() == v1::Waypoint::kAltitudeM, w.altitude_m(), fw, &out);
        out.speed_mps = w.speed_mps() > 0.0 ? w.speed_mps() : wm.speed_mps();
        if (!(out.speed_mps > 0.0)) {
          throw std::invalid_argument(fw + ".speed_mps: no speed for this leg (set it or " + f +
                                      ".speed_mps > 0), got 0");
        }
        out.acceptance_radius_m = w.acceptance_radius_m() > 0.0 ? w.acceptance_radius_m()
                                                                : radius_m;
        nominal_speed_mps = std::max(nominal_speed_mps, out.speed_mps);
        waypoints.push_back(out);
      }
      if (wm.speed_mps() > 0.0) nominal_speed_mps = wm.speed_mps();
      lookahead_m = wm.lookahead_m() > 0.0 ? wm.lookahead_m() : 2.5 * radius_m;
      break;
    }
    case v1::MissionSpec::kSurvey: {
      const v1::SurveyMission& survey = mission.survey();
      const std::string f = prefix + ".survey";
      RequirePositive(survey.speed_mps(), f + ".speed_mps");
      RequireNonNegative(survey.acceptance_radius_m(), f + ".acceptance_radius_m");
      RequireNonNegative(survey.lookahead_m(), f + ".lookahead_m");
      MissionWaypoint proto_point;
      if (!ReadVertical(survey.vertical_case() == v1::SurveyMission::kDepthM, survey.depth_m(),
                        survey.vertical_case() == v1::SurveyMission::kAltitudeM,
                        survey.altitude_m(), f, &proto_point)) {
        throw std::invalid_argument(f + ": no vertical reference (set altitude_m or depth_m)");
      }
      const SurveyPattern pattern = MakeLawnmowerPattern(survey, f);
      const double radius_m = survey.acceptance_radius_m() > 0.0
                                  ? survey.acceptance_radius_m()
                                  : std::min(default_radius_m, 0.5 * pattern.line_spacing_m);
      proto_point.speed_mps = survey.speed_mps();
      proto_point.acceptance_radius_m = radius_m;
      for (const Eigen::Vector2d& p : pattern.Waypoints()) {
        MissionWaypoint out = proto_point;
        out.north_m = p.x();
        out.east_m = p.y();
        waypoints.push_back(out);
      }
      nominal_speed_mps = survey.speed_mps();
      lookahead_m = survey.lookahead_m() > 0.0 ? survey.lookahead_m() : 2.5 * radius_m;
      break;
    }
    default:
      throw std::invalid_argument(prefix + ": no mission given (set waypoints or survey)");
  }
  authority.nominal_speed_mps = nominal_speed_mps;
}

void MissionController::Impl::FindAuthority(const std::string& field, double assumed_max_rpm) {
  const double rho = water_density_kgpm3;
  const size_t n_thrusters = model->thrusters.size();
  propeller_share.assign(n_thrusters, 0.0);
  rudder_sign.assign(model->fins.size(), 0.0);
  stern_sign.assign(model->fins.size(), 0.0);
  if (model->kinematic_only) {
    authority.steering = SteeringKind::kKinematic;
    return;
  }
  if (!model->fins.empty()) {
    authority.steering = SteeringKind::kFins;
    const double U = std::max(authority.nominal_speed_mps, 0.1);
    Vector6d nu_r = Vector6d::Zero();
    nu_r(0) = U;
    double rudder_max = std::numeric_limits<double>::infinity();
    double stern_max = rudder_max;
    for (size_t i = 0; i < model->fins.size(); ++i) {
      const FinModel& fin = model->fins[i];
      const double h = 1e-4;
      const Vector6d per_rad =
          (FinWrench(fin, h, nu_r, rho) - FinWrench(fin, -h, nu_r, rho)) / (2.0 * h);
      const double yaw = per_rad(5), pitch_moment = per_rad(4);
      const double total = std::hypot(yaw, pitch_moment);
      if (total <= 0.0) continue;
      if (std::abs(yaw) >= kAxisShare * total) {
        rudder_sign[i] = yaw > 0.0 ? 1.0 : -1.0;
        authority.rudder_yaw_nm_per_rad += std::abs(yaw);
        rudder_max = std::min(rudder_max, fin.max_angle_rad);
      } else if (std::abs(pitch_moment) >= kAxisShare * total) {
        stern_sign[i] = pitch_moment > 0.0 ? 1.0 : -1.0;
        authority.stern_pitch_nm_per_rad += std::abs(pitch_moment);
        stern_max = std::min(stern_max, fin.max_angle_rad);
      }
    }
    if (authority.rudder_yaw_nm_per_rad <= 0.0) {
      throw std::invalid_argument(field + ": fin-steered vehicle \"" + model->name +
                                  "\" has no rudder (no fin whose lift turns it in yaw)");
    }
    if (authority.stern_pitch_nm_per_rad <= 0.0) {
      throw std::invalid_argument(field + ": fin-steered vehicle \"" + model->name +
                                  "\" has no stern plane (no fin whose lift pitches it)");
    }
    authority.rudder_max_rad = rudder_max;
    authority.stern_max_rad = stern_max;
    // Propellers: thrusters along body x share the surge demand.
    ThrustAllocator limits(*model, assumed_max_rpm, rho, field);
    double sum_x = 0.0;
    for (size_t i = 0; i < n_thrusters; ++i) {
      const double dx = model->thrusters[i].direction_body.x();
      if (std::abs(dx) >= kAxisShare) {
        propeller_share[i] = dx;
        sum_x += dx * dx;
      }
    }
    if (sum_x <= 0.0) {
      throw std::invalid_argument(field + ": fin-steered vehicle \"" + model->name +
                                  "\" has no thruster along body x (a propeller)");
    }
    // Thrust T_i = share_i X with share_i = d_x,i / sum d_x^2 gives sum d_x,i T_i = X.
    double x_max = std::numeric_limits<double>::infinity(), x_min = -x_max;
    for (size_t i = 0; i < n_thrusters; ++i) {
      propeller_share[i] /= sum_x;
      const double share = propeller_share[i];
      if (share == 0.0) continue;
      const auto k = static_cast<Eigen::Index>(i);
      const double hi = share > 0.0 ? limits.thrust_max_n()(k) / share
                                    : limits.thrust_min_n()(k) / share;
      const double lo = share > 0.0 ? limits.thrust_min_n()(k) / share
                                    : limits.thrust_max_n()(k) / share;
      x_max = std::min(x_max, hi);
      x_min = std::max(x_min, lo);
    }
    authority.surge_force_max_n = x_max;
    authority.surge_force_min_n = x_min;
    allocator = std::move(limits);
    IdentifyFinResponse(*model, rudder_sign, stern_sign, propeller_share, U, rho, &authority);
    return;
  }
  authority.steering = SteeringKind::kThrusters;
  allocator = ThrustAllocator(*model, assumed_max_rpm, rho, field);
  if (!allocator.CanProduce({0, 2, 5})) {
    throw std::invalid_argument(field + ": thruster-steered vehicle \"" + model->name +
                                "\" cannot produce surge, heave and yaw independently with its "
                                "thrusters");
  }
  authority.yaw_moment_max_nm = std::min(allocator.MaxAlong(5, true), allocator.MaxAlong(5, false));
  authority.heave_force_max_n = allocator.MaxAlong(2, true);
  authority.heave_force_min_n = -allocator.MaxAlong(2, false);
  authority.surge_force_max_n = allocator.MaxAlong(0, true);
  authority.surge_force_min_n = -allocator.MaxAlong(0, false);
}

MissionController::MissionController(const v1::MissionSpec& mission, const VehicleModel& model,
                                     std::string_view field_prefix, double water_density_kgpm3)
    : impl_(std::make_unique<Impl>()) {
  Impl& m = *impl_;
  const std::string prefix(field_prefix);
  m.model = &model;
  m.water_density_kgpm3 = water_density_kgpm3;
  m.ValidateAndExpand(mission, prefix);
  const v1::AutopilotSpec& spec = mission.autopilot();
  RequireNonNegative(spec.assumed_max_rpm(), prefix + ".autopilot.assumed_max_rpm");
  m.FindAuthority(prefix, spec.assumed_max_rpm() > 0.0 ? spec.assumed_max_rpm() : 1500.0);
  m.gains = MakeAutopilotGains(spec, model, m.authority, water_density_kgpm3,
                               prefix + ".autopilot");
  m.heading = HeadingAutopilot(m.gains.heading);
  m.depth = DepthAutopilot(m.gains.depth);
  m.pitch = PitchAutopilot(m.gains.pitch);
  m.altitude = AltitudeAutopilot(m.gains.altitude, m.gains.altitude_filter_s, m.gains.min_depth_m,
                                 m.gains.max_depth_m);
  m.speed = SpeedAutopilot(m.gains.speed);
  m.heading_reference = ReferenceFilter(m.gains.heading_reference_radps,
                                        m.gains.max_turn_rate_radps, true);
  m.depth_reference = ReferenceFilter(m.gains.depth_reference_radps, m.gains.max_depth_rate_mps,
                                      false);
  m.status.waypoint_count = m.waypoints.size();
}

MissionController::~MissionController() = default;
MissionController::MissionController(MissionController&&) noexcept = default;
MissionController& MissionController::operator=(MissionController&&) noexcept = default;

bool MissionController::finished() const { return impl_->status.finished; }
const MissionStatus& MissionController::status() const { return impl_->status; }
const std::vector<MissionWaypoint>& MissionController::waypoints() const {
  return impl_->waypoints;
}
SteeringKind MissionController::steering() const { return impl_->authority.steering; }

void MissionController::Update(double t_s, double dt_s, const VehicleState& nav,
                               double altitude_m, ActuatorCommands* commands) {
  (void)t_s;
  if (commands == nullptr) throw std::invalid_argument("MissionController::Update: commands is null");
  RequirePositive(dt_s, "MissionController::Update: dt_s");
  Impl& m = *impl_;
  const VehicleModel& model = *m.model;
  const RollPitchYaw rpy = RollPitchYawFromQuaternion(nav.q_WB);
  const Eigen::Matrix3d R_WB = nav.q_WB.normalized().toRotationMatrix();
  const Eigen::Vector3d v_W = R_WB * nav.nu_B.head<3>();
  const Eigen::Vector2d p_NE(nav.p_WB_W_m.x(), nav.p_WB_W_m.y());
  const double depth_m = nav.p_WB_W_m.z();
  MissionStatus& status = m.status;

  if (!m.started) {
    m.started = true;
    m.leg_start_NE_m = p_NE;
    m.vertical_mode = VerticalMode::kDepth;
    m.vertical_m = std::max(depth_m, 0.0);
    m.held_heading_rad = rpy.yaw_rad;
    m.heading_reference.Reset(rpy.yaw_rad);
    m.depth_reference.Reset(depth_m);
  }

  // Guidance: advance through reached waypoints, then steer along the active leg.
  double desired_speed_mps = 0.0;
  double desired_heading_rad = m.held_heading_rad;
  status.cross_track_error_m = kNaN;
  status.distance_to_waypoint_m = kNaN;
  while (!status.finished) {
    const MissionWaypoint& target = m.waypoints[m.active];
    const Eigen::Vector2d target_NE(target.north_m, target.east_m);
    const LosSteering los = LookaheadLos(m.leg_start_NE_m, target_NE, p_NE, m.lookahead_m);
    if (!std::isnan(target.vertical_m)) {
      if (target.vertical_mode != m.vertical_mode) m.altitude.Reset();
      m.vertical_mode = target.vertical_mode;
      m.vertical_m = target.vertical_m;
    }
    if (LegCompleted(los, target.acceptance_radius_m)) {
      m.leg_start_NE_m = target_NE;
      ++m.active;
      if (m.active == m.waypoints.size()) status.finished = true;
      continue;
    }
    desired_heading_rad = WrapToPi(los.desired_course_rad);
    desired_speed_mps = target.speed_mps;
    status.cross_track_error_m = los.cross_track_m;
    status.distance_to_waypoint_m = los.distance_to_end_m;
    break;
  }
  m.held_heading_rad = desired_heading_rad;
  status.active_waypoint = m.active;

  double desired_depth_m = 0.0;
  status.desired_altitude_m = kNaN;
  if (m.vertical_mode == VerticalMode::kAltitude) {
    desired_depth_m = m.altitude.Update(m.vertical_m, altitude_m, depth_m, dt_s);
    status.desired_altitude_m = m.vertical_m;
  } else {
    desired_depth_m = std::clamp(m.vertical_m, m.gains.min_depth_m, m.gains.max_depth_m);
  }
  status.desired_heading_rad = desired_heading_rad;
  status.desired_depth_m = desired_depth_m;
  status.desired_speed_mps = desired_speed_mps;
  status.desired_pitch_rad = kNaN;

  commands->thruster.assign(model.thrusters.size(), 0.0);
  commands->fin_angle_rad.assign(model.fins.size(), 0.0);
  commands->body_velocity_B.setZero();
  // The loops track the references, with the references' rates and accelerations fed
  // forward through the axis models of the default gains.
  m.heading_reference.Update(desired_heading_rad, dt_s);
  m.depth_reference.Update(desired_depth_m, dt_s);
  const double psi_ref = m.heading_reference.value();
  const double r_ref = m.heading_reference.rate();
  const double z_ref = m.depth_reference.value();
  const double w_ref = m.depth_reference.rate();
  const double yaw_rate_radps = nav.nu_B(5);
  const double yaw_ff =
      m.authority.steering == SteeringKind::kKinematic
          ? r_ref
          : m.gains.yaw_output_per_nm * (m.gains.yaw_inertia * m.heading_reference.acceleration() +
                                         m.gains.yaw_damping * r_ref);
  const double heading_out =
      m.heading.Update(psi_ref, rpy.yaw_rad, yaw_rate_radps, dt_s, r_ref, yaw_ff);

  switch (m.authority.steering) {
    case SteeringKind::kKinematic: {
      const double heave_rate = m.depth.Update(z_ref, depth_m, 0.0, dt_s, w_ref);
      commands->body_velocity_B(0) = desired_speed_mps;
      commands->body_velocity_B(2) = heave_rate;
      commands->body_velocity_B(5) = heading_out;
      break;
    }
    case SteeringKind::kThrusters: {
      // A thruster-steered vehicle turns before it goes: surge demand scaled by the
      // cosine of its heading error (zero beyond 90 deg), so turns stay tight.
      desired_speed_mps *= std::max(0.0, std::cos(WrapToPi(desired_heading_rad - rpy.yaw_rad)));
      status.desired_speed_mps = desired_speed_mps;
      Vector6d nu_d = Vector6d::Zero();
      nu_d(0) = desired_speed_mps;
      const double surge_ff_n =
          HydrodynamicForce(model, nu_d, m.water_density_kgpm3)(0);
      const double heave_ff_n = Restoring(model, R_WB)(2) +
                                m.gains.heave_inertia * m.depth_reference.acceleration() +
                                m.gains.heave_damping * w_ref;
      Vector6d primary = Vector6d::Zero(), secondary = Vector6d::Zero();
      primary(2) = m.depth.Update(z_ref, depth_m, v_W.z() - w_ref, dt_s, heave_ff_n);
      primary(5) = heading_out;
      secondary(0) = m.speed.Update(desired_speed_mps, nav.nu_B(0), surge_ff_n, dt_s);
      m.allocator.Allocate(primary, secondary, nav.nu_B, &commands->thruster);
      break;
    }
    case SteeringKind::kFins: {
      // Depth -> pitch setpoint: going deeper needs the nose down (theta < 0).
      // z' = -U sin(theta): the reference's rate w_ref is fed forward as -w_ref / U.
      const double speed_ff_mps = std::max(desired_speed_mps, 0.3);
      const double pitch_d_rad =
          -m.depth.Update(z_ref, depth_m, v_W.z() - w_ref, dt_s, w_ref / speed_ff_mps);
      status.desired_pitch_rad = pitch_d_rad;
      const double stern_rad = m.pitch.Update(pitch_d_rad, rpy.pitch_rad, nav.nu_B(4), dt_s);
      for (size_t i = 0; i < model.fins.size(); ++i) {
        commands->fin_angle_rad[i] = m.rudder_sign[i] * heading_out + m.stern_sign[i] * stern_rad;
      }
      Vector6d nu_d = Vector6d::Zero();
      nu_d(0) = desired_speed_mps;
      const double surge_ff_n =
          desired_speed_mps > 0.0 ? HydrodynamicForce(model, nu_d, m.water_density_kgpm3)(0) : 0.0;
      const double surge_n = m.speed.Update(desired_speed_mps, nav.nu_B(0), surge_ff_n, dt_s);
      for (size_t i = 0; i < model.thrusters.size(); ++i) {
        if (m.propeller_share[i] == 0.0) continue;
        const ThrusterModel& t = model.thrusters[i];
        const Eigen::Vector3d v_thruster_B =
            nav.nu_B.head<3>() + nav.nu_B.tail<3>().cross(t.position_body_m);
        commands->thruster[i] =
            ThrusterCommandForThrust(t, m.propeller_share[i] * surge_n,
                                     t.direction_body.dot(v_thruster_B), m.water_density_kgpm3);
      }
      break;
    }
  }
}

}  // namespace bathyray
