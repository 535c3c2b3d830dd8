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
