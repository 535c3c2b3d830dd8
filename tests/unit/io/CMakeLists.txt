# core/io: the readers of network files, each against values read off the shared files by hand.
ng_add_unit_test(test_text test_text.c LIBS ng_io)
ng_add_unit_test(test_dyr test_dyr.c LIBS ng_io)
target_compile_definitions(test_dyr PRIVATE NG_TEST_DATA_DIR="${PROJECT_SOURCE_DIR}/tests/data")
ng_add_unit_test(test_partition test_partition.c LIBS ng_io)
