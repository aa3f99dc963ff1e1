# Blueprint Subsea StarFish 452F side-scan sonar.
# source: Blueprint Subsea, StarFish 452F specification sheet
name: starfish_452f
rate_hz: 10             # not on the sheet: ping rate set by range; 10 Hz chosen
side_scan:
  port:                    # not on the sheet: towfish transducers 0.1 m either side of the body origin
    position_body_m: {x: 0, y: -0.1, z: 0}
    depression_angle_rad: 0.349065850   # not on the sheet: 20 deg depression chosen
  starboard:
    position_body_m: {x: 0, y: 0.1, z: 0}
    depression_angle_rad: 0.349065850
  max_range_m: 100              # sheet: maximum range 100 m per side
  samples_per_channel: 4000     # not on the sheet: 4000 samples per side chosen (2.5 cm)
  along_track: {beamwidth_rad: 0.029670597}    # sheet: horizontal beamwidth 1.7 deg
  across_track: {beamwidth_rad: 1.047197551}   # sheet: vertical beamwidth 60 deg
  rays_per_sample: 4               # not on the sheet: Bathyray default
  signal:
    frequency_hz: 450000          # sheet: 450 kHz CHIRP
    source_level_db: 210           # not on the sheet: Bathyray side-scan default 210 dB re 1 uPa at 1 m
    pulse_length_s: 0.0001         # not on the sheet: 0.1 ms Bathyray choice
    tvg: 40log                     # not on the sheet: Bathyray side-scan default
    noise_floor_db: 50             # not on the sheet: Bathyray side-scan default
    speckle: true
    quantisation_min_db: 80        # not on the sheet: Bathyray side-scan default 80 .. 200 dB
    quantisation_max_db: 200
    quantisation_bits: 16          # not on the sheet: 16-bit samples chosen
