# ng_api: JSON <-> core structs (jansson), one module per endpoint, and the wire layer (the endpoint
# table and the one serialisation of answers), shared by the daemon, the CLI and the tests.
add_library(
  ng_api STATIC
  # shared decoding and encoding: problem details, descriptor models, networks, numbers
  api.c
  problem.c
  model_json.c
  encode.c
  components.c
  examples.c
  ${CMAKE_CURRENT_BINARY_DIR}/examples_embedded.c
  # results shared between requests: content addresses, the bounded cache, networks and tables
  digest.c
  cache.c
  network_cache.c
  # the endpoints
  solve.c
  sweeps.c
  matrix.c
  nfg.c
  export.c
  assemble.c
  simulate.c
  simulate_stream.c
  import.c
  # jobs: decoding and validation up front of POST /v1/jobs
  jobs.c
  # one NDJSON line of a batch (POST /v1/batch, nashgrid batch)
  batch.c
  # tabular answers and their content negotiation
  csv.c
  # the endpoint table: wire.c names every handler, so an endpoint missing here is a link error
  wire.c
  # the one serialisation of answers: compact JSON, shortest round-trip reals
  json_write.c
  stream.c
  dtoa.c)
# Includes are qualified by folder ("api/solve.h"), as core's are by library ("model/damage.h").
target_include_directories(ng_api PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(ng_api PUBLIC ng_solve ng_io PkgConfig::JANSSON PkgConfig::NETTLE Threads::Threads)
ng_target_defaults(ng_api)

# The embedded examples: examples/<name>.json as C arrays (cmake/embed_examples.cmake).
set(NG_EXAMPLE_NAMES city solve-city simulate-city assemble-city northeast gas-power-water
                     solve-northeast)
set(ng_example_inputs "")
foreach(name IN LISTS NG_EXAMPLE_NAMES)
  list(APPEND ng_example_inputs ${PROJECT_SOURCE_DIR}/examples/${name}.json)
endforeach()
string(REPLACE ";" "," ng_example_names_arg "${NG_EXAMPLE_NAMES}")
add_custom_command(
  OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/examples_embedded.c
  COMMAND ${CMAKE_COMMAND} -DNG_EMBED_NAMES=${ng_example_names_arg}
          -DNG_EMBED_DIR=${PROJECT_SOURCE_DIR}/examples
          -DNG_EMBED_OUT=${CMAKE_CURRENT_BINARY_DIR}/examples_embedded.c
          -P ${PROJECT_SOURCE_DIR}/cmake/embed_examples.cmake
  DEPENDS ${ng_example_inputs} ${PROJECT_SOURCE_DIR}/cmake/embed_examples.cmake
  COMMENT "Embedding examples/*.json"
  VERBATIM)

