# The library floor `librarian fetch` works on by default: the UJI-like floor of
# scenes/libraries/uji.yaml (six bookcases of 3 x 7 shelves in two back-to-back rows, walls,
# a reading table, the delivery desk), the robot at its dock. As in a real library, a few
# books stand out of place and a few catalogued ones are missing (the manifest flags both).
# The books around the one requested are free bodies (physics.dynamic_radius about the
# request's place, which `fetch` gives the simulator); every other book is welded.
name: library
library: libraries/uji.yaml
robot:
  base: [-0.2, 1.9, 0]
  view: {target: [1.05, 1.9, 1.2], distance: 0.45}   # the camera looks down the aisle
books:
  misplaced_fraction: 0.01
  missing_fraction: 0.01
physics:
  dynamic_radius: 0.5
# the library's ceiling lights, as two broad washes: one on the faces of the south row
# (toward +y), one on the north row's (toward -y), and the room's ambient light
lights:
  - {direction: [0.0, 0.8, -1.0], diffuse: 0.55, ambient: 0.25, directional: true}
  - {direction: [0.0, -0.8, -1.0], diffuse: 0.55, ambient: 0.2, directional: true}
