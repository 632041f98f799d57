# Requests of the search alone (`librarian batch --suite scenes/suites/fetch_search.yaml`): on the
# library floor of scenes/library.yaml, call numbers drawn uniformly from each seed's catalog
# (books on every shelf, out of place or missing alike), the search's verdict scored against
# the ground truth. Seeds 2002.. are the evaluation range (docs/benchmarks.md, Seed ranges);
# seeds 1 and 2001 were developed on.
episodes:
  - {kind: fetch, scene: scenes/library.yaml, seeds: 2002..2003, books: 5, search_only: true}
