# Vision benchmark: the rarer call-number forms of LC's shelflisting practice. All of the
# collection's subject runs are maps (a date between cutters), scores (work numbers such as
# op.59 or K.331) or classes with an ordinal (D570.3 77th .K5); docs/call_numbers.md.
name: vision_shelflisting_forms
robot:
  base: [0.0, 0.0, 0.0]
  view: {target: [1.19, 0.0, 0.93], distance: 0.45}
library: ../libraries/one_bookcase.yaml
books:
  width: [0.01, 0.08]
  gap_max: 0.004
  shelflisting_forms: 1.0
physics: {dynamic: none}
lights:
  - {position: [0.3, 0.0, 2.6], direction: [0.4, 0.0, -1.0], diffuse: 0.6, ambient: 0.3}
  - {position: [0.5, 1.5, 1.6], direction: [0.4, -0.6, -0.3], diffuse: 0.3, ambient: 0.0}
