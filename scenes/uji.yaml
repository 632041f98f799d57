# The UJI-like library floor (scenes/libraries/uji.yaml: six bookcases of 3 x 7 shelves in two
# back-to-back rows), the robot in the south aisle in front of bookcase A2. Books of A2 within
# 0.8 m of the camera's first view are free; every other book is welded to its shelf.
name: uji
library: libraries/uji.yaml
robot:
  base: [5.0, 1.75, 90]           # facing +y, towards A2's front (y = 3.0)
  view:
    target: [5.0, 2.99, 1.2]
    distance: 0.45
physics:
  dynamic: [A2]
  dynamic_radius: 0.8
lights:
  - {position: [2.0, 1.5, 2.8], direction: [0.2, 0.6, -1.0], diffuse: 0.6, ambient: 0.35}
  - {position: [5.0, 1.5, 2.8], direction: [0.0, 0.6, -1.0], diffuse: 0.6, ambient: 0.1}
  - {position: [8.0, 1.5, 2.8], direction: [-0.2, 0.6, -1.0], diffuse: 0.6, ambient: 0.0}
