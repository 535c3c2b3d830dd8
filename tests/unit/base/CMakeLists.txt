# core/base: the monotonic clock.
ng_add_unit_test(test_clock test_clock.c)
