# R2Sonic Sonic 2024 wideband multibeam echo sounder, 400 kHz.
# source: R2Sonic, Sonic 2024 Broadband Multibeam Echosounder specification sheet
name: r2sonic_2024
rate_hz: 20            # sheet: ping rate up to 60 Hz; 20 Hz chosen
multibeam:
  mount_body:          # not on the sheet: under the hull, looking down
    position_m: {x: 0, y: 0, z: 0.2}
    orientation: {w: 0.7071067811865476, x: 0, y: -0.7071067811865476, z: 0}
  beam_count: 256                 # sheet: 256 beams, equiangular or equidistant
  swath_angle_rad: 2.792526803      # sheet: swath 10 to 160 deg user selectable; 160 deg chosen
  spacing: equiangular              # sheet: equiangular or equidistant; equiangular chosen
  along_track: {beamwidth_rad: 0.017453293}    # sheet: along-track beamwidth 1 deg at 400 kHz
  across_track: {beamwidth_rad: 0.008726646}   # sheet: across-track beamwidth 0.5 deg at 400 kHz
  rays_per_beam: 16                 # not on the sheet: Bathyray default
  max_range_m: 300                   # sheet: maximum slant range 500 m (typically under 400 m); 300 m chosen at 400 kHz
  range_resolution_m: 0.05           # sheet: depth resolution 1.25 cm; 5 cm bins here
  signal:
    frequency_hz: 400000            # sheet: frequency 200 to 400 kHz (700 kHz option); 400 kHz chosen
    source_level_db: 210            # not on the sheet: Bathyray multibeam default 210 dB re 1 uPa at 1 m
    pulse_length_s: 0.000015          # sheet: pulse length 15 us to 1115 us; 15 us chosen
    noise_floor_db: 50              # not on the sheet: Bathyray multibeam default
    tvg: "off"                      # not on the sheet: Bathyray multibeam default
    quantisation_min_db: 40         # not on the sheet: Bathyray multibeam default
    quantisation_max_db: 200
