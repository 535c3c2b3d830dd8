# solve sources of ng_api: shared decoding (problem details, networks), /v1/solve, /v1/sweeps.
target_sources(ng_api PRIVATE problem.c model_json.c encode.c solve.c sweeps.c)
