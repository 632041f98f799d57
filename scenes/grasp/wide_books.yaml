# Grasp benchmark: wide books (5-8 cm), gaps up to 5 mm; the widest are at the gripper's limit.
name: grasp_wide_books
robot:
  base: [0.0, 0.0, 0.0]
  view: {target: [1.19, 0.0, 0.93], distance: 0.45}
library: ../libraries/one_bookcase.yaml
books: {width: [0.05, 0.08], width_mode: 0.065, gap_max: 0.005}
physics: {dynamic_radius: 0.5}
lights:
  - {position: [0.3, 0.0, 2.6], direction: [0.4, 0.0, -1.0], diffuse: 0.6, ambient: 0.3}
