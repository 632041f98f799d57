# The library floor of scenes/library.yaml with readers walking in it, whom the robot's map
# does not hold: one up and down the south aisle (the robot's), one along the north aisle, one
# crossing the south aisle between the wall and the shelves. Each waits while the robot's base
# is in the way and, out of patience, turns back (docs/scenes.md, people). The fetch's laser
# sees them and its navigator stops or plans around them; a touch is a collision.
name: library_people
library: libraries/uji.yaml
robot:
  base: [-0.2, 1.9, 0]
  view: {target: [1.05, 1.9, 1.2], distance: 0.45}
books:
  misplaced_fraction: 0.01
  missing_fraction: 0.01
physics:
  dynamic_radius: 0.5
lights:
  - {direction: [0.0, 0.8, -1.0], diffuse: 0.55, ambient: 0.25, directional: true}
  - {direction: [0.0, -0.8, -1.0], diffuse: 0.55, ambient: 0.2, directional: true}
people:
  - {path: [[9.0, 1.3], [0.8, 1.3]], speed: 0.7, pause: 3, start: 5.0}
  - {path: [[1.0, 5.0], [9.0, 5.0]], speed: 0.9, pause: 2}
  - {path: [[6.3, 0.4], [6.3, 2.5]], speed: 0.5, pause: 4, start: 1.0}
