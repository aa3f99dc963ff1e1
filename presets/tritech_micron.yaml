# Tritech Micron mechanically scanned imaging sonar (CHIRP).
# source: Tritech International, Micron Sonar product data sheet
name: tritech_micron
rate_hz: 30            # not on the sheet: ping rate depends on range; 30 Hz chosen
msis:
  mount_body:          # not on the sheet: head axis along body z
    position_m: {x: 0, y: 0, z: -0.1}
    orientation: {w: 1, x: 0, y: 0, z: 0}
  step_angle_rad: 0.015707963   # sheet: mechanical resolution 0.45, 0.9, 1.8 or 3.6 deg; 0.9 deg chosen
  sector_width_rad: 0           # sheet: continuous 360 deg or sector; continuous chosen
  horizontal: {beamwidth_rad: 0.052359878}   # sheet: horizontal beamwidth 3 deg
  vertical: {beamwidth_rad: 0.610865238}     # sheet: vertical beamwidth 35 deg
  elevation_rays: 64            # not on the sheet: Bathyray default
  max_range_m: 75               # sheet: range 0.3 m to 75 m
  range_resolution_m: 0.05      # sheet: range resolution 7.5 mm; 5 cm bins here (Bathyray sampling choice)
  signal:
    frequency_hz: 700000        # sheet: CHIRP 650 to 750 kHz, centre 700 kHz
    source_level_db: 200        # not on the sheet: Bathyray imaging default
    noise_floor_db: 40          # not on the sheet: Bathyray imaging default
    tvg: 40log                  # not on the sheet: Bathyray imaging default
    speckle: true
    quantisation_min_db: 40     # not on the sheet: display range default
    quantisation_max_db: 160
    quantisation_bits: 8        # not on the sheet: Bathyray default 8-bit
