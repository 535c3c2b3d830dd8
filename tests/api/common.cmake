# common API tests: problem details and decoding helpers; the data-driven case runner.
ng_add_unit_test(test_problem api/test_problem.c LIBS ng_api)
