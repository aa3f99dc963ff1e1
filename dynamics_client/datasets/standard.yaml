# The standard dataset config (bench/dataset_bench.sh and the README's figures): a 160 m
# square world at 0.5 m cells (~205 k triangles) per sample with fractal relief,
# ripples, outcrops, a slope and four seabed materials; 4-10 catalogue objects near a
# 60 m survey line flown by REMUS 100 at 4-6 m altitude with a 2 x 1024-sample
# side-scan (10 pings/s), a 128-beam multibeam with water column (5 pings/s) and a
# down-looking 640 x 480 camera with two lamps (1 frame/s).
# Field names are those of DatasetConfig in proto/bathyray/v1/dataset.proto.
name: bathyray-standard
samples: 20
seed: 1
terrain:
  size_m: 160
  cell_size_m: 0.5
  depth_m: {min: 20, max: 35}
  fractal: {amplitude_m: {min: 0.5, max: 2.0}, base_wavelength_m: 80, hurst: 0.8, octaves: 6}
  ripples:
    probability: 0.6
    amplitude_m: {min: 0.05, max: 0.15}
    wavelength_m: {min: 1.5, max: 3.0}
    direction_deg: {min: 0, max: 360}
  outcrops: {count: {min: 0, max: 4}, radius_m: {min: 3, max: 8}, height_m: {min: 0.5, max: 2.5}}
  slope: {slope_deg: {min: 0, max: 3}, direction_deg: {min: 0, max: 360}}
  materials:
    patch_size_m: 30
    materials:
      - {material: sand, weight: 3}
      - {material: mud, weight: 2}
      - {material: gravel, weight: 1}
      - {material: rock, weight: 0.5}
objects:
  count: {min: 4, max: 10}
  burial_fraction: {min: 0, max: 0.5}
  min_spacing_m: 4
  on_track_fraction: 0.3
water:
  water_types: [IB, II, 1C, 3C]
  surface_irradiance: {min: 0.0, max: 0.5}
  lamp_intensity_scale: {min: 0.7, max: 1.3}
  temperature_c: {min: 5, max: 20}
  salinity_psu: {min: 33, max: 36}
survey:
  altitude_m: {min: 4, max: 6}
  heading_deg: {min: 0, max: 360}
  line_length_m: 60
  speed_mps: 1.5
  offset_m: {min: -10, max: 10}
  run_in_s: 5
output:
  side_scan_bits: 8
  side_scan_min_db: 100
  side_scan_max_db: 190
  min_label_pixels: 4
sensors:
  - name: sidescan
    rate_hz: 10
    side_scan:
      port: {position_body_m: {x: 0.0, y: -0.1, z: 0.05}, depression_angle_rad: 0.26}
      starboard: {position_body_m: {x: 0.0, y: 0.1, z: 0.05}, depression_angle_rad: 0.26}
      max_range_m: 40.0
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
        quantisation_bits: 16
  - name: multibeam
    rate_hz: 5
    multibeam:
      mount_body:
        position_m: {x: 0.0, y: 0.0, z: 0.1}
        orientation: {w: 0.70710678118654752, x: 0.0, y: -0.70710678118654752, z: 0.0}
      beam_count: 128
      swath_angle_rad: 2.0944
      spacing: equiangular
      along_track: {beamwidth_rad: 0.0175}
      across_track: {beamwidth_rad: 0.0175}
      rays_per_beam: 8
      max_range_m: 40.0
      range_resolution_m: 0.1
      water_column: true
      signal: {frequency_hz: 400000, source_level_db: 210, tvg: 40log, noise_floor_db: 50}
  - name: camera
    rate_hz: 1
    camera:
      mount_body:
        position_m: {x: 0.5, y: 0.0, z: 0.1}
        orientation: {w: 0.70710678118654752, x: 0.0, y: 0.0, z: 0.70710678118654752}
      width_px: 640
      height_px: 480
      horizontal_fov_deg: 70
      near_m: 0.2
      far_m: 30
      water_type: IB
      lamps:
        - {position_body_m: {x: 0.6, y: -0.3, z: 0.1}, direction_body: {x: 0, y: 0, z: 1}, cone_half_angle_rad: 0.7, intensity: 60}
        - {position_body_m: {x: 0.6, y: 0.3, z: 0.1}, direction_body: {x: 0, y: 0, z: 1}, cone_half_angle_rad: 0.7, intensity: 60}
      noise: {gaussian_stddev_dn: 2.0, vignetting: true}
      exposure: {mode: EXPOSURE_MODE_AUTO}
      lamp_shadows: true
      seabed_detail: true
      encoding: IMAGE_ENCODING_PNG
