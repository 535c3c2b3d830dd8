# matrix API tests: the .nfg reader (the endpoint's cases are tests/api/cases/matrix-*.json)
ng_add_unit_test(test_nfg api/test_nfg.c LIBS ng_api)
