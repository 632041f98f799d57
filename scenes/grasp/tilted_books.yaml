# Grasp benchmark: books leaning on their neighbours, on the default bookcase. Every book is
# drawn to lean up to 10 degrees about its depth axis; about one in ten can rest so (thin books,
# past their balance) and leans, the others stand upright in the room their lean took.
# `eval-grasp --leaning` grasps the leaning ones.
name: grasp_tilted_books
robot:
  base: [0.0, 0.0, 0.0]
  view: {target: [1.19, 0.0, 0.93], distance: 0.45}
library: ../libraries/one_bookcase.yaml
books: {tilt_probability: 1.0, tilt_max: 10}
physics: {dynamic_radius: 0.5}
lights:
  - {position: [0.3, 0.0, 2.6], direction: [0.4, 0.0, -1.0], diffuse: 0.6, ambient: 0.3}
