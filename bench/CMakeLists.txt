# benchmarks that print figures
