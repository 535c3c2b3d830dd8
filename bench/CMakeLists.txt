# Benchmarks that print their figures (not timed tests), mirroring core/; the service benchmarks
# drive a real daemon.

# ng_add_bench(name source): a benchmark program on core/, with the deterministic generators of
# tests/unit/rng.h.
function(ng_add_bench name source)
  add_executable(${name} ${source})
  target_link_libraries(${name} PRIVATE ng_solve)
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/tests/unit)
  ng_target_defaults(${name})
endfunction()

# core/model: a paper-sized damage table and joint damage evaluation.
ng_add_bench(bench_damage model/bench_damage.c)
# core/model's LAPACKE kernels (eigen decomposition, linear solve) on the BLAS the system selects.
ng_add_bench(bench_linalg model/bench_linalg.c)
# core/solve: the compact exact solver, exact solves and fictitious-play gaps, the matrix LP.
ng_add_bench(bench_compact solve/bench_compact.c)
ng_add_bench(bench_solve solve/bench_solve.c)
ng_add_bench(bench_lp solve/bench_lp.c)

# service benchmarks: bench/load/run drives nashgridd with wrk (make target bench_load);
# bench/load/soak runs the mixed valid/invalid soak with resident-memory checks (bench_soak).
add_custom_target(
  bench_load
  COMMAND ${CMAKE_COMMAND} -E env NASHGRIDD=$<TARGET_FILE:nashgridd> NASHGRID=$<TARGET_FILE:nashgrid>
          ${PROJECT_SOURCE_DIR}/bench/load/run matrix 10
  COMMAND ${CMAKE_COMMAND} -E env NASHGRIDD=$<TARGET_FILE:nashgridd> NASHGRID=$<TARGET_FILE:nashgrid>
          ${PROJECT_SOURCE_DIR}/bench/load/run city 10
  DEPENDS nashgridd nashgrid
  USES_TERMINAL
  VERBATIM)
add_custom_target(
  bench_soak
  COMMAND ${CMAKE_COMMAND} -E env NASHGRIDD=$<TARGET_FILE:nashgridd>
          ${PROJECT_SOURCE_DIR}/bench/load/soak
  DEPENDS nashgridd
  USES_TERMINAL
  VERBATIM)

# core/io: parse times of case_ACTIVSg2000.m and gaslib-582-G.m (tests/data/networks).
add_executable(bench_readers io/bench_readers.c ${PROJECT_SOURCE_DIR}/tests/unit/io/datafile.c)
target_link_libraries(bench_readers PRIVATE ng_io)
target_include_directories(bench_readers PRIVATE ${PROJECT_SOURCE_DIR}/tests/unit/io)
target_compile_definitions(bench_readers
                           PRIVATE NG_TEST_DATA_DIR="${PROJECT_SOURCE_DIR}/tests/data/networks")
ng_target_defaults(bench_readers)

# The whole import pipeline of the embedded coupled examples, files to certified equilibrium.
add_executable(bench_pipeline io/bench_pipeline.c)
target_link_libraries(bench_pipeline PRIVATE ng_api)
ng_target_defaults(bench_pipeline)
# exact answers: rational matrix games and ranges over optimal strategies.
ng_add_bench(bench_exact solve/bench_exact.c)

# api/: the answer encoder alone (shortest reals, the JSON writer) and the city solve's API path
# with and without the cache.
add_executable(bench_encode api/bench_encode.c)
target_link_libraries(bench_encode PRIVATE ng_api)
ng_target_defaults(bench_encode)

# The import pipeline stage by stage with peak memory (bench_stages NAME|FILE...).
add_executable(bench_stages io/bench_stages.c)
target_link_libraries(bench_stages PRIVATE ng_api)
ng_target_defaults(bench_stages)

# core/model: the damage table of a network (every attackable state, the solve's detection times)
# alone, with the analysis estimate and the analysis timed apart (bench_damage_table NAME|FILE).
add_executable(bench_damage_table model/bench_damage_table.c)
target_link_libraries(bench_damage_table PRIVATE ng_api)
ng_target_defaults(bench_damage_table)
