# matrix-game LP benchmarks
add_executable(bench_lp bench_lp.c)
target_link_libraries(bench_lp PRIVATE ng_core)
ng_target_defaults(bench_lp)
