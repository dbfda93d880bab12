size_x: [1, 2]
seed: -1
pedestrians: many
