# A plain shelf with a few boxes, 1.2 m in front of the robot: the robot and camera without books.
# Lengths in metres, angles in degrees. Every key is optional; see docs/scenes.md.
name: plain_shelf
camera:
  width: 640            # pixels, each camera of the stereo pair
  height: 240
robot:
  base: [0.0, 0.0, 0.0]                 # x, y, yaw on the floor
  arm: [0, 30, 0, 70, 0, 60, 0]         # S1 S2 S3 E1 E2 W1 W2 at the start
  gripper_width: 0.02
  view:
    target: [1.2, 0.0, 1.0]             # the camera looks at this point of the shelf front
    distance: 0.45                      # from the camera centre to the target
shelf:
  position: [1.2, 0.0]                  # middle of the front edge, on the floor
  yaw: -90                              # its x axis (left to right from the front) is world -y
  width: 1.0
  depth: 0.3
  height: 2.0
  boards: 5
  board_thickness: 0.02
  color: [0.55, 0.38, 0.22]
  boxes:
    - {name: red, board: 2, offset: 0.22, size: [0.05, 0.22, 0.24], color: [0.75, 0.15, 0.12]}
    - {name: green, board: 2, offset: 0.29, size: [0.08, 0.20, 0.20], color: [0.1, 0.7, 0.2]}
    - {name: blue, board: 2, offset: 0.40, size: [0.04, 0.24, 0.26], color: [0.15, 0.25, 0.75]}
    - {name: yellow, board: 2, offset: 0.46, size: [0.06, 0.21, 0.22], color: [0.85, 0.75, 0.2]}
    - {name: grey, board: 2, offset: 0.55, size: [0.03, 0.23, 0.25], color: [0.5, 0.5, 0.5]}
    - {name: white, board: 2, offset: 0.62, size: [0.10, 0.22, 0.18], color: [0.9, 0.9, 0.88]}
    - {name: low_box, board: 1, offset: 0.30, size: [0.30, 0.25, 0.20], color: [0.4, 0.3, 0.6]}
    - {name: high_box, board: 3, offset: 0.40, size: [0.20, 0.25, 0.28], color: [0.3, 0.6, 0.6]}
lights:
  - {position: [0.3, 0.0, 2.6], direction: [0.4, 0.0, -1.0], diffuse: 0.7, ambient: 0.25}
  - {position: [0.5, 1.2, 1.8], direction: [0.3, -0.6, -0.4], diffuse: 0.35, ambient: 0.0}
