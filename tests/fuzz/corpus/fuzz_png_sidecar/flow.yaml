{cell_size_m: 1e1, elevation_scale_m: +2.5, nodata_value: 65535}
