# Vision benchmark: one weak light from the side, dark corners (segmentation robustness).
name: vision_dim_light
robot:
  base: [0.0, 0.0, 0.0]
  view: {target: [1.19, 0.0, 0.93], distance: 0.45}
library: ../libraries/one_bookcase.yaml
physics: {dynamic: none}
lights:
  - {position: [0.5, 1.5, 1.8], direction: [0.4, -0.7, -0.4], diffuse: 0.35, ambient: 0.08}
