// REMUS 100 (remus100.yaml, Fossen 2021): spheroid mass properties from the hull's
// dimensions, the steady surge at full propeller speed against the steady-state
// balance thrust = drag computed here independently of the plant, a constant
// rudder's steady turning circle, and the turning and stern-plane pitch responses
// against a separate integrator of Fossen's own remus100.py equations.
#include <cmath>
#include <cstdio>
#include <numbers>
#include <string>
#include <vector>

#include <Eigen/Dense>
#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include "dynamics_client/dynamics/vehicle_plant.h"
#include "proto/message_file.h"

namespace bathyray {
namespace {

constexpr double kPi = std::numbers::pi;

const VehicleModel& Remus() {
  static const VehicleModel model = [] {
    v1::VehicleSpec spec;
    LoadMessageFile(std::string(BATHYRAY_SOURCE_DIR) + "/dynamics_client/vehicles/remus100.yaml",
                    &spec);
    return MakeVehicleModel(spec);
  }();
  return model;
}

VehicleState AtDepth(double z_m) {
  VehicleState s;
  s.p_WB_W_m = {0.0, 0.0, z_m};
  return s;
}

ActuatorCommands Full(double rudder_rad) {
  ActuatorCommands c;
  c.thruster = {1525.0};
  c.fin_angle_rad = {rudder_rad, 0.0};
  return c;
}

TEST(Remus100Test, SpheroidMassPropertiesFromDimensions) {
  const VehicleModel& m = Remus();
  const double a = 0.8, b = 0.095;
  const double mass = 4.0 / 3.0 * kPi * 1026.0 * a * b * b;
  EXPECT_NEAR(m.mass_kg, mass, 1e-9);
  EXPECT_NEAR(m.mass_kg, 31.03, 0.01);
  EXPECT_NEAR(m.weight_n, mass * 9.81, 1e-9);
  EXPECT_EQ(m.weight_n, m.buoyancy_n);
  // I_x about the CG 2/5 m b^2; about O (CG 0.02 m below) + m z_g^2 in pitch and yaw.
  EXPECT_NEAR(m.inertia_kgm2(0, 0), 0.4 * mass * b * b + mass * 0.02 * 0.02, 1e-12);
  EXPECT_NEAR(m.inertia_kgm2(2, 2), 0.2 * mass * (a * a + b * b), 1e-12);
  // Lamb's k1 for b/a = 0.11875 is about 0.025 (Fossen's Table for a 8.4:1 spheroid).
  EXPECT_GT(m.M_A(0, 0) / mass, 0.02);
  EXPECT_LT(m.M_A(0, 0) / mass, 0.04);
  EXPECT_GT(m.M_A(1, 1) / mass, 0.9);
  EXPECT_EQ(m.thrusters[0].name, "propeller");
  EXPECT_EQ(m.fins[0].name, "rudder");
  EXPECT_EQ(m.fins[1].name, "stern");
}

TEST(Remus100Test, FullPropellerSpeedReachesTheBalanceSurge) {
  const VehicleModel& model = Remus();
  const EnvironmentModel env;
  VehiclePlant plant(model, env, 1, AtDepth(20.0));
  for (int i = 0; i < 6000; ++i) plant.Step(Full(0.0), 0.01);  // 60 s
  const double u = plant.state().nu_B(0);

  // Independently: Fossen's propeller X = (1 - t) rho D^4 (K_T0 n^2 + (K_Tmax - K_T0) /
  // J_amax (0.944 u / D) n), n in rps, against the hull drag 1/2 rho u^2 C_d pi b^2 and
  // the low-speed damping (m + A11) / T_surge exp(-3 u) u.
  const double rho = 1026.0, D = 0.14, n = 1525.0 / 60.0, t_d = 0.1;
  const double k_t0 = 0.4566, k_tmax = 0.1798, j_max = 0.6632;
  const double b = 0.095;
  auto net = [&](double speed) {
    const double thrust = (1.0 - t_d) * rho * std::pow(D, 4) *
                          (k_t0 * n * n + (k_tmax - k_t0) / j_max * (0.944 * speed / D) * n);
    const double drag = 0.5 * rho * speed * speed * 0.42 * kPi * b * b +
                        model.M(0, 0) / 20.0 * std::exp(-3.0 * speed) * speed;
    return thrust - drag;
  };
  double lo = 0.0, hi = 5.0;
  for (int i = 0; i < 100; ++i) (net(0.5 * (lo + hi)) > 0.0 ? lo : hi) = 0.5 * (lo + hi);
  const double u_balance = 0.5 * (lo + hi);
  EXPECT_NEAR(u, u_balance, 0.02 * u_balance) << "balance " << u_balance;
  // Fossen's quoted figure, "2.5 m/s at 1525 rpm" (remus100.py), is the rounded value
  // of this balance (2.554 m/s, 2.1 % above it).
  EXPECT_NEAR(u, 2.5, 0.025 * 2.5);
  EXPECT_NEAR(plant.state().nu_B(1), 0.0, 0.01);
  // The propeller's torque heels it ~10 deg (K_prop against W z_g); it holds its depth
  // within a few cm/s.
  const Eigen::Vector3d v_W = plant.state().q_WB * plant.state().nu_B.head<3>();
  EXPECT_LT(std::abs(v_W.z()), 0.05);
  const Eigen::Vector3d rpy = plant.state().q_WB.toRotationMatrix().eulerAngles(2, 1, 0);
  std::printf("surge %.5f m/s (balance %.5f), yaw %.4f pitch %.4f roll %.4f rad, z %.3f m\n", u,
              u_balance, rpy(0), rpy(1), rpy(2), plant.state().p_WB_W_m.z());
}

// Algebraic (Kasa) least-squares circle through points: returns centre and radius.
Eigen::Vector3d FitCircle(const std::vector<Eigen::Vector2d>& points) {
  Eigen::MatrixXd A(points.size(), 3);
  Eigen::VectorXd rhs(points.size());
  for (std::size_t i = 0; i < points.size(); ++i) {
    const Eigen::Index k = static_cast<Eigen::Index>(i);
    A(k, 0) = 2.0 * points[i].x();
    A(k, 1) = 2.0 * points[i].y();
    A(k, 2) = 1.0;
    rhs(k) = points[i].squaredNorm();
  }
  const Eigen::Vector3d s = A.colPivHouseholderQr().solve(rhs);
  return {s(0), s(1), std::sqrt(s(2) + s(0) * s(0) + s(1) * s(1))};
}

TEST(Remus100Test, ConstantRudderGivesASteadyTurningCircle) {
  const VehicleModel& model = Remus();
  const EnvironmentModel env;
  VehiclePlant plant(model, env, 1, AtDepth(20.0));
  const double dt = 0.01;
  const ActuatorCommands c = Full(15.0 * kPi / 180.0);
  for (int i = 0; i < 10000; ++i) plant.Step(c, dt);  // 100 s of transient
  const double r = plant.state().nu_B(5);
  ASSERT_GT(r, 0.0) << "a positive rudder turns to starboard";
  const double period_s = 2.0 * kPi / r;
  std::vector<Eigen::Vector2d> first, second;
  const int per_turn = static_cast<int>(period_s / dt);
  for (int i = 0; i < 2 * per_turn; ++i) {
    plant.Step(c, dt);
    const Eigen::Vector2d p = plant.state().p_WB_W_m.head<2>();
    (i < per_turn ? first : second).push_back(p);
  }
  const Eigen::Vector3d c1 = FitCircle(first);
  const Eigen::Vector3d c2 = FitCircle(second);
  const double radius = c1(2);
  EXPECT_GT(radius, 2.0);
  EXPECT_LT(radius, 100.0);
  EXPECT_NEAR(c2(2), radius, 0.01 * radius);
  EXPECT_LT((c2.head<2>() - c1.head<2>()).norm(), 0.01 * radius);
  // Every point of a turn on the fitted circle.
  for (const auto& p : second) {
    ASSERT_NEAR((p - c2.head<2>()).norm(), c2(2), 0.01 * radius);
  }
  // Steady turn: R = U / r with U the speed over ground.
  const Eigen::Vector3d v_W = plant.state().q_WB * plant.state().nu_B.head<3>();
  const double yaw_rate = (plant.state().q_WB * plant.state().nu_B.tail<3>()).z();
  EXPECT_NEAR(v_W.head<2>().norm() / yaw_rate, radius, 0.01 * radius);
  std::printf("turning circle: radius %.3f m, period %.2f s, depth change %.3f m\n", radius,
              period_s, plant.state().p_WB_W_m.z() - 20.0);
}

// Fossen's remus100.py (PythonVehicleSimulator, file of 2025-01-15, commit 7e1db8e) with
// constant rudder, stern plane and propeller speed, re-implemented from his file and
// gnc.py (m2c, Hmtrx, gvect, crossFlowDrag, forceLiftDrag, Hoerner) and integrated by
// RK4 in Euler angles, sharing no code with the plant. No current.
class FossenRemus100 {
 public:
  // eta = (x, y, z, phi, theta, psi), nu = (u, v, w, p, q, r).
  using Vector12d = Eigen::Matrix<double, 12, 1>;

