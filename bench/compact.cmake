# compact solver benchmarks
