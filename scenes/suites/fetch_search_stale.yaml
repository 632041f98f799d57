# The search benchmark of issue #29 (`librarian batch --suite scenes/suites/fetch_search_stale.yaml`):
# 100 requests on the library floor of scenes/library.yaml, 5 drawn from each seed's catalog, each
# with a library database that has 2 bookcases' first codes stale (the first requests of a seed
# are books those stale codes send astray), the search alone; then the same first requests of
# two seeds searched by the naive baseline. Seeds 3001.. are the evaluation range
# (docs/benchmarks.md, Seed ranges): nothing was tuned on them.
episodes:
  - {kind: fetch, scene: scenes/library.yaml, seeds: 3001..3020, books: 5, search_only: true, stale_bookcases: 2}
  - {kind: fetch, scene: scenes/library.yaml, seeds: 3001..3002, books: 3, search_only: true, naive: true}
