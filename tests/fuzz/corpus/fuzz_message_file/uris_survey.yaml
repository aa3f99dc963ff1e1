# The demo run: URIS dives, surveys north over the sample bay, then turns, with its
# downward echo-sounder pinging at 5 Hz. Field names are those of
# proto/bathyray/v1/scenario.proto; file names are relative to this file.
name: URIS survey over the sample bay
vehicle_file: ../vehicles/uris.yaml
scene_file: ../../terrains/sample_bay_scene.yaml
initial_pose_ned:
  position_m: {x: 20.0, y: 100.0, z: 2.0}   # NED, metres: 20 m N, 100 m E, 2 m deep
  orientation: {w: 1.0, x: 0.0, y: 0.0, z: 0.0}   # level, heading north
duration_s: 60.0
step_s: 0.01
seed: 1
trajectory_rate_hz: 10.0
commands:
  - start_s: 0.0          # dive with the two heave thrusters
    thruster_rpm: {motor2: 700, motor3: 700}
  - start_s: 8.0          # hold depth roughly, surge ahead
    thruster_rpm: {motor0: 900, motor1: 900, motor2: 150, motor3: 150}
  - start_s: 40.0         # differential surge: a gentle turn
    thruster_rpm: {motor0: 900, motor1: 880}
# Survey sonars carried for this run, in addition to URIS's own echo-sounder.
sensors:
  - name: sidescan
    rate_hz: 5.0
    side_scan:
      port: {position_body_m: {x: 0.0, y: -0.2, z: 0.1}, depression_angle_rad: 0.26}
      starboard: {position_body_m: {x: 0.0, y: 0.2, z: 0.1}, depression_angle_rad: 0.26}
      max_range_m: 50.0
      samples_per_channel: 1024
      along_track: {shape: gaussian, beamwidth_rad: 0.0175}
      across_track: {shape: gaussian, beamwidth_rad: 0.87}
      rays_per_sample: 4
      signal:
        frequency_hz: 400000
        source_level_db: 210
        tvg: 40log
        noise_floor_db: 50
        speckle: true
        quantisation_min_db: 100
        quantisation_max_db: 190
        quantisation_bits: 8
  - name: multibeam
    rate_hz: 2.0
    multibeam:
      mount_body:
        position_m: {x: 0.0, y: 0.0, z: 0.175}
        orientation: {w: 0.70710678118654752, x: 0.0, y: -0.70710678118654752, z: 0.0}
      beam_count: 256
      swath_angle_rad: 2.0944
      spacing: equiangular
      along_track: {beamwidth_rad: 0.0175}
      across_track: {beamwidth_rad: 0.0175}
      rays_per_beam: 16
      max_range_m: 100.0
      range_resolution_m: 0.05
      signal: {frequency_hz: 300000, source_level_db: 210, noise_floor_db: 50}
