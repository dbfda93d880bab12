procedural:
  size_x: 22
  size_y: 22
  seed: 3
  block_min: 4
  block_max: 9
  corridor_width: 2.5
  door_width: 1.2
  wall_height: 2.5
  wall_thickness: 0.2
  room_clutter: 0.05
  open_clutter: 0.02
