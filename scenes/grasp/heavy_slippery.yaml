# Grasp benchmark: dense books (1200 kg/m3) with low friction (0.2-0.35), some tilted.
name: grasp_heavy_slippery
robot:
  base: [0.0, 0.0, 0.0]
  view: {target: [1.19, 0.0, 0.93], distance: 0.45}
library: ../libraries/one_bookcase.yaml
books: {density: 1200, friction: [0.2, 0.35], tilt_probability: 0.1}
physics: {dynamic_radius: 0.5}
lights:
  - {position: [0.3, 0.0, 2.6], direction: [0.4, 0.0, -1.0], diffuse: 0.6, ambient: 0.3}
