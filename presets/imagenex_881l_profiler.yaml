# Imagenex 881L profiling sonar head (profile point extraction mode).
# source: Imagenex Technology Corp., Model 881L Digital Multi-Frequency Profiling Sonar data sheet
name: imagenex_881l_profiler
rate_hz: 20            # not on the sheet: ping rate depends on range; 20 Hz chosen
profiler:
  mount_body:          # not on the sheet: head axis along body x, so the head sweeps the body's y-z plane (across-track profile)
    position_m: {x: 0.5, y: 0, z: 0.2}
    orientation: {w: 0.7071067811865476, x: 0, y: -0.7071067811865476, z: 0}
  step_angle_rad: 0.015707963   # sheet: step size 0.3, 0.6, 0.9, 1.2 or 2.4 deg; 0.9 deg chosen
  sector_start_rad: -1.570796327  # sheet: sector up to 360 deg; a 180 deg sector under the vehicle chosen
  sector_width_rad: 3.141592654
  horizontal: {beamwidth_rad: 0.024434610}   # sheet: conical pencil beam 1.4 deg at 675 kHz
  vertical: {beamwidth_rad: 0.024434610}     # sheet: the same conical beam
  elevation_rays: 16            # not on the sheet: Bathyray profiler default
  max_range_m: 50               # sheet: ranges 1 m to 100 m at 675 kHz shorter at higher frequency; 50 m chosen
  range_resolution_m: 0.05      # sheet: range resolution 0.2 % of range; 5 cm bins here
  signal:
    frequency_hz: 675000        # sheet: 675 kHz (selectable 285 kHz to 1 MHz)
    source_level_db: 200        # not on the sheet: Bathyray imaging default
    noise_floor_db: 40          # not on the sheet: Bathyray imaging default
    tvg: 40log                  # not on the sheet: Bathyray imaging default
    quantisation_min_db: 40     # not on the sheet: display range default
    quantisation_max_db: 160
    quantisation_bits: 8        # not on the sheet: Bathyray default 8-bit
