# Grasp benchmark: books that lean on their neighbours, half of them tilted 4-8 degrees about
# their depth axis (the vision variation's range), on the default bookcase.
name: grasp_tilted_books
robot:
  base: [0.0, 0.0, 0.0]
  view: {target: [1.19, 0.0, 0.93], distance: 0.45}
library: ../libraries/one_bookcase.yaml
books: {tilt_probability: 1.0, tilt_max: 10}
physics: {dynamic_radius: 0.5}
lights:
  - {position: [0.3, 0.0, 2.6], direction: [0.4, 0.0, -1.0], diffuse: 0.6, ambient: 0.3}
