# Norbit WBMS wideband multibeam sonar, 400 kHz.
# source: NORBIT Subsea, WBMS multibeam sonar data sheet
name: norbit_wbms
rate_hz: 20            # sheet: ping rate up to 60 Hz; 20 Hz chosen
multibeam:
  mount_body:          # not on the sheet: under the hull, looking down
    position_m: {x: 0, y: 0, z: 0.2}
    orientation: {w: 0.7071067811865476, x: 0, y: -0.7071067811865476, z: 0}
  beam_count: 512                 # sheet: 512 beams, equiangular or equidistant
  swath_angle_rad: 2.617993878      # sheet: swath 7 to 210 deg; 150 deg chosen
  spacing: equiangular              # sheet: equiangular or equidistant; equiangular chosen
  along_track: {beamwidth_rad: 0.033161256}    # sheet: along-track (TX) beamwidth 1.9 deg at 400 kHz
  across_track: {beamwidth_rad: 0.015707963}   # sheet: across-track (RX) beamwidth 0.9 deg at 400 kHz
  rays_per_beam: 16                 # not on the sheet: Bathyray default
  max_range_m: 160                   # sheet: range 0.2 m to 275 m (fewer at 400 kHz); 160 m chosen
  range_resolution_m: 0.05           # sheet: range resolution under 1 cm; 5 cm bins here
  signal:
    frequency_hz: 400000            # sheet: 400 kHz centre (200 to 700 kHz band)
    source_level_db: 210            # not on the sheet: Bathyray multibeam default 210 dB re 1 uPa at 1 m
    pulse_length_s: 0.00002          # sheet: pulse length 20 us to 1 ms; 20 us chosen
    noise_floor_db: 50              # not on the sheet: Bathyray multibeam default
    tvg: "off"                      # not on the sheet: Bathyray multibeam default
    quantisation_min_db: 40         # not on the sheet: Bathyray multibeam default
    quantisation_max_db: 200
