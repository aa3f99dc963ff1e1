# Blueprint Subsea Oculus M750d multibeam imaging sonar, low-frequency (750 kHz) mode.
# source: Blueprint Subsea, Oculus M-series M750d specification sheet
name: oculus_m750d
rate_hz: 20            # sheet: update rate up to 40 Hz (range dependent); 20 Hz chosen
fls:
  mount_body:          # not on the sheet: at the bow, tilted 10 deg down
    position_m: {x: 0.8, y: 0, z: 0}
    orientation: {w: 0.9961946980917455, x: 0, y: -0.08715574274765817, z: 0}
  beam_count: 512                       # sheet: 512 beams
  horizontal_aperture_rad: 2.268928028  # sheet: 130 deg horizontal aperture at 750 kHz
  horizontal: {beamwidth_rad: 0.017453293}  # sheet: angular resolution 1 deg at 750 kHz
  vertical: {beamwidth_rad: 0.349065850}    # sheet: 20 deg vertical aperture at 750 kHz
  elevation_rays: 64                    # not on the sheet: Bathyray default
  max_range_m: 120                      # sheet: maximum range 120 m at 750 kHz
  range_resolution_m: 0.1               # sheet: range resolution 4 mm; 0.1 m bins here to keep frames light
  signal:
    frequency_hz: 750000                # sheet: 750 kHz (the 1.2 MHz mode is 70 x 12 deg, 40 m)
    source_level_db: 200                # not on the sheet: Bathyray imaging default
    noise_floor_db: 40                  # not on the sheet: Bathyray imaging default
    tvg: 40log                          # not on the sheet: Bathyray imaging default
    speckle: true
    quantisation_min_db: 40             # not on the sheet: display range default
    quantisation_max_db: 160
    quantisation_bits: 8                # sheet: 8-bit image data
