# Vision benchmark: labels as varied as real libraries print them, from the development set
# of styles (DejaVu and Liberation faces; layouts standard, class_with_number, cutters_apart;
# tinted paper, coloured and faded ink, frames, smudges, the print askew and off-centre).
# Tune on it; report on held_out_labels.yaml (docs/vision.md, Label variety).
name: vision_varied_labels
robot:
  base: [0.0, 0.0, 0.0]
  view: {target: [1.19, 0.0, 0.93], distance: 0.45}
library: ../libraries/one_bookcase.yaml
labels:
  variety: development
physics: {dynamic: none}
lights:
  - {position: [0.3, 0.0, 2.6], direction: [0.4, 0.0, -1.0], diffuse: 0.6, ambient: 0.3}
  - {position: [0.5, 1.5, 1.6], direction: [0.4, -0.6, -0.3], diffuse: 0.3, ambient: 0.0}
