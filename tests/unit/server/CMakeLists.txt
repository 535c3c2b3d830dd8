# server/: the pure pieces of the daemon, compiled from their sources (no sockets, no
# libmicrohttpd): request heads, chunked request bodies and answers (flow), redis:// URLs and
# reply decoding, progress fractions and the job's JSON.
set(NG_SERVER_DIR ${PROJECT_SOURCE_DIR}/server)
ng_add_unit_test(test_head test_head.c ${NG_SERVER_DIR}/head.c ${NG_SERVER_DIR}/framing.c)
target_include_directories(test_head PRIVATE ${NG_SERVER_DIR})
target_compile_definitions(test_head PRIVATE NG_HEAD_CORPUS="${PROJECT_SOURCE_DIR}/tests/fuzz/heads")
ng_add_unit_test(test_redis test_redis.c ${NG_SERVER_DIR}/redis.c LIBS PkgConfig::HIREDIS)
target_include_directories(test_redis PRIVATE ${NG_SERVER_DIR})
ng_add_unit_test(test_jobview test_jobview.c ${NG_SERVER_DIR}/jobview.c LIBS ng_api PkgConfig::JANSSON)
target_include_directories(test_jobview PRIVATE ${NG_SERVER_DIR})
# test_flow also runs the fuzz_flow harness on each seed of tests/fuzz/flow.
ng_add_unit_test(test_flow test_flow.c ${NG_SERVER_DIR}/flow.c
                 ${PROJECT_SOURCE_DIR}/tests/fuzz/fuzz_flow.c)
target_include_directories(test_flow PRIVATE ${NG_SERVER_DIR})
target_compile_definitions(test_flow PRIVATE NG_FLOW_CORPUS="${PROJECT_SOURCE_DIR}/tests/fuzz/flow")
