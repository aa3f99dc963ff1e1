# REMUS 100 flies a lawnmower survey at 10 m altitude over terrains/sample_bay_utm.tif,
# the sample bay placed in UTM zone 31N off Marseille (a fictional placement: the relief
# is the generated sample bay's). Start pose and survey corner are given in lat/lon
# (docs/geodesy.md); trajectory.csv ends with lat_deg,lon_deg, and
#   dynamics_client products --run OUT
# writes the side-scan mosaic and the multibeam bathymetry as GeoTIFFs in EPSG:32631.
# Field names are those of proto/bathyray/v1/scenario.proto and mission.proto.
name: REMUS 100 survey of the UTM sample bay in lat/lon
vehicle_file: ../vehicles/remus100.yaml
scene_file: ../../terrains/sample_bay_utm.tif
initial_pose_geo: {lat_deg: 43.2399342, lon_deg: 5.2999843, depth_m: 2.0, yaw_deg: 0}
duration_s: 300.0
step_s: 0.01
seed: 5
trajectory_rate_hz: 5.0
mission:
  survey:
    # The corner at UTM 686740 E, 4790038 N; 120 m x 120 m, lines 40 m apart.
    rectangle: {origin_geo: {lat_deg: 43.2400242, lon_deg: 5.2999877}, heading_deg: 0, length_m: 120, width_m: 120}
    line_spacing_m: 40
    altitude_m: 10
    speed_mps: 1.5
  autopilot: {depth_bandwidth_radps: 0.3}
sensors:
  - name: dvl
    rate_hz: 5
    dvl:
      beam_angle_rad: 0.5236
      beam_half_angle_rad: 0.02
      max_altitude_m: 80
      water_track: true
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
      signal: {frequency_hz: 900000, source_level_db: 210, tvg: 40log, noise_floor_db: 50, speckle: true,
               quantisation_min_db: 100, quantisation_max_db: 190, quantisation_bits: 8}
  - name: multibeam
    rate_hz: 2
    multibeam:
      mount_body: {position_m: {z: 0.1}, orientation: {w: 0.70710678, y: -0.70710678}}
      beam_count: 128
      swath_angle_rad: 2.0
      spacing: equidistant
      along_track: {beamwidth_rad: 0.02}
      across_track: {beamwidth_rad: 0.02}
      rays_per_beam: 4
      max_range_m: 80
      range_resolution_m: 0.05
      signal: {frequency_hz: 400000, source_level_db: 210, tvg: 40log, noise_floor_db: 50,
               quantisation_min_db: 80, quantisation_max_db: 200, quantisation_bits: 8}
