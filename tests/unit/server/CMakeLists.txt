# server/: the pure pieces of the daemon's job stores (redis:// URLs, reply decoding, progress
# fractions and the job's JSON), compiled from their sources.
set(NG_SERVER_DIR ${PROJECT_SOURCE_DIR}/server)
ng_add_unit_test(test_redis test_redis.c ${NG_SERVER_DIR}/redis.c LIBS PkgConfig::HIREDIS)
target_include_directories(test_redis PRIVATE ${NG_SERVER_DIR})
ng_add_unit_test(test_jobview test_jobview.c ${NG_SERVER_DIR}/jobview.c LIBS PkgConfig::JANSSON)
target_include_directories(test_jobview PRIVATE ${NG_SERVER_DIR})