  FossenRemus100(double rudder_rad, double stern_rad, double rpm)
      : delta_r_(rudder_rad), delta_s_(stern_rad), n_rps_(rpm / 60.0) {
    const double a = kL / 2.0, b = kDiam / 2.0;
    const double m = 4.0 / 3.0 * kPi * kRho * a * b * b;
    const double ix = 0.4 * m * b * b, iy = 0.2 * m * (a * a + b * b);
    Matrix6d m_cg = Matrix6d::Zero();
    m_cg.diagonal() << m, m, m, ix, iy, iy;
    // Hmtrx(r) = [I, S(r)^T; 0, I] with r_bg = (0, 0, 0.02).
    Matrix6d h = Matrix6d::Identity();
    h.block<3, 3>(0, 3) << 0.0, kZg, 0.0, -kZg, 0.0, 0.0, 0.0, 0.0, 0.0;
    m_rb_ = h.transpose() * m_cg * h;
    const double e = std::sqrt(1.0 - (b / a) * (b / a));
    const double ln = std::log((1.0 + e) / (1.0 - e));
    const double alpha0 = 2.0 * (1.0 - e * e) / std::pow(e, 3) * (0.5 * ln - e);
    const double beta0 = 1.0 / (e * e) - (1.0 - e * e) / (2.0 * std::pow(e, 3)) * ln;
    const double k1 = alpha0 / (2.0 - alpha0), k2 = beta0 / (2.0 - beta0);
    const double kp = std::pow(e, 4) * (beta0 - alpha0) /
                      ((2.0 - e * e) * (2.0 * e * e - (2.0 - e * e) * (beta0 - alpha0)));
    m_a_ = Matrix6d::Zero();
    m_a_.diagonal() << m * k1, m * k2, m * k2, 0.3 * ix, kp * iy, kp * iy;
    const Matrix6d mass = m_rb_ + m_a_;
    m_inv_ = mass.inverse();
    weight_ = m * 9.81;
    const double w_roll = std::sqrt(weight_ * kZg / mass(3, 3));
    const double w_pitch = std::sqrt(weight_ * kZg / mass(4, 4));
    d_ << mass(0, 0) / 20.0, mass(1, 1) / 20.0, mass(2, 2) / 20.0,
        mass(3, 3) * 2.0 * 0.3 * w_roll, mass(4, 4) * 2.0 * 0.8 * w_pitch, mass(5, 5) / 1.0;
    s_ = 0.7 * kL * kDiam;
    cd0_ = 0.42 * kPi * b * b / s_;
    // Hoerner at B / 2T = 0.5, between his points (0.4933, 1.2108) and (0.5585, 1.0836).
    cd_2d_ = 1.2108 + (0.5 - 0.4933) / (0.5585 - 0.4933) * (1.0836 - 1.2108);
  }

