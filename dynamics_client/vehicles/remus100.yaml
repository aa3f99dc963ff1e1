# REMUS 100, the 1.6 m torpedo-shaped AUV of Hydroid/WHOI, as Fossen models it in the
# Handbook of Marine Craft Hydrodynamics and Motion Control (2nd ed., Wiley 2021,
# §8.4.2) and in his open-source Python Vehicle Simulator (remus100.py, gnc.py).
# Every value below is his unless said otherwise; the code (dynamics_client/dynamics/
# hull.h, actuators/bilinear_thruster.h, actuators/fin.h) computes the rest from them.
#
# Hull (remus100.py): L = 1.6 m, diam = 0.19 m. Mass, inertia and added mass come from
# a neutrally buoyant prolate spheroid with semi-axes a = L/2, b = diam/2 in water of
# rho = 1026 kg/m^3 (Fossen's spheroid formulas and Lamb's k-factors): m = 4/3 pi rho a
# b^2 = 31.03 kg (remus100.py's docstring says 31.9 kg; its code computes 31.03),
# W = B = m g with g = 9.81. r44 = 0.3: roll added inertia A44 = 0.3 Ix.
# CG 0.02 m below the CO (r_bg = [0, 0, 0.02]), CB at the CO.
# Axial drag Cd = 0.42 on the frontal area pi b^2 (Allen, Vorus and Prestero 2000),
# hull lift/drag on S = 0.7 L diam with Oswald efficiency e = 0.7 (gnc.py
# forceLiftDrag), cross-flow drag by strip theory (gnc.py crossFlowDrag).
# Low-speed linear damping from T_surge = T_sway = T_heave = 20 s, T_yaw = 1 s,
# zeta_roll = 0.3, zeta_pitch = 0.8, the surge and sway terms times exp(-3 U_r), the yaw
# term constant (remus100.py since 2024; its 2022 file had T_yaw = 5 s decaying with
# speed, which with the fins below made the turns twice as wide, see docs/vehicles.md).
# Fossen zeroes the Munk moments of C_A (drop_munk_moments).
name: REMUS100
center_of_gravity_body_m: {x: 0, y: 0, z: 0.02}
center_of_buoyancy_body_m: {x: 0, y: 0, z: 0}
hull:
  length_m: 1.6
  diameter_m: 0.19
  spheroid_mass_properties: true
  spheroid_density_kgpm3: 1026
  gravity_mps2: 9.81
  roll_added_inertia_ratio: 0.3
  axial_drag_coefficient: 0.42
  lift_area_ratio: 0.7
  oswald_efficiency: 0.7
  cross_flow_drag: true
  drop_munk_moments: true
  damping:
    surge_time_constant_s: 20
    sway_time_constant_s: 20
    heave_time_constant_s: 20
    yaw_time_constant_s: 1
    roll_damping_ratio: 0.3
    pitch_damping_ratio: 0.8
    speed_decay_s_per_m: 3
    constant_yaw_damping: true
# Propeller (remus100.py after Allen et al. 2000): diameter D = 0.14 m (5.5 in), three
# blades, blade-area ratio 0.718; Wageningen K_T(J_a) and K_Q(J_a) linearised between
# J_a = 0 (K_T 0.4566, K_Q 0.0700) and J_a,max = 0.6632 (K_T 0.1798, K_Q 0.0312), advance
# speed V_a = 0.944 U (wake fraction 0.056), thrust deduction t = 0.1. In rpm and the
# bilinear form T = C_T |n| n - C_Tv |n| v_a (NEPTUNE eq. 3):
#   C_T  = (1 - t) rho D^4 K_T0 / 60^2                           = 4.4992012464e-5 N/rpm^2
#   C_Tv = -(1 - t) rho D^4 (K_Tmax - K_T0) / J_amax 0.944 / (D 60) = 0.016638581158 N/(rpm m/s)
#   C_Q  = rho D^5 K_Q0 / 60^2                                   = 1.07295888e-6 N m/rpm^2
#   C_Qv = -rho D^5 (K_Qmax - K_Q0) / J_amax 0.944 / (D 60)         = 3.6280014792e-4 N m/(rpm m/s)
# In reverse Fossen keeps only the K_T0 / K_Q0 terms (speed coefficients 0 backward).
# The roll moment K_prop acts about +x (whole, as in his 2022 file; his 2025 file divides
# it by 10, which heels the turning vehicle ~2 deg instead of ~11 but changes the turn
# rate by < 1 %). n_max = 1525 rpm (2.5 m/s), T_n = 1 s.
# The propeller sits on the centre line at the tail, x = -L/2 (no moment from its
# thrust, as in Fossen's tau).
thrusters:
  - name: propeller
    position_body_m: {x: -0.8, y: 0, z: 0}
    direction_body: {x: 1, y: 0, z: 0}
    thrust_coeff_forward_n_per_rpm2: 4.4992012464e-5
    thrust_coeff_backward_n_per_rpm2: 4.4992012464e-5
    torque_coeff_forward_nm_per_rpm2: 1.07295888e-6
    torque_coeff_backward_nm_per_rpm2: 1.07295888e-6
    torque_axis_body: {x: 1, y: 0, z: 0}
    max_rpm: 1525
    speed_time_constant_s: 1.0
    bilinear:
      speed_coeff_forward_n_per_rpm_mps: 0.016638581158
      speed_coeff_backward_n_per_rpm_mps: 0
      torque_speed_coeff_forward_nm_per_rpm_mps: 3.6280014792e-4
      torque_speed_coeff_backward_nm_per_rpm_mps: 0
# Fins (remus100.py, 2025 file): four tail fins of S_fin = 0.00665 m^2 each, the rudder
# a pair (upper and lower) A_r = 2 S_fin, CL_delta_r = 0.5, the stern planes a pair (port
# and starboard) A_s = 2 S_fin, CL_delta_s = 0.7, all at x = -a = -0.8 m. His lift is
# -1/2 rho U^2 A C_L' delta with the fin angle alone (ignore_flow_incidence) and U the
# body's water speed in the fin's plane (here the water speed at the fin, with the turn's
# omega x r: 1 % on the turn rate). Bathyray keeps his 2022 file's delta_max = 30 deg
# = 0.5235987756 rad and T_delta = 1 s (his 2025 file: 15 deg, 0.1 s); no rate limit, no
# stall (stall_angle_rad 0; the angle limit bounds the lift).
# Signs: Y_r = -q A CL delta_r and Z_s = -q A CL delta_s at x = -0.8 m, moments r x F: a
# positive rudder pushes the tail to port and turns the vehicle to starboard (N > 0); a
# positive stern plane pushes the tail up and pitches the nose down (M = -x Z < 0), as
# his 2025 file's M = -x_s Z_s (his 2022 file's M = x_s Z_s had the moment's sign
# reversed against its own force).
fins:
  - name: rudder
    position_body_m: {x: -0.8, y: 0, z: 0}
    lift_direction_body: {x: 0, y: -1, z: 0}
    area_m2: 0.0133
    lift_slope_per_rad: 0.5
    max_angle_rad: 0.5235987756
    time_constant_s: 1.0
    ignore_flow_incidence: true
  - name: stern
    position_body_m: {x: -0.8, y: 0, z: 0}
    lift_direction_body: {x: 0, y: 0, z: -1}
    area_m2: 0.0133
    lift_slope_per_rad: 0.7
    max_angle_rad: 0.5235987756
    time_constant_s: 1.0
    ignore_flow_incidence: true
