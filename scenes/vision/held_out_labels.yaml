# Vision benchmark: the held-out set of label styles (GNU FreeFont and URW base35 faces;
# layouts two_lines and spaced_class; the same wear as the development set). No vision change
# is tuned on it: report on it, never look into its failures (docs/vision.md, Label variety).
name: vision_held_out_labels
robot:
  base: [0.0, 0.0, 0.0]
  view: {target: [1.19, 0.0, 0.93], distance: 0.45}
library: ../libraries/one_bookcase.yaml
labels:
  variety: held_out
physics: {dynamic: none}
lights:
  - {position: [0.3, 0.0, 2.6], direction: [0.4, 0.0, -1.0], diffuse: 0.6, ambient: 0.3}
  - {position: [0.5, 1.5, 1.6], direction: [0.4, -0.6, -0.3], diffuse: 0.3, ambient: 0.0}
