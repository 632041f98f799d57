# Vision benchmark: leaning books (labels rotated 5-10 degrees), jittered label heights. Every
# book is drawn to lean; one leans where it can rest on an upright neighbour past its balance
# (thin books, about one in ten).
name: vision_tilted_books
robot:
  base: [0.0, 0.0, 0.0]
  view: {target: [1.19, 0.0, 0.93], distance: 0.45}
library: ../libraries/one_bookcase.yaml
books:
  tilt_probability: 1.0
  tilt_max: 10
labels:
  jitter: 0.01
physics: {dynamic: none}
lights:
  - {position: [0.3, 0.0, 2.6], direction: [0.4, 0.0, -1.0], diffuse: 0.6, ambient: 0.3}
