# REMUS 100 in the sample bay with navigation sensors only, no mission: under the
# control port (tests/e2e/control_port.sh) an external controller dives it to 5 m and
# flies it round three waypoints. Field names are those of proto/bathyray/v1/scenario.proto.
name: REMUS 100 under the control port
vehicle_file: ../../dynamics_client/vehicles/remus100.yaml
scene_file: ../../terrains/sample_bay_scene.yaml
initial_pose_ned:
  position_m: {x: 30.0, y: 40.0, z: 2.0}
  orientation: {w: 1.0, x: 0.0, y: 0.0, z: 0.0}   # heading north
duration_s: 180.0
step_s: 0.01
seed: 9
trajectory_rate_hz: 10.0
environment:
  current: {speed_mps: 0.1, direction_deg: 90}
sensors:
  - name: dvl
    rate_hz: 5
    dvl:
      beam_angle_rad: 0.5236
      beam_half_angle_rad: 0.02
      max_altitude_m: 80
      water_track: true
      beam_velocity: {white_noise_stddev: 0.003}
  - name: imu
    rate_hz: 50
    imu:
      accelerometer: {white_noise_stddev: 0.02}
      gyroscope: {white_noise_stddev: 0.001}
  - name: ahrs
    rate_hz: 20
    ahrs:
      roll_pitch: {white_noise_stddev: 0.002}
      yaw: {white_noise_stddev: 0.005}
  - name: depth
    rate_hz: 10
    pressure_depth: {error: {white_noise_stddev: 0.02, resolution: 0.01}}
