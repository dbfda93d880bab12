size_x: 30
size_y: 20
seed: 7
pedestrians: 2
open_fraction: 0.3
