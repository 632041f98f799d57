# Grasp benchmark: a whole UJI bookcase as it comes, its books drawn from every shelf height
# (eval-grasp --draw shelves). Widths 1-8 cm, gaps 0.5-5 mm, pressed runs as the default
# scene has them (3% of books start one), leaning books, friction 0.25-0.6, and the default
# density (600 kg/m3: 0.1-2 kg a book). A refereed grasp frees the books within 0.5 m of its
# own; the rest stay welded.
name: grasp_whole_bookcase
robot:
  base: [0.0, 0.0, 0.0]
  view: {target: [1.19, 0.0, 0.93], distance: 0.45}
library: ../libraries/one_bookcase.yaml
books:
  width: [0.01, 0.08]
  gap_max: 0.005
  tilt_probability: 0.3
  tilt_max: 8
  friction: [0.25, 0.6]
physics: {dynamic_radius: 0.5}
# lit as a library is, along the whole bookcase: three ceiling lights over the aisle, one
# before each module, and a weak fill from the side
lights:
  - {position: [0.5, 0.95, 2.7], direction: [0.35, 0.0, -1.0], diffuse: 0.4, ambient: 0.1}
  - {position: [0.5, 0.0, 2.7], direction: [0.35, 0.0, -1.0], diffuse: 0.4, ambient: 0.1}
  - {position: [0.5, -0.95, 2.7], direction: [0.35, 0.0, -1.0], diffuse: 0.4, ambient: 0.1}
  - {position: [0.5, 1.5, 1.6], direction: [0.4, -0.6, -0.3], diffuse: 0.2, ambient: 0.0}
