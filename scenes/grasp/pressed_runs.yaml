# Grasp benchmark: long runs of books pressed together (no gaps) between normal ones.
name: grasp_pressed_runs
robot:
  base: [0.0, 0.0, 0.0]
  view: {target: [1.19, 0.0, 0.93], distance: 0.45}
library: ../libraries/one_bookcase.yaml
books: {pressed_run_probability: 0.2, pressed_run_length: 10}
physics: {dynamic_radius: 0.5}
lights:
  - {position: [0.3, 0.0, 2.6], direction: [0.4, 0.0, -1.0], diffuse: 0.6, ambient: 0.3}
