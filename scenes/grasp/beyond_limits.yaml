# Grasp benchmark: books at and beyond the gripper's limits (8-12 cm wide, dense). The ones
# the catalog records as wider than the jaws take (95 mm) or heavier than the grip holds
# (3.57 kg) must be refused before any attempt; the others must be grasped.
name: grasp_beyond_limits
robot:
  base: [0.0, 0.0, 0.0]
  view: {target: [1.19, 0.0, 0.93], distance: 0.45}
library: ../libraries/one_bookcase.yaml
books: {width: [0.08, 0.12], width_mode: 0.095, gap_max: 0.005, density: 900}
physics: {dynamic_radius: 0.5}
lights:
  - {position: [0.3, 0.0, 2.6], direction: [0.4, 0.0, -1.0], diffuse: 0.6, ambient: 0.3}
