# compact unit tests: the oracles and the compact solver against brute force.
ng_add_unit_test(test_oracle unit/test_oracle.c)
ng_add_unit_test(test_compact unit/test_compact.c)