  Vector12d Derivative(const Vector12d& x) const {
    const Vector6d nu = x.tail<6>();
    const double phi = x(3), theta = x(4), psi = x(5);
    const double u = nu(0), v = nu(1), w = nu(2);
    const double speed = std::sqrt(u * u + v * v + w * w);
    // Propeller (his linearised Wageningen K_T, K_Q; V_a = 0.944 U), n > 0.
    const double d_p = 0.14, ja_max = 0.6632, va = 0.944 * speed;
    const double x_prop = kRho * std::pow(d_p, 4) *
                          (0.4566 * n_rps_ * n_rps_ +
                           (0.1798 - 0.4566) / ja_max * (va / d_p) * n_rps_);
    const double k_prop = kRho * std::pow(d_p, 5) *
                          (0.0700 * n_rps_ * n_rps_ +
                           (0.0312 - 0.0700) / ja_max * (va / d_p) * n_rps_);
    Matrix6d c = M2c(m_rb_, nu);
    Matrix6d c_a = M2c(m_a_, nu);
    for (const auto& [i, j] : {std::pair{4, 0}, {0, 4}, {4, 2}, {2, 4}, {5, 0}, {0, 5}, {5, 1},
                               {1, 5}}) {
      c_a(i, j) = 0.0;
    }
    c += c_a;
    Vector6d d = d_;
    d(0) *= std::exp(-3.0 * speed);
    d(1) *= std::exp(-3.0 * speed);
    // forceLiftDrag (Beard and McLain), e = 0.7, span = diam.
    const double alpha = std::atan2(w, u);
    const double ar = kDiam * kDiam / s_;
    const double cl = kPi * ar / (1.0 + std::sqrt(1.0 + (ar / 2.0) * (ar / 2.0))) * alpha;
    const double cd = cd0_ + cl * cl / (kPi * 0.7 * ar);
    const double f_drag = 0.5 * kRho * speed * speed * s_ * cd;
    const double f_lift = 0.5 * kRho * speed * speed * s_ * cl;
    Vector6d tau_ld = Vector6d::Zero();
    tau_ld(0) = -std::cos(alpha) * f_drag + std::sin(alpha) * f_lift;
    tau_ld(2) = -std::sin(alpha) * f_drag - std::cos(alpha) * f_lift;
    // crossFlowDrag: 21 strips of L/20, sway and yaw only.
    Vector6d tau_cf = Vector6d::Zero();
    const double dx = kL / 20.0;
    for (int i = 0; i <= 20; ++i) {
      const double x_l = -kL / 2.0 + i * dx;
      const double u_cf = std::abs(v + x_l * nu(5)) * (v + x_l * nu(5));
      tau_cf(1) -= 0.5 * kRho * kDiam * cd_2d_ * u_cf * dx;
      tau_cf(5) -= 0.5 * kRho * kDiam * cd_2d_ * x_l * u_cf * dx;
    }
    // gvect with W = B, r_bg = (0, 0, z_g), r_bb = 0.
    Vector6d g = Vector6d::Zero();
    g(3) = kZg * weight_ * std::cos(theta) * std::sin(phi);
    g(4) = kZg * weight_ * std::sin(theta);
    // Rudder and stern planes: A = 2 S_fin, speeds in the horizontal / vertical plane.
    const double area = 2.0 * 0.00665, x_fin = -kL / 2.0;
    const double q_h = 0.5 * kRho * (u * u + v * v) * area;
    const double q_v = 0.5 * kRho * (u * u + w * w) * area;
    const double y_r = -q_h * 0.5 * delta_r_;
    const double z_s = -q_v * 0.7 * delta_s_;
    Vector6d tau;
    tau << 0.9 * x_prop - q_h * 0.5 * delta_r_ * delta_r_ - q_v * 0.7 * delta_s_ * delta_s_, y_r,
        z_s, k_prop / 10.0, -x_fin * z_s, x_fin * y_r;
    const Vector6d nu_dot =
        m_inv_ * (tau + tau_ld + tau_cf - c * nu - d.cwiseProduct(nu) - g);
    Vector12d dx_dt;
    dx_dt.segment<3>(0) = Rzyx(phi, theta, psi) * nu.head<3>();
    dx_dt.segment<3>(3) = Tzyx(phi, theta) * nu.tail<3>();
    dx_dt.tail<6>() = nu_dot;
    return dx_dt;
  }

