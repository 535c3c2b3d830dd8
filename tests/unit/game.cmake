# game unit tests: counts and enumeration, solve dispatch and certificates, fictitious play, baselines
ng_add_unit_test(test_game unit/test_game.c)
ng_add_unit_test(test_solve unit/test_solve.c)
ng_add_unit_test(test_fictplay unit/test_fictplay.c)
ng_add_unit_test(test_baseline unit/test_baseline.c)
ng_add_unit_test(test_review_core unit/test_review_core.c)
