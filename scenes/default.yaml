# The default scene: one UJI bookcase (3 modules of 7 shelves, 2 m high, about 420 books)
# 1.2 m in front of the robot. Books within 0.5 m of the camera's first view are free bodies;
# the others are welded to their shelves, for speed (physics.dynamic_radius).
# Metres and degrees; docs/scenes.md lists every key.
name: default
camera:
  width: 640
  height: 240
robot:
  base: [0.0, 0.0, 0.0]
  arm: [0, 30, 0, 70, 0, 60, 0]
  gripper_width: 0.02
  view:
    target: [1.19, 0.0, 0.93]     # labels on the middle shelf of the middle module
    distance: 0.45
library:
  name: one bookcase
  buildings:
    - id: main
      floors:
        - id: ground
          bookcases:
            - {id: A1, pose: [1.2, 0.0, -90]}
books:
  width: [0.01, 0.08]
  gap_max: 0.004
physics:
  dynamic_radius: 0.5
lights:
  - {position: [0.3, 0.0, 2.6], direction: [0.4, 0.0, -1.0], diffuse: 0.6, ambient: 0.3}
  - {position: [0.5, 1.5, 1.6], direction: [0.4, -0.6, -0.3], diffuse: 0.3, ambient: 0.0}
