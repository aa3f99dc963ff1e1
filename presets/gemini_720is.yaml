# Tritech Gemini 720is multibeam imaging sonar.
# source: Tritech International, Gemini 720is product data sheet
name: gemini_720is
rate_hz: 20            # sheet: update rate up to 30 Hz (range dependent); 20 Hz chosen
fls:
  mount_body:          # not on the sheet: at the bow, tilted 10 deg down
    position_m: {x: 0.8, y: 0, z: 0}
    orientation: {w: 0.9961946980917455, x: 0, y: -0.08715574274765817, z: 0}
  beam_count: 512                       # sheet: 512 beams (0.25 deg beam separation)
  horizontal_aperture_rad: 2.268928028  # sheet: horizontal aperture 130 deg
  horizontal: {beamwidth_rad: 0.017453293}  # sheet: angular resolution 1 deg
  vertical: {beamwidth_rad: 0.349065850}    # sheet: vertical aperture 20 deg
  elevation_rays: 64                    # not on the sheet: Bathyray default
  max_range_m: 120                      # sheet: range 0.2 m to 120 m
  range_resolution_m: 0.1               # sheet: range resolution 8 mm; 0.1 m bins here
  signal:
    frequency_hz: 720000                # sheet: 720 kHz
    source_level_db: 200                # not on the sheet: Bathyray imaging default
    noise_floor_db: 40                  # not on the sheet: Bathyray imaging default
    tvg: 40log                          # not on the sheet: Bathyray imaging default
    speckle: true
    quantisation_min_db: 40             # not on the sheet: display range default
    quantisation_max_db: 160
    quantisation_bits: 8                # not on the sheet: Bathyray default
