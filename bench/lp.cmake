# matrix-game LP benchmarks
