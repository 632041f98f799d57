# Grasp benchmark: thin books (1-3 cm) with tight gaps (0-2 mm): the nails' hard case.
name: grasp_narrow_books
robot:
  base: [0.0, 0.0, 0.0]
  view: {target: [1.19, 0.0, 0.93], distance: 0.45}
library: ../libraries/one_bookcase.yaml
books: {width: [0.01, 0.03], width_mode: 0.015, gap_max: 0.002}
physics: {dynamic_radius: 0.5}
lights:
  - {position: [0.3, 0.0, 2.6], direction: [0.4, 0.0, -1.0], diffuse: 0.6, ambient: 0.3}
