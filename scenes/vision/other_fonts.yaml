# Vision benchmark: fonts the defaults do not use (serif and narrow faces), smaller labels.
name: vision_other_fonts
robot:
  base: [0.0, 0.0, 0.0]
  view: {target: [1.19, 0.0, 0.93], distance: 0.45}
library: ../libraries/one_bookcase.yaml
labels:
  fonts: [DejaVuSerif-Bold.ttf, LiberationSerif-Bold.ttf, LiberationSansNarrow-Bold.ttf, DejaVuSans.ttf]
  max_width: 0.03
  height: 0.036
physics: {dynamic: none}
lights:
  - {position: [0.3, 0.0, 2.6], direction: [0.4, 0.0, -1.0], diffuse: 0.6, ambient: 0.3}
