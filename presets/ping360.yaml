# Blue Robotics Ping360 mechanically scanned imaging sonar.
# source: Blue Robotics Ping360 Scanning Imaging Sonar, product page technical details
name: ping360
rate_hz: 40            # not a sheet value: pings per second depend on range; 40 Hz (about 10 s a turn) chosen
msis:
  mount_body:          # not on the sheet: head axis along body z (scans the horizontal plane)
    position_m: {x: 0, y: 0, z: -0.1}
    orientation: {w: 1, x: 0, y: 0, z: 0}
  step_angle_rad: 0.015707963   # sheet: mechanical resolution 0.9 deg (400 steps a turn)
  sector_width_rad: 0           # sheet: 360 deg continuous rotation
  horizontal: {beamwidth_rad: 0.034906585}   # sheet: horizontal beamwidth 2 deg
  vertical: {beamwidth_rad: 0.436332313}     # sheet: vertical beamwidth 25 deg
  elevation_rays: 64            # not on the sheet: Bathyray default
  max_range_m: 50               # sheet: maximum range 50 m (minimum 0.75 m is not modelled)
  range_resolution_m: 0.0417    # sheet: 0.08 % of range (1200 samples): 50 m / 1200
  signal:
    frequency_hz: 750000        # sheet: 750 kHz
    source_level_db: 200        # not on the sheet: Bathyray imaging default 200 dB re 1 uPa at 1 m
    noise_floor_db: 40          # not on the sheet: Bathyray imaging default
    tvg: 40log                  # not on the sheet: Bathyray imaging default
    speckle: true
    quantisation_min_db: 40     # not on the sheet: display range default 40 .. 160 dB
    quantisation_max_db: 160
    quantisation_bits: 8        # sheet: 8-bit intensity samples
