# Vision benchmark: the held-out label styles under one weak light from the side (as
# dim_light.yaml); eval-vision's --misalignment sets how far off parallel the robot arrives.
name: vision_held_out_labels_hard
robot:
  base: [0.0, 0.0, 0.0]
  view: {target: [1.19, 0.0, 0.93], distance: 0.45}
library: ../libraries/one_bookcase.yaml
labels:
  variety: held_out
physics: {dynamic: none}
lights:
  - {position: [0.5, 1.5, 1.8], direction: [0.4, -0.7, -0.4], diffuse: 0.35, ambient: 0.08}
