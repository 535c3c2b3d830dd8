# numerics unit tests: expm, model reduction and responses, damage integrals.
ng_add_unit_test(test_expm unit/test_expm.c)
ng_add_unit_test(test_model unit/test_model.c)
ng_add_unit_test(test_damage unit/test_damage.c)
