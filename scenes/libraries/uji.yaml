# A UJI-like library floor: two back-to-back rows of three bookcases, each of 3 modules of
# 7 shelves (the UJI library's furniture), with an aisle in front of each row.
# Metres and degrees. Call numbers run A1 A2 A3 (left to right, +x), then B1 B2 B3 along the
# other face (left to right seen from its aisle, which is -x).
name: UJI-like library
buildings:
  - id: main
    floors:
      - id: ground
        level: 0
        walls:
          - {from: [-1.0, 0.0], to: [11.0, 0.0]}
          - {from: [11.0, 0.0], to: [11.0, 7.0]}
          - {from: [11.0, 7.0], to: [-1.0, 7.0]}
          - {from: [-1.0, 7.0], to: [-1.0, 0.0]}
        aisles:
          - {name: south, from: [0.0, 1.9], to: [10.0, 1.9], width: 1.6}
          - {name: north, from: [0.0, 5.0], to: [10.0, 5.0], width: 1.6}
        obstacles:
          - {name: reading table, polygon: [[0.0, 6.2], [2.0, 6.2], [2.0, 6.8], [0.0, 6.8]]}
          - {name: delivery desk, polygon: [[9.6, 0.1], [10.9, 0.1], [10.9, 0.8], [9.6, 0.8]]}
        # the robot waits in the south aisle's west end; it hands books over before the desk
        dock: [-0.2, 1.9, 0]
        delivery: [10.25, 1.75, -90]
        bookcases:
          - {id: A1, pose: [2.0, 3.0, 0]}
          - {id: A2, pose: [5.0, 3.0, 0]}
          - {id: A3, pose: [8.0, 3.0, 0]}
          - {id: B1, pose: [8.0, 3.6, 180]}
          - {id: B2, pose: [5.0, 3.6, 180]}
          - {id: B3, pose: [2.0, 3.6, 180]}
