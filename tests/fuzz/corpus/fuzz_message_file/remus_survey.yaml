# REMUS 100 flies a lawnmower survey over the sample bay at 10 m altitude, with its
# navigation sensors (DVL, IMU, AHRS, depth) sampled by the client and a side-scan
# rendered by the server, in a 0.2 m/s Gauss-Markov current; two scheduled
# emergencies: the compass sticks for 20 s, and the render server is lost for 10 s
# (the DVL falls back to water track, side-scan pings fail and are recorded).
# Field names are those of proto/bathyray/v1/scenario.proto.
name: REMUS 100 lawnmower survey over the sample bay
vehicle_file: ../vehicles/remus100.yaml
scene_file: ../../terrains/sample_bay_scene.yaml
initial_pose_ned:
  position_m: {x: 30.0, y: 40.0, z: 2.0}
  orientation: {w: 1.0, x: 0.0, y: 0.0, z: 0.0}   # heading north
duration_s: 300.0
step_s: 0.01
seed: 3
trajectory_rate_hz: 5.0
environment:
  current: {speed_mps: 0.2, direction_deg: 90, speed_mu_per_s: 0.01, speed_sigma_mps_per_sqrt_s: 0.005}
mission:
  survey:
    rectangle: {origin_north_m: 40, origin_east_m: 40, heading_deg: 0, length_m: 120, width_m: 120}
    line_spacing_m: 40
    altitude_m: 10
    speed_mps: 1.5
  # Terrain following over the bay's 6 m mounds needs a faster depth loop than the
  # fin-steered default (0.05 rad/s): 0.3 keeps the altitude within 2.5 m of 10 m.
  autopilot: {depth_bandwidth_radps: 0.3}
sensors:
  - name: dvl
    rate_hz: 5
    dvl:
      beam_angle_rad: 0.5236        # 30 deg Janus beams
      beam_half_angle_rad: 0.02
      max_altitude_m: 80
      water_track: true
      beam_velocity: {white_noise_stddev: 0.003}
  - name: imu
    rate_hz: 50
    imu:
      accelerometer: {white_noise_stddev: 0.02, bias_random_walk_stddev_per_sqrt_s: 0.0005}
      gyroscope: {white_noise_stddev: 0.001, bias: 0.0002}
  - name: ahrs
    rate_hz: 20
    ahrs:
      roll_pitch: {white_noise_stddev: 0.002}
      yaw: {white_noise_stddev: 0.005}
  - name: depth
    rate_hz: 10
    pressure_depth: {error: {white_noise_stddev: 0.02, resolution: 0.01}}
  - name: sidescan
    rate_hz: 5
    side_scan:
      port: {position_body_m: {x: 0.0, y: -0.1, z: 0.05}, depression_angle_rad: 0.26}
      starboard: {position_body_m: {x: 0.0, y: 0.1, z: 0.05}, depression_angle_rad: 0.26}
      max_range_m: 50.0
      samples_per_channel: 1024
      along_track: {shape: gaussian, beamwidth_rad: 0.0175}
      across_track: {shape: gaussian, beamwidth_rad: 0.87}
      rays_per_sample: 4
      signal:
        frequency_hz: 900000
        source_level_db: 210
        tvg: 40log
        noise_floor_db: 50
        speckle: true
        quantisation_min_db: 100
        quantisation_max_db: 190
        quantisation_bits: 8
faults:
  - {start_s: 60, end_s: 80, sensor_fault: {sensor: ahrs, kind: SENSOR_FAULT_STUCK}}
  - {start_s: 120, end_s: 130, render_server_loss: {}}
