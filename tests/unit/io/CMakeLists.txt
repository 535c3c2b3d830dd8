# core/io: the readers of network files, each against values read off the shared files by hand.
ng_add_unit_test(test_text test_text.c LIBS ng_io)
ng_add_unit_test(test_dyr test_dyr.c LIBS ng_io)
target_compile_definitions(test_dyr PRIVATE NG_TEST_DATA_DIR="${PROJECT_SOURCE_DIR}/tests/data")
ng_add_unit_test(test_partition test_partition.c LIBS ng_io)
# MATPOWER and Matgas: the scanner on small texts, the readers on the files of tests/data/networks.
ng_add_unit_test(test_mfile test_mfile.c LIBS ng_io)
foreach(t test_matpower test_matgas test_gas)
  ng_add_unit_test(${t} ${t}.c datafile.c LIBS ng_io)
  target_compile_definitions(${t} PRIVATE NG_TEST_DATA_DIR="${PROJECT_SOURCE_DIR}/tests/data/networks")
endforeach()
