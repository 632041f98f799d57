# Reading: one reading view a seed of the five vision scenes (seeds 1..5, tuned and reported on
# the same seeds) and of the rarer call-number forms (evaluation seeds 6..25).
episodes:
  - {kind: read, scene: scenes/default.yaml, seeds: 1..5}
  - {kind: read, scene: scenes/vision/dim_light.yaml, seeds: 1..5}
  - {kind: read, scene: scenes/vision/aged_labels.yaml, seeds: 1..5}
  - {kind: read, scene: scenes/vision/tilted_books.yaml, seeds: 1..5}
  - {kind: read, scene: scenes/vision/other_fonts.yaml, seeds: 1..5}
  - {kind: read, scene: scenes/vision/shelflisting_forms.yaml, seeds: 6..25}
