# Tracking: the papers' sweep (1 cm/s for 80 s, 24 frames a second) along the default scene's
# bookcase, seeds 1..5.
episodes:
  - {kind: track, scene: scenes/default.yaml, seeds: 1..5}
