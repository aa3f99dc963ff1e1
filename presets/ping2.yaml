# Blue Robotics Ping2 single-beam echo sounder (altimeter).
# source: Blue Robotics Ping2 Sonar Altimeter and Echosounder, product page technical details
name: ping2
rate_hz: 10            # sheet: ping rate up to about 20 Hz at short range; 10 Hz chosen
echo_sounder:
  mount_body:          # not on the sheet: under the hull looking straight down
    position_m: {x: 0, y: 0, z: 0.15}
    orientation: {w: 0.7071067811865476, x: 0, y: -0.7071067811865476, z: 0}
  cone_half_angle_rad: 0.218166156   # sheet: beamwidth 25 deg (full), half 12.5 deg
  max_range_m: 100                   # sheet: range 0.5 m to 100 m (the minimum is not modelled)
  range_resolution_m: 0.05           # sheet: resolution 0.5 % of range; 5 cm bins here
  ray_count: 0                       # not on the sheet: Bathyray chooses from cone and resolution
  range_noise_stddev_m: 0.05         # sheet: 0.5 % of range at 10 m as one sigma (an interpretation)
  sound_speed_mps: 1500              # not on the sheet: Bathyray default 1500 m/s
# The sheet's frequency (115 kHz) has no field in the echo-sounder spec.
