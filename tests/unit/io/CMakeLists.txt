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

# EPANET: the reader against Net1/Net3 and EPANET's own hydraulics at time 0 (tests/data).
ng_add_unit_test(test_epanet test_epanet.c LIBS ng_io PkgConfig::JANSSON)
target_compile_definitions(test_epanet PRIVATE NG_WATER_DATA="${PROJECT_SOURCE_DIR}/tests/data/networks/water")
# The EPANET translator: hand computations and EPANET's own hydraulics at time 0 (the fixtures).
ng_add_unit_test(test_water test_water.c datafile.c LIBS ng_io PkgConfig::JANSSON)
target_compile_definitions(test_water PRIVATE NG_TEST_DATA_DIR="${PROJECT_SOURCE_DIR}/tests/data/networks")
# The committed fixtures still match the EPANET toolkit (epanet-js from the lock; skipped
# without npm).
add_test(NAME io_epanet_reference_fixtures
         COMMAND bash ${PROJECT_SOURCE_DIR}/tests/data/networks/water/reference/check.sh
                 ${PROJECT_SOURCE_DIR}/tests/data/networks/water ${CMAKE_BINARY_DIR}/npm-epanet)
set_tests_properties(io_epanet_reference_fixtures PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 600)
# The translations into component networks, on the files of tests/data.
ng_add_unit_test(test_power test_power.c datafile.c LIBS ng_io)
target_compile_definitions(test_power PRIVATE NG_TEST_DATA_DIR="${PROJECT_SOURCE_DIR}/tests/data")
