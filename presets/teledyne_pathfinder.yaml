# Teledyne RD Instruments Pathfinder Doppler velocity log, 600 kHz.
# source: Teledyne RD Instruments, Pathfinder DVL data sheet
name: teledyne_pathfinder
rate_hz: 5             # sheet: ping rate up to 10 Hz; 5 Hz chosen
dvl:
  mount_body:          # not on the sheet: under the hull, instrument axis (S +z) down body +z
    position_m: {x: 0, y: 0, z: 0.2}
    orientation: {w: 1, x: 0, y: 0, z: 0}
  beam_angle_rad: 0.523598776       # sheet: four beams, 30 deg beam angle (Janus)
  beam_azimuth_offset_rad: 0.785398163  # not on the sheet: beams at 45 deg to the body axes chosen
  min_altitude_m: 0.3               # sheet: minimum altitude 0.3 m
  max_altitude_m: 89                # sheet: maximum altitude 89 m
  beam_half_angle_rad: 0.017453293  # not on the sheet: 1 deg beam cone half-angle chosen
  water_track: true                 # sheet: water-profiling capable
  beam_velocity:
    white_noise_stddev: 0.004             # sheet: long-term accuracy +-0.4 % +- 0.2 cm/s; 0.4 cm/s per-beam noise chosen from it
  beam_range:
    white_noise_stddev: 0.02              # not on the sheet: 2 cm Bathyray choice
# The sheet's frequency (600 kHz) has no field in the DVL spec.
