# One UJI bookcase (3 modules of 7 shelves, 2 m high) whose front faces the robot standing at
# the origin, 1.2 m away; seen from the robot, left to right along the shelves is world -y.
name: one bookcase
buildings:
  - id: main
    floors:
      - id: ground
        bookcases:
          - {id: A1, pose: [1.2, 0.0, -90]}
