image: two_bed_flat.pgm
resolution: 0.05
origin: [-3.25, -1.5, 0.0]
negate: 0
occupied_thresh: 0.65
free_thresh: 0.196
mode: trinary