  void Run(double duration_s, double h_s) {
    for (int k = 0; k < static_cast<int>(duration_s / h_s + 0.5); ++k) {
      const Vector12d k1 = Derivative(x_);
      const Vector12d k2 = Derivative(x_ + 0.5 * h_s * k1);
      const Vector12d k3 = Derivative(x_ + 0.5 * h_s * k2);
      const Vector12d k4 = Derivative(x_ + h_s * k3);
      x_ += h_s / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
    }
  }

  const Vector12d& state() const { return x_; }
  // psi' (rad/s) and the speed over ground in the horizontal plane (m/s).
  double heading_rate_radps() const { return (Tzyx(x_(3), x_(4)) * x_.tail<3>())(2); }
  double horizontal_speed_mps() const {
    return (Rzyx(x_(3), x_(4), x_(5)) * x_.segment<3>(6)).head<2>().norm();
  }

 private:
  static constexpr double kRho = 1026.0, kL = 1.6, kDiam = 0.19, kZg = 0.02;

  static Eigen::Matrix3d S(const Eigen::Vector3d& a) {
    Eigen::Matrix3d m;
    m << 0.0, -a(2), a(1), a(2), 0.0, -a(0), -a(1), a(0), 0.0;
    return m;
  }
  static Matrix6d M2c(const Matrix6d& m, const Vector6d& nu) {
    const Eigen::Vector3d a =
        m.block<3, 3>(0, 0) * nu.head<3>() + m.block<3, 3>(0, 3) * nu.tail<3>();
    const Eigen::Vector3d b =
        m.block<3, 3>(3, 0) * nu.head<3>() + m.block<3, 3>(3, 3) * nu.tail<3>();
    Matrix6d c = Matrix6d::Zero();
    c.block<3, 3>(0, 3) = -S(a);
    c.block<3, 3>(3, 0) = -S(a);
    c.block<3, 3>(3, 3) = -S(b);
    return c;
  }
  static Eigen::Matrix3d Rzyx(double phi, double theta, double psi) {
    const double cphi = std::cos(phi), sphi = std::sin(phi), cth = std::cos(theta),
                 sth = std::sin(theta), cpsi = std::cos(psi), spsi = std::sin(psi);
    Eigen::Matrix3d r;
    r << cpsi * cth, -spsi * cphi + cpsi * sth * sphi, spsi * sphi + cpsi * cphi * sth,
        spsi * cth, cpsi * cphi + sphi * sth * spsi, -cpsi * sphi + sth * spsi * cphi, -sth,
        cth * sphi, cth * cphi;
    return r;
  }
  static Eigen::Matrix3d Tzyx(double phi, double theta) {
    const double cphi = std::cos(phi), sphi = std::sin(phi), cth = std::cos(theta),
                 tth = std::tan(theta);
    Eigen::Matrix3d t;
    t << 1.0, sphi * tth, cphi * tth, 0.0, cphi, -sphi, 0.0, sphi / cth, cphi / cth;
    return t;
  }

