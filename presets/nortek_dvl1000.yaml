# Nortek DVL1000 Doppler velocity log (300 m depth rating).
# source: Nortek, DVL1000 data sheet
name: nortek_dvl1000
rate_hz: 8             # sheet: bottom-track ping rate up to 8 Hz
dvl:
  mount_body:          # not on the sheet: under the hull, instrument axis (S +z) down body +z
    position_m: {x: 0, y: 0, z: 0.2}
    orientation: {w: 1, x: 0, y: 0, z: 0}
  beam_angle_rad: 0.436332313       # sheet: four beams (Janus) at 25 deg
  beam_azimuth_offset_rad: 0.785398163  # not on the sheet: beams at 45 deg to the body axes chosen
  min_altitude_m: 0.1               # sheet: minimum altitude 0.1 m
  max_altitude_m: 75                # sheet: bottom-track range up to 75 m (1 MHz)
  beam_half_angle_rad: 0.026179939  # not on the sheet: 1.5 deg beam cone half-angle chosen
  water_track: false
  beam_velocity:
    white_noise_stddev: 0.0017            # sheet: long-term accuracy 0.1 % +- 0.1 cm/s; per-beam noise 0.17 cm/s chosen from it
  beam_range:
    white_noise_stddev: 0.02              # not on the sheet: 2 cm Bathyray choice
# The sheet's frequency (1 MHz) has no field in the DVL spec.
