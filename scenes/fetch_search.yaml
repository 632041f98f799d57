# Requests of the search alone (`librarian batch --suite scenes/fetch_search.yaml`): on the
# library floor of scenes/library.yaml, call numbers drawn uniformly from each seed's catalog
# (books on every shelf, out of place or missing alike), the search's verdict scored against
# the ground truth. Seeds 2001.. are the evaluation range (docs/benchmarks.md, Seed ranges);
# seed 1 is the one developed on.
episodes:
  - {kind: fetch, scene: scenes/library.yaml, seeds: 2001..2002, books: 5, search_only: true}
