# The grasp benchmark: the six grasp scenes, two books a seed, on the evaluation seeds 3..4
# (development: 1..2; docs/benchmarks.md, Seed ranges).
episodes:
  - {kind: grasp, scene: scenes/default.yaml, seeds: 3..4, books: 2}
  - {kind: grasp, scene: scenes/grasp/narrow_books.yaml, seeds: 3..4, books: 2}
  - {kind: grasp, scene: scenes/grasp/wide_books.yaml, seeds: 3..4, books: 2}
  - {kind: grasp, scene: scenes/grasp/pressed_runs.yaml, seeds: 3..4, books: 2}
  - {kind: grasp, scene: scenes/grasp/heavy_slippery.yaml, seeds: 3..4, books: 2}
  - {kind: grasp, scene: scenes/grasp/beyond_limits.yaml, seeds: 3..4, books: 2}
