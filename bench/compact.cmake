# compact solver benchmarks: paper-sized and large instances of the compact exact solver.
add_executable(bench_compact bench_compact.c)
target_link_libraries(bench_compact PRIVATE ng_core)
ng_target_defaults(bench_compact)
# rng.h: the deterministic generators shared with the unit tests.
target_include_directories(bench_compact PRIVATE ${PROJECT_SOURCE_DIR}/tests/unit)
