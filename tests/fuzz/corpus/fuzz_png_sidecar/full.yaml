# bay heightmap
cell_size_m: 0.5
elevation_scale_m: 0.001
elevation_offset_m: -40
north_of_row0_m: 500
east_of_col0_m: -20.5
nodata_value: 7
