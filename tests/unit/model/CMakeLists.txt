# core/model: expm, model reduction and responses, damage integrals, component networks.
ng_add_unit_test(test_expm test_expm.c)
ng_add_unit_test(test_model test_model.c)
ng_add_unit_test(test_damage test_damage.c)
# The network tests also assemble the embedded city through api/.
ng_add_unit_test(test_network test_network.c LIBS ng_api PkgConfig::JANSSON)
ng_add_unit_test(test_stability test_stability.c)
# The fast damage table against the reference evaluator on the embedded coupled examples.
ng_add_unit_test(test_damage_fast test_damage_fast.c LIBS ng_api PkgConfig::JANSSON)
# The sparse reduction against a dense LAPACKE reduction, and the damage table and equilibrium of
# the dense implementation, on the embedded gas-power-water example.
ng_add_unit_test(test_sparse_reduction test_sparse_reduction.c LIBS ng_api PkgConfig::JANSSON)
