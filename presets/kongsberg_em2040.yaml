# Kongsberg EM 2040 multibeam echo sounder (0.7 x 0.7 deg system, 300 kHz).
# source: Kongsberg Maritime, EM 2040 multibeam echo sounder product specification
name: kongsberg_em2040
rate_hz: 10            # sheet: ping rate up to 50 Hz; 10 Hz chosen
multibeam:
  mount_body:          # not on the sheet: under the hull, looking down
    position_m: {x: 0, y: 0, z: 0.2}
    orientation: {w: 0.7071067811865476, x: 0, y: -0.7071067811865476, z: 0}
  beam_count: 400                 # sheet: up to 400 soundings per swath (single swath)
  swath_angle_rad: 2.443460953      # sheet: swath coverage up to 140 deg (single head)
  spacing: equiangular              # sheet: equiangular or equidistant; equiangular chosen
  along_track: {beamwidth_rad: 0.012217305}    # sheet: TX beamwidth 0.7 deg at 300 kHz
  across_track: {beamwidth_rad: 0.012217305}   # sheet: RX beamwidth 0.7 deg at 300 kHz
  rays_per_beam: 16                 # not on the sheet: Bathyray default
  max_range_m: 200                   # sheet: depth range 0.5 m to 600 m at 200 kHz; 200 m slant range at 300 kHz chosen
  range_resolution_m: 0.05           # sheet: range resolution 1.1 cm at 400 kHz (25 us pulse); 5 cm bins here
  signal:
    frequency_hz: 300000            # sheet: frequency 200 to 400 kHz, 300 kHz chosen
    source_level_db: 210            # not on the sheet: Bathyray multibeam default 210 dB re 1 uPa at 1 m
    pulse_length_s: 0.000025          # sheet: shortest CW pulse 25 us
    noise_floor_db: 50              # not on the sheet: Bathyray multibeam default
    tvg: "off"                      # not on the sheet: Bathyray multibeam default
    quantisation_min_db: 40         # not on the sheet: Bathyray multibeam default
    quantisation_max_db: 200
