# REMUS 100 in the sample bay for bathyray.Env (tests/python/test_env.py): navigation
# sensors and an echo-sounder, 30 s, no mission (the Env drives it).
name: REMUS 100 under bathyray.Env
vehicle_file: ../../../dynamics_client/vehicles/remus100.yaml
scene_file: ../../../terrains/sample_bay_scene.yaml
initial_pose_ned:
  position_m: {x: 30.0, y: 40.0, z: 2.0}
  orientation: {w: 1.0, x: 0.0, y: 0.0, z: 0.0}
duration_s: 30.0
step_s: 0.01
seed: 9
trajectory_rate_hz: 10.0
environment:
  current: {speed_mps: 0.1, direction_deg: 90}
sensors:
  - name: imu
    rate_hz: 50
    imu:
      accelerometer: {white_noise_stddev: 0.02}
      gyroscope: {white_noise_stddev: 0.001}
  - name: depth
    rate_hz: 10
    pressure_depth: {error: {white_noise_stddev: 0.02, resolution: 0.01}}
  - name: altimeter
    rate_hz: 2
    echo_sounder:
      mount_body: {orientation: {w: 0.7071067811865476, x: 0.0, y: -0.7071067811865476, z: 0.0}}
      cone_half_angle_rad: 0.05
      max_range_m: 100
      range_resolution_m: 0.05
      ray_count: 256
