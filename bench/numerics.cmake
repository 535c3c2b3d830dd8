# numerics benchmarks: a paper-sized damage table and joint damage evaluation.
add_executable(bench_damage bench_damage.c)
target_link_libraries(bench_damage PRIVATE ng_core)
ng_target_defaults(bench_damage)
# rng.h: the deterministic generators shared with the unit tests.
target_include_directories(bench_damage PRIVATE ${PROJECT_SOURCE_DIR}/tests/unit)
