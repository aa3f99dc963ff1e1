# Teledyne BlueView M900-130 2D multibeam imaging sonar.
# source: Teledyne BlueView, M900 Series 2D Imaging Sonar data sheet (M900-130)
name: blueview_m900_130
rate_hz: 15            # sheet: update rate up to 25 Hz (range dependent); 15 Hz chosen
fls:
  mount_body:          # not on the sheet: at the bow, tilted 10 deg down
    position_m: {x: 0.8, y: 0, z: 0}
    orientation: {w: 0.9961946980917455, x: 0, y: -0.08715574274765817, z: 0}
  beam_count: 768                       # sheet: 768 beams
  horizontal_aperture_rad: 2.268928028  # sheet: field of view 130 deg
  horizontal: {beamwidth_rad: 0.017453293}  # sheet: beam width 1 deg x 20 deg (beam spacing 0.18 deg)
  vertical: {beamwidth_rad: 0.349065850}    # sheet: beam width 1 deg x 20 deg
  elevation_rays: 64                    # not on the sheet: Bathyray default
  max_range_m: 100                      # sheet: maximum range 100 m (optimum 2 to 60 m)
  range_resolution_m: 0.1               # sheet: range resolution 1.3 cm; 0.1 m bins here
  signal:
    frequency_hz: 900000                # sheet: 900 kHz
    source_level_db: 200                # not on the sheet: Bathyray imaging default
    noise_floor_db: 40                  # not on the sheet: Bathyray imaging default
    tvg: 40log                          # not on the sheet: Bathyray imaging default
    speckle: true
    quantisation_min_db: 40             # not on the sheet: display range default
    quantisation_max_db: 160
    quantisation_bits: 8                # not on the sheet: Bathyray default
