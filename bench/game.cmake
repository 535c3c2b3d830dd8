# game benchmarks: paper-sized and large exact solves, matrix LP, fictitious-play gaps.
add_executable(bench_solve bench_solve.c)
target_link_libraries(bench_solve PRIVATE ng_core)
ng_target_defaults(bench_solve)
# rng.h: the deterministic generators shared with the unit tests.
target_include_directories(bench_solve PRIVATE ${PROJECT_SOURCE_DIR}/tests/unit)
