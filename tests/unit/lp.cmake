# lp unit tests: ng_add_unit_test(...)
