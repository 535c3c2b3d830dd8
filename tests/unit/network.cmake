# network unit tests: linearisation, assembly, steady state, the city and the simulate endpoint.
ng_add_unit_test(test_network unit/test_network.c LIBS ng_api PkgConfig::JANSSON)
