# server/: the pieces of nashgridd that are pure functions of bytes (no sockets, no libmicrohttpd).
ng_add_unit_test(test_head test_head.c ${PROJECT_SOURCE_DIR}/server/head.c)
target_include_directories(test_head PRIVATE ${PROJECT_SOURCE_DIR}/server)
target_compile_definitions(test_head PRIVATE NG_HEAD_CORPUS="${PROJECT_SOURCE_DIR}/tests/fuzz/heads")
