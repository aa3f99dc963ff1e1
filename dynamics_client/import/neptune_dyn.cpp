#include "dynamics_client/import/neptune_dyn.h"

#include <cmath>
#include <map>
#include <numbers>
#include <stdexcept>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "dynamics_client/dynamics/skew.h"
#include "dynamics_client/dynamics/vehicle_model.h"
#include "dynamics_client/import/import_report.h"
#include "dynamics_client/import/neptune_text.h"
#include "proto/number_text.h"

namespace bathyray {
namespace {

using Matrix6 = Eigen::Matrix<double, 6, 6>;

Matrix6 ReadMatrix(const NeptuneEntry& e, const std::string& file) {
  const std::vector<double> v = NeptuneNumbers(e, 36, file);
  Matrix6 m;
  for (int i = 0; i < 6; ++i) {
    for (int j = 0; j < 6; ++j) m(i, j) = v[static_cast<size_t>(6 * i + j)];
  }
  return m;
}

void SetMatrix(const Matrix6& m, v1::Matrix6* out) {
  out->clear_values();
  const bool diagonal = (m - Matrix6(m.diagonal().asDiagonal())).cwiseAbs().maxCoeff() == 0.0;
  if (diagonal) {
    for (int i = 0; i < 6; ++i) out->add_values(m(i, i));
  } else {
    for (int i = 0; i < 6; ++i) {
      for (int j = 0; j < 6; ++j) out->add_values(m(i, j));
    }
  }
}

Eigen::Vector3d ReadVector(const NeptuneEntry& e, const std::string& file) {
  const std::vector<double> v = NeptuneNumbers(e, 3, file);
  return {v[0], v[1], v[2]};
}

void SetVector(const Eigen::Vector3d& v, v1::Vector3* out) {
  out->set_x(v.x());
  out->set_y(v.y());
  out->set_z(v.z());
}

struct Motor {
  std::string name;
  int line = 0;
  std::map<std::string, const NeptuneEntry*> entries;
};

// Lever arm length and sign from CQ / CT in the two senses; see neptune_dyn.h.
struct ArmChoice {
  double k_m = 0.0;
  std::string note;
};

}  // namespace

v1::VehicleSpec ImportNeptuneDyn(const std::string& text, const std::string& file,
                                 const std::string& vehicle_name, const NeptuneOptions& options,
                                 ImportReport* report) {
  const std::vector<NeptuneEntry> entries = ParseNeptuneText(text, file);
  std::map<std::string, const NeptuneEntry*> top;
  std::vector<Motor> motors;
  for (const NeptuneEntry& e : entries) {
    CheckNeptuneKey(e, {"Mf", "Mb", "DLf", "DLb", "DQf", "DQb", "b", "bc", "w", "gc", "motor"},
                    "a .DYN file", file);
    if (e.key == "motor") {
      if (!e.has_block) ThrowImportError(file, e.line, "motor: needs a block 'motor <NAME><...>'");
      Motor m;
      m.name = NeptuneWord(e, file);
      m.line = e.line;
      for (const NeptuneEntry& me : e.block) {
        CheckNeptuneKey(me, {"CTf", "CTb", "CQf", "CQb", "O", "PA"}, "motor " + m.name, file);
        if (!m.entries.emplace(me.key, &me).second) {
          ThrowImportError(file, me.line, "motor " + m.name + ": " + me.key + " is given twice");
        }
      }
      for (const Motor& other : motors) {
        if (other.name == m.name) {
          ThrowImportError(file, e.line, "motor " + m.name + " is defined twice");
        }
      }
      motors.push_back(std::move(m));
      continue;
    }
    if (e.has_block) ThrowImportError(file, e.line, e.key + ": takes values, not a block");
    if (!top.emplace(e.key, &e).second) ThrowImportError(file, e.line, e.key + " is given twice");
  }
  for (const char* required : {"Mf", "DLf", "b", "w"}) {
    if (!top.count(required)) {
      ThrowImportError(file, 0, std::string("missing '") + required + " <...>'");
    }
  }

  v1::VehicleSpec spec;
  spec.set_name(vehicle_name);
  const NeptuneEntry& mf_entry = *top["Mf"];
  const Matrix6 Mf = ReadMatrix(mf_entry, file);
  if ((Mf - Mf.transpose()).cwiseAbs().maxCoeff() > 1e-12 * Mf.cwiseAbs().maxCoeff()) {
    ThrowImportError(file, mf_entry.line, "Mf: the mass matrix must be symmetric");
  }
  if (top.count("Mb")) {
    const Matrix6 Mb = ReadMatrix(*top["Mb"], file);
    for (int i = 0; i < 6; ++i) {
      for (int j = 0; j < 6; ++j) {
        if (Mb(i, j) != Mf(i, j)) {
          report->NotMapped(file, top["Mb"]->line,
                            "Mb(" + std::to_string(i + 1) + "," + std::to_string(j + 1) + ")",
                            MessageNumber(Mb(i, j)) + " differs from Mf's " +
                                MessageNumber(Mf(i, j)) +
                                ": Bathyray has one mass matrix (Mf is used)");
        }
      }
    }
  }
  const double w_n = NeptuneNumber(*top["w"], file);
  const double b_n = NeptuneNumber(*top["b"], file);
  if (!(w_n > 0.0)) {
    ThrowImportError(file, top["w"]->line,
                     "w: the weight must be > 0 N, got " + MessageNumber(w_n));
  }
  if (!(b_n >= 0.0)) {
    ThrowImportError(file, top["b"]->line,
                     "b: the buoyancy must be >= 0 N, got " + MessageNumber(b_n));
  }
  spec.set_weight_n(w_n);
  spec.set_buoyancy_n(b_n);
  const Eigen::Vector3d r_bg = top.count("gc") ? ReadVector(*top["gc"], file) : Eigen::Vector3d::Zero();
  const Eigen::Vector3d r_bb = top.count("bc") ? ReadVector(*top["bc"], file) : Eigen::Vector3d::Zero();
  if (!top.count("gc")) report->Assume(file, 0, "gc", "not given: the CG is at the body origin");
  if (!top.count("bc")) report->Assume(file, 0, "bc", "not given: the CB is at the body origin");
  SetVector(r_bg, spec.mutable_center_of_gravity_body_m());
  SetVector(r_bb, spec.mutable_center_of_buoyancy_body_m());

  // Rigid-body part of Mf.
  double mass_kg = w_n / options.gravity_mps2;
  if (options.mass_kg) {
    mass_kg = *options.mass_kg;
    report->Assume(
        file, mf_entry.line, "Mf",
        "M_RB from the given mass " + MessageNumber(mass_kg) + " kg; added_mass = Mf - M_RB");
  } else {
    report->Assume(file, top["w"]->line, "w",
                   "rigid-body mass_kg = w / g = " + MessageNumber(w_n) + " N / " +
                       MessageNumber(options.gravity_mps2) + " m/s^2 = " + MessageNumber(mass_kg) +
                       " kg (the .DYN gives only M = M_RB + M_A); added_mass = Mf - M_RB");
  }
  Eigen::Matrix3d inertia = Eigen::Matrix3d::Zero();
  if (options.inertia_kgm2.size() == 3) {
    inertia = Eigen::Vector3d(options.inertia_kgm2[0], options.inertia_kgm2[1],
                              options.inertia_kgm2[2]).asDiagonal();
    report->Assume(file, mf_entry.line, "Mf", "rigid-body inertia from the given values");
  } else if (options.inertia_kgm2.size() == 9) {
    for (int i = 0; i < 9; ++i) inertia(i / 3, i % 3) = options.inertia_kgm2[static_cast<size_t>(i)];
    report->Assume(file, mf_entry.line, "Mf", "rigid-body inertia from the given tensor");
  } else if (options.inertia_kgm2.empty()) {
    const double volume_m3 = b_n / (options.water_density_kgpm3 * options.gravity_mps2);
    const double radius_m =
        volume_m3 > 0.0 ? std::cbrt(3.0 * volume_m3 / (4.0 * std::numbers::pi)) : 0.0;
    double sphere = 0.4 * mass_kg * radius_m * radius_m;
    std::string how =
        "a solid sphere of the displaced volume b / (rho g) (r = " + MessageNumber(radius_m) +
        " m): 2/5 m r^2 = " + MessageNumber(sphere) + " kg m^2";
    for (int i = 0; i < 3; ++i) {
      double value = sphere;
      if (!(value > 0.0) || value >= 0.5 * Mf(3 + i, 3 + i)) {
        value = 0.5 * Mf(3 + i, 3 + i);
        how += "; axis " + std::to_string(i + 1) + " capped at half of Mf's diagonal, " +
               MessageNumber(value);
      }
      inertia(i, i) = value;
    }
    report->Assume(file, mf_entry.line, "Mf",
                   "rigid-body inertia (not in the .DYN) from " + how +
                       "; the motion in still water depends only on M = Mf");
  } else {
    throw std::invalid_argument("inertia: give 3 or 9 values, got " +
                                std::to_string(options.inertia_kgm2.size()));
  }
  spec.set_mass_kg(mass_kg);
  for (int i = 0; i < 3; ++i) {
    if (options.inertia_kgm2.size() == 9) {
      for (int j = 0; j < 3; ++j) spec.add_inertia_kgm2(inertia(i, j));
    } else {
      spec.add_inertia_kgm2(inertia(i, i));
    }
  }
  Matrix6 M_RB = Matrix6::Zero();
  const Eigen::Matrix3d S_rg = Skew(r_bg);
  M_RB.topLeftCorner<3, 3>() = mass_kg * Eigen::Matrix3d::Identity();
  M_RB.topRightCorner<3, 3>() = -mass_kg * S_rg;
  M_RB.bottomLeftCorner<3, 3>() = mass_kg * S_rg;
  M_RB.bottomRightCorner<3, 3>() = inertia;
  Matrix6 M_A = Mf - M_RB;
  M_A = 0.5 * (M_A + M_A.transpose());
  SetMatrix(M_A, spec.mutable_added_mass());

  SetMatrix(ReadMatrix(*top["DLf"], file), spec.mutable_linear_damping());
  if (top.count("DLb")) {
    SetMatrix(ReadMatrix(*top["DLb"], file), spec.mutable_linear_damping_backward());
  }
  if (top.count("DQf")) SetMatrix(ReadMatrix(*top["DQf"], file), spec.mutable_quadratic_damping());
  if (top.count("DQb")) {
    SetMatrix(ReadMatrix(*top["DQb"], file), spec.mutable_quadratic_damping_backward());
  }

  std::vector<std::pair<Eigen::Vector3d, Eigen::Vector3d>> placed;  // (position, direction)
  for (const Motor& m : motors) {
    const std::string where = "motor " + m.name;
    auto get = [&](const char* key) -> const NeptuneEntry* {
      auto it = m.entries.find(key);
      return it == m.entries.end() ? nullptr : it->second;
    };
    if (!get("CTf")) ThrowImportError(file, m.line, where + ": missing 'CTf <...>'");
    if (!get("O")) {
      ThrowImportError(file, m.line, where + ": missing 'O <x y z>' (the thrust direction)");
    }
    v1::ThrusterSpec* t = spec.add_thrusters();
    t->set_name(m.name);
    const double ctf = NeptuneNumber(*get("CTf"), file);
    double ctb = get("CTb") ? NeptuneNumber(*get("CTb"), file) : ctf;
    if (!get("CTb")) report->Assume(file, m.line, where + ".CTb", "not given: CTb = CTf");
    if (!(ctf > 0.0)) {
      ThrowImportError(file, get("CTf")->line,
                       where + ": CTf must be > 0 N/rpm^2, got " + MessageNumber(ctf));
    }
    if (ctb < 0.0) {
      report->Assume(file, get("CTb")->line, where + ".CTb",
                     MessageNumber(ctb) + " read as a magnitude (thrust reverses with the rpm)");
      ctb = -ctb;
    }
    t->set_thrust_coeff_forward_n_per_rpm2(ctf);
    t->set_thrust_coeff_backward_n_per_rpm2(ctb);
    Eigen::Vector3d o = ReadVector(*get("O"), file);
    if (!(o.norm() > 0.0)) ThrowImportError(file, get("O")->line, where + ": O must not be zero");
    if (std::abs(o.norm() - 1.0) > 1e-9) {
      report->Assume(file, get("O")->line, where + ".O", "normalised to a unit vector");
      o.normalize();
    }
    SetVector(o, t->mutable_direction_body());
    const double cqf = get("CQf") ? NeptuneNumber(*get("CQf"), file) : 0.0;
    const double cqb = get("CQb") ? NeptuneNumber(*get("CQb"), file) : 0.0;
    Eigen::Vector3d position = Eigen::Vector3d::Zero();
    if (cqf == 0.0 && cqb == 0.0) {
      report->Assume(file, m.line, where, "no torque coefficients: thruster at the body origin");
    } else {
      if (!get("PA")) {
        ThrowImportError(file, m.line, where + ": CQ given without 'PA <x y z>' (its axis)");
      }
      Eigen::Vector3d pa = ReadVector(*get("PA"), file);
      if (!(pa.norm() > 0.0)) {
        ThrowImportError(file, get("PA")->line, where + ": PA must not be zero");
      }
      pa.normalize();
      const double cos_angle = std::abs(pa.dot(o));
      const bool reaction =
          options.torque == NeptuneOptions::Torque::kReaction || cos_angle > 1.0 - 1e-9;
      if (reaction) {
        t->set_torque_coeff_forward_nm_per_rpm2(cqf);
        t->set_torque_coeff_backward_nm_per_rpm2(cqb);
        SetVector(pa, t->mutable_torque_axis_body());
        report->Assume(file, m.line, where,
                       "CQf/CQb kept as a reaction torque about PA; the thruster sits at the "
                       "body origin (the .DYN gives no position)");
      } else if (cos_angle > 1e-9) {
        ThrowImportError(
            file, get("PA")->line,
            where +
                ": PA is neither parallel nor perpendicular to O; give --neptune-torque "
                "reaction to read CQ as a reaction torque");
      } else {
        const Eigen::Vector3d arm_dir = o.cross(pa);
        const double kf = cqf / ctf;
        const double kb = ctb > 0.0 ? cqb / ctb : kf;
        double k = kf;
        const int cq_line = get("CQf") ? get("CQf")->line : m.line;
        if (kf != 0.0 && kb != 0.0 && (kf > 0.0) != (kb > 0.0)) {
          auto taken = [&](double kk) {
            const Eigen::Vector3d p = kk * arm_dir;
            for (const auto& [pos, dir] : placed) {
              if ((pos - p).norm() < 1e-9 && (dir - o).norm() < 1e-9) return true;
            }
            return false;
          };
          const double k_backward_sign = std::copysign(std::abs(kf), kb);
          if (taken(kf) && !taken(k_backward_sign)) {
            k = k_backward_sign;
            report->Assume(file, cq_line, where + ".CQf",
                           "sign disagrees with CQb and would put this thruster where another "
                           "of the same direction is: read as a misprint, arm " +
                               MessageNumber(k) + " m from CQb's sign");
          } else {
            report->Assume(file, cq_line, where + ".CQb",
                           "sign disagrees with CQf; the arm follows CQf (" + MessageNumber(kf) +
                               " m), so the backward moment has the opposite sign of CQb");
          }
        }
        if (kb != 0.0 && std::abs(std::abs(kb) - std::abs(kf)) > 1e-9 * std::abs(kf)) {
          report->Assume(
              file, get("CQb") ? get("CQb")->line : m.line, where + ".CQb",
              "implies a lever arm of " + MessageNumber(std::abs(kb)) + " m against CQf's " +
                  MessageNumber(std::abs(kf)) + " m; the thruster sits at " +
                  MessageNumber(std::abs(kf)) + " m, so the backward moment is " +
                  MessageNumber(100.0 * (std::abs(kf) / std::abs(kb) - 1.0)) + " % off CQb");
        }
        position = k * arm_dir + Eigen::Vector3d::Zero();  // + 0: no -0 in files and notes
        report->Assume(file, cq_line, where + ".CQf",
                       "CQ about PA read as the thrust's moment about the CG (PA is "
                       "perpendicular to O): thruster placed at r = (CQf/CTf) (O x PA) = (" +
                           MessageNumber(position.x()) + ", " + MessageNumber(position.y()) + ", " +
                           MessageNumber(position.z()) + ") m, no reaction torque");
      }
    }
    SetVector(position, t->mutable_position_body_m());
    placed.emplace_back(position, o);
  }
  try {
    (void)MakeVehicleModel(spec);
  } catch (const std::invalid_argument& e) {
    ThrowImportError(file, 0, std::string("the imported vehicle is not valid: ") + e.what());
  }
  return spec;
}

}  // namespace bathyray
