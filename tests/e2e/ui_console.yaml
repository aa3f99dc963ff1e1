# The browser console's end-to-end scenario (tests/e2e/ui_console.sh, README "Browser
# console"): REMUS 100 flies a lawnmower survey over the sample bay at 8 m altitude with its
# navigation sensors, a side-scan (waterfall) and a down-looking camera with lamps, inside
# an allowed area with a forbidden box beside the survey; the AHRS sticks from 20 to 30 s.
# Field names are those of proto/bathyray/v1/scenario.proto.
name: REMUS 100 survey under the browser console
vehicle_file: ../../dynamics_client/vehicles/remus100.yaml
scene_file: ../../terrains/sample_bay_scene.yaml
initial_pose_ned:
  position_m: {x: 30.0, y: 40.0, z: 2.0}
  orientation: {w: 1.0, x: 0.0, y: 0.0, z: 0.0}   # heading north
duration_s: 240.0
step_s: 0.01
seed: 5
trajectory_rate_hz: 5.0
pacing: {mode: REAL_TIME}
environment:
  current: {speed_mps: 0.1, direction_deg: 90}
mission:
  survey:
    rectangle: {origin_north_m: 40, origin_east_m: 40, heading_deg: 0, length_m: 100, width_m: 80}
    line_spacing_m: 40
    altitude_m: 8
    speed_mps: 1.5
  autopilot: {depth_bandwidth_radps: 0.3}
areas:
  - name: survey box
    vertices: [{north_m: 0, east_m: 0}, {north_m: 180, east_m: 0}, {north_m: 180, east_m: 160}, {north_m: 0, east_m: 160}]
  - name: wreck exclusion
    forbidden: true
    vertices: [{north_m: 60, east_m: 130}, {north_m: 100, east_m: 130}, {north_m: 100, east_m: 150}, {north_m: 60, east_m: 150}]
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
    rate_hz: 20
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
    rate_hz: 4
    side_scan:
      port: {position_body_m: {x: 0.0, y: -0.1, z: 0.05}, depression_angle_rad: 0.26}
      starboard: {position_body_m: {x: 0.0, y: 0.1, z: 0.05}, depression_angle_rad: 0.26}
      max_range_m: 50.0
      samples_per_channel: 512
      along_track: {shape: gaussian, beamwidth_rad: 0.0175}
      across_track: {shape: gaussian, beamwidth_rad: 0.87}
      rays_per_sample: 2
      signal:
        frequency_hz: 900000
        source_level_db: 210
        tvg: 40log
        noise_floor_db: 50
        speckle: true
        quantisation_min_db: 100
        quantisation_max_db: 190
        quantisation_bits: 8
  - name: camera
    rate_hz: 1
    camera:
      mount_body:
        position_m: {x: 0.5, y: 0.0, z: 0.1}
        orientation: {w: 0.70710678118654752, x: 0.0, y: 0.0, z: 0.70710678118654752}
      width_px: 320
      height_px: 240
      horizontal_fov_deg: 70
      near_m: 0.2
      far_m: 30
      water_type: 1C
      surface_irradiance: 0.1
      lamps:
        - {position_body_m: {x: 0.6, y: -0.3, z: 0.1}, direction_body: {x: 0, y: 0, z: 1}, cone_half_angle_rad: 0.7, intensity: 40}
        - {position_body_m: {x: 0.6, y: 0.3, z: 0.1}, direction_body: {x: 0, y: 0, z: 1}, cone_half_angle_rad: 0.7, intensity: 40}
      noise: {gaussian_stddev_dn: 2.0, vignetting: true}
      encoding: IMAGE_ENCODING_JPEG
faults:
  - {start_s: 20, end_s: 30, sensor_fault: {sensor: ahrs, kind: SENSOR_FAULT_STUCK}}
