# api/: problem details and decoding helpers, the .nfg reader, the endpoint table, and the
# data-driven case runner.
ng_add_unit_test(test_problem test_problem.c LIBS ng_api)
ng_add_unit_test(test_nfg test_nfg.c LIBS ng_api)
ng_add_unit_test(test_wire test_wire.c LIBS ng_api)
# The security game exported as .nfg and CSV (api/export.c), read back by the .nfg reader.
ng_add_unit_test(test_export test_export.c LIBS ng_api)
# Job requests validated up front, and batch lines.
ng_add_unit_test(test_jobs test_jobs.c LIBS ng_api)
# Accept negotiation and the CSV of the tabular answers.
ng_add_unit_test(test_csv test_csv.c LIBS ng_api)
# The components decoder and its inverse, the encoder (round trips, an imported EPANET network).
ng_add_unit_test(test_components test_components.c LIBS ng_api)
# The analysis cost estimate and the refusal of an analysis over the request's time.
ng_add_unit_test(test_analysis_budget test_analysis_budget.c LIBS ng_api)
# /v1/models/assemble answering E and A as sparse triplets.
ng_add_unit_test(test_assemble_sparse test_assemble_sparse.c LIBS ng_api PkgConfig::JANSSON)
target_compile_definitions(test_components
                           PRIVATE NG_WATER_DATA="${PROJECT_SOURCE_DIR}/tests/data/networks/water")
# The JSON merge patch (RFC 7396) with which a case patches its base's request.
ng_add_unit_test(test_merge_patch test_merge_patch.c merge_patch.c LIBS PkgConfig::JANSSON)
target_compile_definitions(test_merge_patch
                           PRIVATE NG_RFC7396_EXAMPLES="${CMAKE_CURRENT_SOURCE_DIR}/rfc7396-examples.json")

# api_cases runs every tests/api/cases/*.json against the handlers of the endpoint table
# (api/wire.h: a case names its endpoint as the table does; an unknown name fails the case).
add_executable(api_cases run_cases.c merge_patch.c)
target_link_libraries(api_cases PRIVATE ng_api PkgConfig::CMOCKA PkgConfig::JANSSON)
ng_target_defaults(api_cases)
add_test(NAME api_cases COMMAND api_cases ${CMAKE_CURRENT_SOURCE_DIR}/cases)
# The content addresses and the bounded cache (threads race for one entry).
ng_add_unit_test(test_cache test_cache.c LIBS ng_api)
# Answers with the cache are the answers without it, byte for byte: every example, both impacts,
# sweeps, first and second request.
ng_add_unit_test(test_network_cache test_network_cache.c LIBS ng_api)
# The shortest round-trip number formatter and the JSON writer of answers.
ng_add_unit_test(test_dtoa test_dtoa.c LIBS ng_api m)
# /v1/simulate's answer streamed from its series, against the buffered text and a closed form.
ng_add_unit_test(test_simulate_stream test_simulate_stream.c LIBS ng_api PkgConfig::JANSSON)
