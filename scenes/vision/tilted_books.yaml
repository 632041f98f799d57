# Vision benchmark: many tilted books (labels rotated up to 8 degrees), jittered label heights.
name: vision_tilted_books
robot:
  base: [0.0, 0.0, 0.0]
  view: {target: [1.19, 0.0, 0.93], distance: 0.45}
library: ../libraries/one_bookcase.yaml
books:
  tilt_probability: 0.3
  tilt_max: 8
labels:
  jitter: 0.01
physics: {dynamic: none}
lights:
  - {position: [0.3, 0.0, 2.6], direction: [0.4, 0.0, -1.0], diffuse: 0.6, ambient: 0.3}
