# Vision benchmark: half the labels aged (darker, warmer paper), brightness 0.45-0.75.
name: vision_aged_labels
robot:
  base: [0.0, 0.0, 0.0]
  view: {target: [1.19, 0.0, 0.93], distance: 0.45}
library: ../libraries/one_bookcase.yaml
physics: {dynamic: none}
labels:
  aged_fraction: 0.5
  aged_brightness: [0.45, 0.75]
lights:
  - {position: [0.3, 0.0, 2.6], direction: [0.4, 0.0, -1.0], diffuse: 0.6, ambient: 0.3}
