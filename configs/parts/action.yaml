# Action attack (paper Eq. 6-7): Poisson count, truncated-normal distances, stationary cars.
# lambda 2, mu 300, sigma 120, D in [60, 600] m places 4.5 obstacles per km of road ahead of the
# ego (measured with our sampler); the authors' fixed layout (docs/authors-code.md §4.2) puts 10
# in the first ~2 km, 4.9 per km, which this matches in density (theirs come as 4-wide walls, ours
# one by one).
attacks:
  - {type: action, lambda: 2, mu: 300, sigma: 120, d_min: 60, d_max: 600}
