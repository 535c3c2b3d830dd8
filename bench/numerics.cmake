# numerics benchmarks
