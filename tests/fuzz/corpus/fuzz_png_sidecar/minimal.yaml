cell_size_m: 2
elevation_scale_m: -0.01
