# lp unit tests: ng_add_unit_test(...)
ng_add_unit_test(test_lp unit/test_lp.c)
ng_add_unit_test(test_gap unit/test_gap.c)
