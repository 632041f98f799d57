# One UJI bookcase (3 modules of 7 shelves, 2 m high) 1.2 m in front of the robot, filled
# with procedural books, every one a free body (the settling test and the benchmarks use it).
name: bookcase
robot:
  base: [0.0, 0.0, 0.0]
  view:
    target: [1.19, 0.0, 0.93]     # labels on the middle shelf of the middle module
    distance: 0.45
library: libraries/one_bookcase.yaml
books:
  width: [0.01, 0.08]
  gap_max: 0.004
labels:
  bottom: 0.015
lights:
  - {position: [0.3, 0.0, 2.6], direction: [0.4, 0.0, -1.0], diffuse: 0.6, ambient: 0.3}
  - {position: [0.5, 1.5, 1.6], direction: [0.4, -0.6, -0.3], diffuse: 0.3, ambient: 0.0}
