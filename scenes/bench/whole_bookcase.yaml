# A whole bookcase as it comes: seven books a seed drawn from every shelf, on the evaluation
# seeds 2001..2015 (development: 101..110).
episodes:
  - {kind: grasp, scene: scenes/grasp/whole_bookcase.yaml, seeds: 2001..2015, books: 7, draw: shelves}