  double delta_r_, delta_s_, n_rps_;
  Matrix6d m_rb_, m_a_, m_inv_;
  Vector6d d_;
  double weight_ = 0.0, s_ = 0.0, cd0_ = 0.0, cd_2d_ = 0.0;
  Vector12d x_ = Vector12d::Zero();
};

struct TurnFigures {
  double heading_rate_radps = 0.0;
  double diameter_m = 0.0;
};

TurnFigures ReferenceTurn(double rudder_rad) {
  FossenRemus100 ref(rudder_rad, 0.0, 1525.0);
  ref.Run(200.0, 0.01);
  return {ref.heading_rate_radps(), 2.0 * ref.horizontal_speed_mps() / ref.heading_rate_radps()};
}

// The plant's steady turn: psi' from the world-frame angular velocity, the diameter of
// the circle fitted to one turn after 150 s.
TurnFigures PlantTurn(double rudder_rad) {
  const EnvironmentModel env;
  VehiclePlant plant(Remus(), env, 1, AtDepth(50.0));
  const double dt = 0.01;
  for (int i = 0; i < 15000; ++i) plant.Step(Full(rudder_rad), dt);
  const double heading_rate = (plant.state().q_WB * plant.state().nu_B.tail<3>()).z();
  std::vector<Eigen::Vector2d> turn;
  for (int i = 0; i < static_cast<int>(2.0 * kPi / heading_rate / dt); ++i) {
    plant.Step(Full(rudder_rad), dt);
    turn.push_back(plant.state().p_WB_W_m.head<2>());
  }
  return {heading_rate, 2.0 * FitCircle(turn)(2)};
}

TEST(Remus100Test, TurningMatchesFossensRemus100AtFiveAndFifteenDegreesRudder) {
  for (const double rudder_deg : {5.0, 15.0}) {
    const TurnFigures ref = ReferenceTurn(rudder_deg * kPi / 180.0);
    const TurnFigures got = PlantTurn(rudder_deg * kPi / 180.0);
    std::printf("rudder %4.1f deg: yaw rate %.4f deg/s (Fossen %.4f), diameter %.2f m "
                "(Fossen %.2f)\n",
                rudder_deg, got.heading_rate_radps * 180.0 / kPi,
                ref.heading_rate_radps * 180.0 / kPi, got.diameter_m, ref.diameter_m);
    EXPECT_GT(ref.heading_rate_radps, 0.0);
    EXPECT_NEAR(got.heading_rate_radps, ref.heading_rate_radps, 0.05 * ref.heading_rate_radps)
        << "rudder " << rudder_deg << " deg";
    EXPECT_NEAR(got.diameter_m, ref.diameter_m, 0.05 * ref.diameter_m)
        << "rudder " << rudder_deg << " deg";
  }
}

double PitchRad(const Eigen::Quaterniond& q_WB) {
  return std::asin(-q_WB.toRotationMatrix()(2, 0));
}

TEST(Remus100Test, SternPlanePitchMatchesFossensRemus100) {
  // From rest at full propeller speed with a constant stern plane: the steady pitch angle
  // where the stern planes' moment meets the restoring moment W z_g sin(theta). A positive
  // stern plane pitches the nose down.
  for (const double stern_deg : {5.0, 10.0}) {
    FossenRemus100 ref(0.0, stern_deg * kPi / 180.0, 1525.0);
    ref.Run(60.0, 0.01);
    const double ref_theta = ref.state()(4);
    const EnvironmentModel env;
    VehiclePlant plant(Remus(), env, 1, AtDepth(200.0));
    ActuatorCommands c = Full(0.0);
    c.fin_angle_rad = {0.0, stern_deg * kPi / 180.0};
    for (int i = 0; i < 5000; ++i) plant.Step(c, 0.01);
    const double theta_50 = PitchRad(plant.state().q_WB);
    for (int i = 0; i < 1000; ++i) plant.Step(c, 0.01);
    const double theta = PitchRad(plant.state().q_WB);
    std::printf("stern %4.1f deg: pitch %.3f deg (Fossen %.3f)\n", stern_deg, theta * 180.0 / kPi,
                ref_theta * 180.0 / kPi);
    EXPECT_LT(ref_theta, 0.0);
    EXPECT_NEAR(theta, theta_50, 1e-3) << "steady";
    EXPECT_NEAR(theta, ref_theta, 0.05 * std::abs(ref_theta)) << "stern " << stern_deg << " deg";
  }
}

}  // namespace
}  // namespace bathyray
