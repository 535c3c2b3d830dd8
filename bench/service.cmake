# service benchmarks
