# game benchmarks
