# EdgeTech 4125 side-scan sonar, 400 kHz channel.
# source: EdgeTech, 4125 Side Scan Sonar System data sheet (400/900 kHz)
name: edgetech_4125_400
rate_hz: 10             # sheet: ping rate set by range (about 5 Hz at 150 m); 10 Hz chosen for 75 m
side_scan:
  port:                    # not on the sheet: towfish transducers 0.1 m either side of the body origin
    position_body_m: {x: 0, y: -0.1, z: 0}
    depression_angle_rad: 0.261799388   # not on the sheet: 15 deg depression (Bathyray side-scan default)
  starboard:
    position_body_m: {x: 0, y: 0.1, z: 0}
    depression_angle_rad: 0.261799388
  max_range_m: 150              # sheet: 400 kHz range 150 m per side
  samples_per_channel: 7500     # sheet: across-track resolution 2 cm at 400 kHz: 150 m / 2 cm
  along_track: {beamwidth_rad: 0.008028515}    # sheet: horizontal beamwidth 0.46 deg at 400 kHz
  across_track: {beamwidth_rad: 0.872664626}   # sheet: vertical beamwidth 50 deg
  rays_per_sample: 4               # not on the sheet: Bathyray default
  signal:
    frequency_hz: 400000          # sheet: 400 kHz (dual frequency 400 / 900 kHz)
    source_level_db: 210           # not on the sheet: Bathyray side-scan default 210 dB re 1 uPa at 1 m
    pulse_length_s: 0.0001         # sheet: pulse length not given as read; 0.1 ms Bathyray choice
    tvg: 40log                     # not on the sheet: Bathyray side-scan default
    noise_floor_db: 50             # not on the sheet: Bathyray side-scan default
    speckle: true
    quantisation_min_db: 80        # not on the sheet: Bathyray side-scan default 80 .. 200 dB
    quantisation_max_db: 200
    quantisation_bits: 16          # not on the sheet: 16-bit samples chosen
