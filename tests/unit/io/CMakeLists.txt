# core/io: the readers of network files, each against values read off the shared files by hand.
ng_add_unit_test(test_text test_text.c LIBS ng_io)

# EPANET: the reader against Net1/Net3 and EPANET's own hydraulics at time 0 (tests/data).
ng_add_unit_test(test_epanet test_epanet.c LIBS ng_io PkgConfig::JANSSON)
target_compile_definitions(test_epanet PRIVATE NG_WATER_DATA="${PROJECT_SOURCE_DIR}/tests/data/networks/water")
# The committed fixtures still match the EPANET toolkit (epanet-js from the lock; skipped
# without npm).
add_test(NAME io_epanet_reference_fixtures
         COMMAND bash ${PROJECT_SOURCE_DIR}/tests/data/networks/water/reference/check.sh
                 ${PROJECT_SOURCE_DIR}/tests/data/networks/water ${CMAKE_BINARY_DIR}/npm-epanet)
set_tests_properties(io_epanet_reference_fixtures PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 600)
