#include "dynamics_client/dynamics/vehicle_model.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <sstream>
#include <stdexcept>
#include <string_view>
#include <unordered_map>
#include <utility>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>

#include "proto/checks.h"
#include "dynamics_client/dynamics/skew.h"
#include "dynamics_client/environment/environment_model.h"

namespace bathyray {
namespace {

// Unit vectors in files are typed by hand; allow rounding, not a wrong vector.
constexpr double kUnitVectorTolerance = 1e-6;
constexpr double kSymmetryTolerance = 1e-9;

std::string Format(const Eigen::Vector3d& v) {
  std::ostringstream os;
  os.precision(10);
  os << "(" << v.x() << ", " << v.y() << ", " << v.z() << ")";
  return os.str();
}

void RequireEmpty(const std::string& error) {
  if (!error.empty()) throw std::invalid_argument(error);
}

template <typename Matrix>
void RequireSymmetric(const Matrix& A, std::string_view field) {
  for (int i = 0; i < A.rows(); ++i) {
    for (int j = i + 1; j < A.cols(); ++j) {
      const double scale = std::max({1.0, std::abs(A(i, j)), std::abs(A(j, i))});
      if (std::abs(A(i, j) - A(j, i)) > kSymmetryTolerance * scale) {
        ThrowInvalidArgument(field, " must be symmetric, got (", i, ",", j, ") = ", A(i, j),
                             " but (", j, ",", i, ") = ", A(j, i));
      }
    }
  }
}

// Reports the smallest eigenvalue so the user sees how far off the matrix is.
template <typename Matrix>
void RequirePositiveDefinite(const Matrix& A, std::string_view what) {
  const Eigen::LLT<Matrix> llt(A);
  if (llt.info() == Eigen::Success) return;
  const Eigen::SelfAdjointEigenSolver<Matrix> eig(A, Eigen::EigenvaluesOnly);
  ThrowInvalidArgument(what, " must be positive definite, got smallest eigenvalue ",
                       eig.eigenvalues()(0));
}

Matrix6d ReadMatrix6(const v1::Matrix6& m, const std::string& field) {
  RequireEmpty(ValidateMatrix6(m, field));
  return ToEigen(m);
}

Matrix6d ReadDamping(const v1::Matrix6& m, const std::string& field) {
  const Matrix6d D = ReadMatrix6(m, field);
  for (int i = 0; i < 6; ++i) {
    // A negative diagonal feeds energy in: almost always a sign slip in the file.
    if (D(i, i) < 0.0) {
      ThrowInvalidArgument(field, " diagonal must be >= 0, got (", i, ",", i, ") = ", D(i, i));
    }
  }
  return D;
}

Eigen::Matrix3d ReadInertia(const v1::VehicleSpec& spec) {
  const int n = spec.inertia_kgm2_size();
  if (n != 3 && n != 9) {
    ThrowInvalidArgument("inertia_kgm2 must have 3 (diagonal) or 9 (row-major) values, got ", n);
  }
  for (int i = 0; i < n; ++i) {
    if (!std::isfinite(spec.inertia_kgm2(i))) {
      ThrowInvalidArgument("inertia_kgm2[", i, "] must be finite, got ", spec.inertia_kgm2(i));
    }
  }
  Eigen::Matrix3d I = Eigen::Matrix3d::Zero();
  if (n == 3) {
    for (int i = 0; i < 3; ++i) I(i, i) = spec.inertia_kgm2(i);
  } else {
    for (int i = 0; i < 9; ++i) I(i / 3, i % 3) = spec.inertia_kgm2(i);
  }
  RequireSymmetric(I, "inertia_kgm2");
  return I;
}

Eigen::Vector3d ReadVector(const v1::Vector3& v, const std::string& field) {
  RequireEmpty(ValidateVector3(v, field));
  return ToEigen(v);
}

Eigen::Vector3d ReadUnitVector(const v1::Vector3& v, const std::string& field) {
  const Eigen::Vector3d u = ReadVector(v, field);
  if (std::abs(u.norm() - 1.0) > kUnitVectorTolerance) {
    ThrowInvalidArgument(field, " must be a unit vector, got ", Format(u));
  }
  return u.normalized();
}

void ReadThrusterDynamics(const v1::ThrusterSpec& spec, const std::string& path,
                          ThrusterModel* t) {
  switch (spec.model_case()) {
    case v1::ThrusterSpec::kBilinear: {
      t->kind = ThrusterKind::kBilinear;
      const auto& b = spec.bilinear();
      const std::string p = path + ".bilinear.";
      t->bilinear.speed_coeff_forward_n_per_rpm_mps = b.speed_coeff_forward_n_per_rpm_mps();
      t->bilinear.speed_coeff_backward_n_per_rpm_mps = b.speed_coeff_backward_n_per_rpm_mps();
      t->bilinear.torque_speed_coeff_forward_nm_per_rpm_mps =
          b.torque_speed_coeff_forward_nm_per_rpm_mps();
      t->bilinear.torque_speed_coeff_backward_nm_per_rpm_mps =
          b.torque_speed_coeff_backward_nm_per_rpm_mps();
      RequireFinite(b.speed_coeff_forward_n_per_rpm_mps(), p + "speed_coeff_forward_n_per_rpm_mps");
      RequireFinite(b.speed_coeff_backward_n_per_rpm_mps(),
                    p + "speed_coeff_backward_n_per_rpm_mps");
      RequireFinite(b.torque_speed_coeff_forward_nm_per_rpm_mps(),
                    p + "torque_speed_coeff_forward_nm_per_rpm_mps");
      RequireFinite(b.torque_speed_coeff_backward_nm_per_rpm_mps(),
                    p + "torque_speed_coeff_backward_nm_per_rpm_mps");
      break;
    }
    case v1::ThrusterSpec::kDynamicModel1: {
      t->kind = ThrusterKind::kDynamicModel1;
      const auto& m = spec.dynamic_model1();
      const std::string p = path + ".dynamic_model1.";
      RequirePositive(m.alpha_per_rad(), p + "alpha_per_rad");
      RequirePositive(m.beta_per_kgm2(), p + "beta_per_kgm2");
      RequireNonNegative(m.max_torque_nm(), p + "max_torque_nm");
      t->model1 = {m.alpha_per_rad(), m.beta_per_kgm2(), m.max_torque_nm()};
      break;
    }
    case v1::ThrusterSpec::kAxialFlow: {
      t->kind = ThrusterKind::kAxialFlow;
      const auto& a = spec.axial_flow();
      const std::string p = path + ".axial_flow.";
      AxialFlowParams& q = t->axial_flow;
      q.speed_commanded = a.speed_commanded();
      if (!q.speed_commanded) {
        if (!(a.k1_per_s() <= 0.0) || !std::isfinite(a.k1_per_s())) {
          ThrowInvalidArgument(p, "k1_per_s must be finite and <= 0, got ", a.k1_per_s());
        }
        RequirePositive(a.k2_radps2_per_v(), p + "k2_radps2_per_v");
        RequirePositive(a.ka_per_kgm2(), p + "ka_per_kgm2");
        RequireNonNegative(a.max_voltage_v(), p + "max_voltage_v");
      }
      RequirePositive(a.gamma_per_kg(), p + "gamma_per_kg");
      RequirePositive(a.delta_kg_per_m(), p + "delta_kg_per_m");
      RequirePositive(a.blade_radius_m(), p + "blade_radius_m");
      if (!(a.pitch_angle_rad() > 0.0 && a.pitch_angle_rad() < 0.5 * std::numbers::pi)) {
        ThrowInvalidArgument(p, "pitch_angle_rad must be in (0, pi/2), got ", a.pitch_angle_rad());
      }
      RequirePositive(a.duct_area_m2(), p + "duct_area_m2");
      RequirePositive(a.lift_coeff_max(), p + "lift_coeff_max");
      RequireNonNegative(a.drag_coeff_max(), p + "drag_coeff_max");
      q.k1_per_s = a.k1_per_s();
      q.k2_radps2_per_v = a.k2_radps2_per_v();
      q.ka_per_kgm2 = a.ka_per_kgm2();
      q.gamma_per_kg = a.gamma_per_kg();
      q.delta_kg_per_m = a.delta_kg_per_m();
      q.blade_radius_m = a.blade_radius_m();
      q.pitch_angle_rad = a.pitch_angle_rad();
      q.duct_area_m2 = a.duct_area_m2();
      q.lift_coeff_max = a.lift_coeff_max();
      q.drag_coeff_max = a.drag_coeff_max();
      q.max_voltage_v = a.max_voltage_v();
      break;
    }
    case v1::ThrusterSpec::kLookupTable: {
      t->kind = ThrusterKind::kLookupTable;
      const auto& l = spec.lookup_table();
      const std::string p = path + ".lookup_table.";
      if (l.command_size() < 2) {
        ThrowInvalidArgument(p, "command must have at least 2 values, got ", l.command_size());
      }
      if (l.thrust_n_size() != l.command_size()) {
        ThrowInvalidArgument(p, "thrust_n must have as many values as command (", l.command_size(),
                             "), got ", l.thrust_n_size());
      }
      if (l.torque_nm_size() != 0 && l.torque_nm_size() != l.command_size()) {
        ThrowInvalidArgument(p, "torque_nm must be empty or have as many values as command (",
                             l.command_size(), "), got ", l.torque_nm_size());
      }
      for (int i = 0; i < l.command_size(); ++i) {
        if (!std::isfinite(l.command(i))) {
          ThrowInvalidArgument(p, "command[", i, "] must be finite, got ", l.command(i));
        }
        if (!std::isfinite(l.thrust_n(i))) {
          ThrowInvalidArgument(p, "thrust_n[", i, "] must be finite, got ", l.thrust_n(i));
        }
        if (l.torque_nm_size() != 0 && !std::isfinite(l.torque_nm(i))) {
          ThrowInvalidArgument(p, "torque_nm[", i, "] must be finite, got ", l.torque_nm(i));
        }
        if (i > 0 && !(l.command(i) > l.command(i - 1))) {
          ThrowInvalidArgument(p, "command must be strictly increasing, got command[", i,
                               "] = ", l.command(i), " after ", l.command(i - 1));
        }
      }
      t->lookup_table.command.assign(l.command().begin(), l.command().end());
      t->lookup_table.thrust_n.assign(l.thrust_n().begin(), l.thrust_n().end());
      t->lookup_table.torque_nm.assign(l.torque_nm().begin(), l.torque_nm().end());
      if (l.torque_nm_size() != 0 && t->torque_axis_body == Eigen::Vector3d::Zero()) {
        ThrowInvalidArgument(
            path,
            ".torque_axis_body must be a unit vector (lookup_table.torque_nm is given), "
            "got (0, 0, 0)");
      }
      break;
    }
    case v1::ThrusterSpec::MODEL_NOT_SET:
      t->kind = ThrusterKind::kAffine;
      break;
  }
  if (spec.has_dc_motor()) {
    const std::string p = path + ".dc_motor.";
    if (t->kind == ThrusterKind::kDynamicModel1 ||
        (t->kind == ThrusterKind::kAxialFlow && !t->axial_flow.speed_commanded)) {
      ThrowInvalidArgument(
          path, ".dc_motor cannot drive ",
          t->kind == ThrusterKind::kDynamicModel1 ? "dynamic_model1" : "a model-2 axial_flow",
          " (it has its own motor equation)");
    }
    const auto& m = spec.dc_motor();
    RequirePositive(m.inertia_kgm2(), p + "inertia_kgm2");
    RequireNonNegative(m.damping_nms_per_rad(), p + "damping_nms_per_rad");
    RequirePositive(m.inductance_h(), p + "inductance_h");
    RequirePositive(m.resistance_ohm(), p + "resistance_ohm");
    RequirePositive(m.emf_constant_vs_per_rad(), p + "emf_constant_vs_per_rad");
    RequireNonNegative(m.load_torque_coeff_nm_per_rpm2(), p + "load_torque_coeff_nm_per_rpm2");
    RequireNonNegative(m.max_voltage_v(), p + "max_voltage_v");
    t->has_dc_motor = true;
    t->dc_motor = {m.inertia_kgm2(),  m.damping_nms_per_rad(),     m.inductance_h(),
                   m.resistance_ohm(), m.emf_constant_vs_per_rad(), m.load_torque_coeff_nm_per_rpm2(),
                   m.max_voltage_v()};
  }
  RequireNonNegative(spec.speed_time_constant_s(), path + ".speed_time_constant_s");
  t->speed_time_constant_s = spec.speed_time_constant_s();
  if (t->speed_time_constant_s > 0.0 &&
      (t->has_dc_motor || t->kind == ThrusterKind::kDynamicModel1 ||
       (t->kind == ThrusterKind::kAxialFlow && !t->axial_flow.speed_commanded))) {
    ThrowInvalidArgument(
        path, ".speed_time_constant_s must be 0 for a thruster with its own motor dynamics, got ",
        t->speed_time_constant_s);
  }
}

FinModel ReadFin(const v1::FinSpec& spec, const std::string& path) {
  FinModel f;
  f.name = spec.name();
  if (f.name.empty()) ThrowInvalidArgument(path, ".name must not be empty");
  f.position_body_m = ReadVector(spec.position_body_m(), path + ".position_body_m");
  f.lift_direction_body = ReadUnitVector(spec.lift_direction_body(), path + ".lift_direction_body");
  if (std::abs(f.lift_direction_body.x()) > 1e-6) {
    ThrowInvalidArgument(path, ".lift_direction_body must be perpendicular to body x, got ",
                         Format(f.lift_direction_body));
  }
  RequirePositive(spec.area_m2(), path + ".area_m2");
  RequirePositive(spec.lift_slope_per_rad(), path + ".lift_slope_per_rad");
  RequireNonNegative(spec.stall_angle_rad(), path + ".stall_angle_rad");
  RequirePositive(spec.max_angle_rad(), path + ".max_angle_rad");
  RequireNonNegative(spec.max_rate_radps(), path + ".max_rate_radps");
  RequireNonNegative(spec.time_constant_s(), path + ".time_constant_s");
  if (spec.time_constant_s() == 0.0 && spec.max_rate_radps() != 0.0) {
    ThrowInvalidArgument(path,
                         ".max_rate_radps must be 0 when time_constant_s is 0 (instant fin), got ",
                         spec.max_rate_radps());
  }
  f.area_m2 = spec.area_m2();
  f.lift_slope_per_rad = spec.lift_slope_per_rad();
  f.stall_angle_rad = spec.stall_angle_rad();
  f.max_angle_rad = spec.max_angle_rad();
  f.max_rate_radps = spec.max_rate_radps();
  f.time_constant_s = spec.time_constant_s();
  f.ignore_flow_incidence = spec.ignore_flow_incidence();
  return f;
}

ThrusterModel ReadThruster(const v1::ThrusterSpec& spec, const std::string& path) {
  ThrusterModel t;
  t.name = spec.name();
  if (t.name.empty()) ThrowInvalidArgument(path, ".name must not be empty");
  t.position_body_m = ReadVector(spec.position_body_m(), path + ".position_body_m");
  t.direction_body = ReadUnitVector(spec.direction_body(), path + ".direction_body");

  t.thrust_coeff_forward_n_per_rpm2 = spec.thrust_coeff_forward_n_per_rpm2();
  if (!(t.thrust_coeff_forward_n_per_rpm2 > 0.0) ||
      !std::isfinite(t.thrust_coeff_forward_n_per_rpm2)) {
    ThrowInvalidArgument(path, ".thrust_coeff_forward_n_per_rpm2 must be finite and > 0, got ",
                         t.thrust_coeff_forward_n_per_rpm2);
  }
  // A thruster that does not reverse is legal; its sense is set by direction_body.
  t.thrust_coeff_backward_n_per_rpm2 = spec.thrust_coeff_backward_n_per_rpm2();
  if (!(t.thrust_coeff_backward_n_per_rpm2 >= 0.0) ||
      !std::isfinite(t.thrust_coeff_backward_n_per_rpm2)) {
    ThrowInvalidArgument(path, ".thrust_coeff_backward_n_per_rpm2 must be finite and >= 0, got ",
                         t.thrust_coeff_backward_n_per_rpm2);
  }

  // Torque coefficients carry the propeller's sense of rotation, so any sign is valid.
  t.torque_coeff_forward_nm_per_rpm2 = spec.torque_coeff_forward_nm_per_rpm2();
  t.torque_coeff_backward_nm_per_rpm2 = spec.torque_coeff_backward_nm_per_rpm2();
  RequireFinite(t.torque_coeff_forward_nm_per_rpm2, path + ".torque_coeff_forward_nm_per_rpm2");
  RequireFinite(t.torque_coeff_backward_nm_per_rpm2,
                path + ".torque_coeff_backward_nm_per_rpm2");

  const std::string axis_field = path + ".torque_axis_body";
  const Eigen::Vector3d axis = ReadVector(spec.torque_axis_body(), axis_field);
  const bool has_torque =
      t.torque_coeff_forward_nm_per_rpm2 != 0.0 || t.torque_coeff_backward_nm_per_rpm2 != 0.0;
  if (has_torque || axis != Eigen::Vector3d::Zero()) {
    if (std::abs(axis.norm() - 1.0) > kUnitVectorTolerance) {
      ThrowInvalidArgument(axis_field, " must be a unit vector",
                           has_torque ? " (the torque coefficients are non-zero)" : "", ", got ",
                           Format(axis));
    }
    t.torque_axis_body = axis.normalized();
  }

  t.max_rpm = spec.max_rpm();
  if (!(t.max_rpm >= 0.0) || !std::isfinite(t.max_rpm)) {
    ThrowInvalidArgument(path, ".max_rpm must be finite and >= 0 (0 = unlimited), got ", t.max_rpm);
  }
  ReadThrusterDynamics(spec, path, &t);
  return t;
}

// Reads each element of a repeated field with read(element, "list[i]") and rejects
// duplicate names.
template <typename Spec, typename Reader, typename Model>
void ReadNamedList(const google::protobuf::RepeatedPtrField<Spec>& specs, const char* list,
                   Reader read, std::vector<Model>* out) {
  std::unordered_map<std::string, int> index_by_name;
  out->reserve(static_cast<std::size_t>(specs.size()));
  for (int i = 0; i < specs.size(); ++i) {
    const std::string path = std::string(list) + "[" + std::to_string(i) + "]";
    Model element = read(specs.Get(i), path);
    const auto [it, inserted] = index_by_name.emplace(element.name, i);
    if (!inserted) {
      ThrowInvalidArgument(path, ".name \"", element.name, "\" duplicates ", list, "[", it->second,
                           "].name");
    }
    out->push_back(std::move(element));
  }
}

}  // namespace

VehicleModel MakeVehicleModel(const v1::VehicleSpec& spec) {
  VehicleModel model;
  model.name = spec.name();
  if (model.name.empty()) ThrowInvalidArgument("name must not be empty");

  model.r_bg_body_m = ReadVector(spec.center_of_gravity_body_m(), "center_of_gravity_body_m");
  model.r_bb_body_m = ReadVector(spec.center_of_buoyancy_body_m(), "center_of_buoyancy_body_m");
  model.kinematic_only = spec.kinematic_only();
  const bool spheroid = spec.has_hull() && spec.hull().spheroid_mass_properties();
  Matrix6d spheroid_added_mass = Matrix6d::Zero();
  if (spec.has_hull()) {
    const v1::HullSpec& h = spec.hull();
    model.has_hull = true;
    RequirePositive(h.length_m(), "hull.length_m");
    RequirePositive(h.diameter_m(), "hull.diameter_m");
    if (!(h.length_m() > h.diameter_m())) {
      ThrowInvalidArgument("hull.length_m must be > hull.diameter_m (a slender hull), got ",
                           h.length_m(), " and ", h.diameter_m());
    }
    model.hull.length_m = h.length_m();
    model.hull.diameter_m = h.diameter_m();
    RequireNonNegative(h.axial_drag_coefficient(), "hull.axial_drag_coefficient");
    model.hull.axial_drag_coefficient = h.axial_drag_coefficient();
    if (h.axial_drag_coefficient() > 0.0) {
      RequirePositive(h.lift_area_ratio(), "hull.lift_area_ratio");
      RequirePositive(h.oswald_efficiency(), "hull.oswald_efficiency");
    }
    model.hull.lift_area_ratio = h.lift_area_ratio();
    model.hull.oswald_efficiency = h.oswald_efficiency();
    model.hull.cross_flow_drag = h.cross_flow_drag();
    model.hull.cross_flow_coefficient = HoernerCrossFlowCoefficient(h.diameter_m(), h.diameter_m());
    model.hull.drop_munk_moments = h.drop_munk_moments();
    RequireNonNegative(h.roll_added_inertia_ratio(), "hull.roll_added_inertia_ratio");
    if (spheroid) {
      const char* given = spec.mass_kg() != 0.0                  ? "mass_kg"
                          : spec.inertia_kgm2_size() != 0        ? "inertia_kgm2"
                          : spec.added_mass().values_size() != 0 ? "added_mass"
                          : spec.weight_n() != 0.0               ? "weight_n"
                          : spec.buoyancy_n() != 0.0             ? "buoyancy_n"
                                                                 : nullptr;
      if (given != nullptr) {
        ThrowInvalidArgument(given,
                             " must be left out with hull.spheroid_mass_properties (it is computed "
                             "from the hull)");
      }
      RequirePositive(h.spheroid_density_kgpm3(), "hull.spheroid_density_kgpm3");
      RequirePositive(h.gravity_mps2(), "hull.gravity_mps2");
      const SpheroidMassProperties props = ComputeSpheroidMassProperties(
          h.length_m(), h.diameter_m(), h.spheroid_density_kgpm3(), h.roll_added_inertia_ratio());
      model.mass_kg = props.mass_kg;
      // Parallel axes: I_O = I_CG - m S(r_g)^2 (Fossen's H^T M_CG H).
      const Eigen::Matrix3d S_rg = Skew(model.r_bg_body_m);
      model.inertia_kgm2 =
          Eigen::Matrix3d(props.inertia_cg_kgm2.asDiagonal()) - props.mass_kg * S_rg * S_rg;
      spheroid_added_mass = props.added_mass_diagonal.asDiagonal();
      model.weight_n = props.mass_kg * h.gravity_mps2();
      model.buoyancy_n = model.weight_n;
    }
  }
  if (!spheroid) {
    model.mass_kg = spec.mass_kg();
    if (!(model.mass_kg > 0.0) || !std::isfinite(model.mass_kg)) {
      ThrowInvalidArgument("mass_kg must be finite and > 0, got ", model.mass_kg);
    }
    model.inertia_kgm2 = ReadInertia(spec);
    model.weight_n = spec.weight_n();
    if (!(model.weight_n > 0.0) || !std::isfinite(model.weight_n)) {
      ThrowInvalidArgument("weight_n must be finite and > 0, got ", model.weight_n);
    }
    model.buoyancy_n = spec.buoyancy_n();
    if (!(model.buoyancy_n >= 0.0) || !std::isfinite(model.buoyancy_n)) {
      ThrowInvalidArgument("buoyancy_n must be finite and >= 0, got ", model.buoyancy_n);
    }
  }

  // Fossen (2011) eq. 3.44, with the inertia taken about O as the file gives it.
  const double m = model.mass_kg;
  const Eigen::Matrix3d S_rg = Skew(model.r_bg_body_m);
  model.M_RB.topLeftCorner<3, 3>() = m * Eigen::Matrix3d::Identity();
  model.M_RB.topRightCorner<3, 3>() = -m * S_rg;
  model.M_RB.bottomLeftCorner<3, 3>() = m * S_rg;
  model.M_RB.bottomRightCorner<3, 3>() = model.inertia_kgm2;
  // Fails when the inertia about the CG, I_O - m S(r_g)^T S(r_g), is not positive.
  RequirePositiveDefinite(
      model.M_RB, "M_RB from mass_kg, inertia_kgm2 (about O) and center_of_gravity_body_m");

  model.M_A = spheroid ? spheroid_added_mass : ReadMatrix6(spec.added_mass(), "added_mass");
  // The skew-symmetric C_A(nu) (Fossen Thm 3.2) needs a symmetric M_A.
  RequireSymmetric(model.M_A, "added_mass");
  model.M = model.M_RB + model.M_A;
  RequirePositiveDefinite(model.M, "M = M_RB + added_mass");
  const Eigen::LLT<Matrix6d> llt(model.M);
  model.M_inverse = llt.solve(Matrix6d::Identity());
  model.M_inverse = 0.5 * (model.M_inverse + model.M_inverse.transpose()).eval();

  model.D_L_forward = ReadDamping(spec.linear_damping(), "linear_damping");
  model.D_L_backward = spec.linear_damping_backward().values_size() == 0
                           ? model.D_L_forward
                           : ReadDamping(spec.linear_damping_backward(), "linear_damping_backward");
  model.D_Q_forward = ReadDamping(spec.quadratic_damping(), "quadratic_damping");
  model.D_Q_backward =
      spec.quadratic_damping_backward().values_size() == 0
          ? model.D_Q_forward
          : ReadDamping(spec.quadratic_damping_backward(), "quadratic_damping_backward");

  if (spec.has_hull() && spec.hull().has_damping()) {
    const v1::HullDampingSpec& d = spec.hull().damping();
    const double times[4] = {d.surge_time_constant_s(), d.sway_time_constant_s(),
                             d.heave_time_constant_s(), d.yaw_time_constant_s()};
    const char* names[4] = {"surge_time_constant_s", "sway_time_constant_s",
                            "heave_time_constant_s", "yaw_time_constant_s"};
    const int rows[4] = {0, 1, 2, 5};
    for (int k = 0; k < 4; ++k) {
      RequireNonNegative(times[k], std::string("hull.damping.") + names[k]);
      if (times[k] > 0.0) {
        model.hull.linear_damping_diagonal(rows[k]) = model.M(rows[k], rows[k]) / times[k];
      }
    }
    const double zetas[2] = {d.roll_damping_ratio(), d.pitch_damping_ratio()};
    const char* zeta_names[2] = {"roll_damping_ratio", "pitch_damping_ratio"};
    const double metacentric_nm = model.weight_n * (model.r_bg_body_m.z() - model.r_bb_body_m.z());
    for (int k = 0; k < 2; ++k) {
      const std::string field = std::string("hull.damping.") + zeta_names[k];
      RequireNonNegative(zetas[k], field);
      if (zetas[k] == 0.0) continue;
      if (!(metacentric_nm > 0.0)) {
        ThrowInvalidArgument(
            field,
            " needs the centre of gravity below the centre of buoyancy (z_g > z_b), got "
            "z_g = ",
            model.r_bg_body_m.z(), ", z_b = ", model.r_bb_body_m.z());
      }
      const int row = 3 + k;
      const double omega_n = std::sqrt(metacentric_nm / model.M(row, row));
      model.hull.linear_damping_diagonal(row) = model.M(row, row) * 2.0 * zetas[k] * omega_n;
    }
    RequireNonNegative(d.speed_decay_s_per_m(), "hull.damping.speed_decay_s_per_m");
    model.hull.speed_decay_s_per_m = d.speed_decay_s_per_m();
    model.hull.constant_yaw_damping = d.constant_yaw_damping();
  }
  if (model.has_hull) {
    model.hull_height_m = model.hull.diameter_m;
  } else {
    const double volume_m3 = model.buoyancy_n / (kDefaultWaterDensityKgpm3 * 9.81);
    model.hull_height_m = std::cbrt(6.0 * volume_m3 / std::numbers::pi);
  }

  model.damping_general = !(model.D_Q_forward.isZero(0.0) && model.D_Q_backward.isZero(0.0) &&
                            model.D_L_backward == model.D_L_forward);

  ReadNamedList(spec.fins(), "fins", ReadFin, &model.fins);
  ReadNamedList(spec.thrusters(), "thrusters", ReadThruster, &model.thrusters);
  return model;
}

}  // namespace bathyray
