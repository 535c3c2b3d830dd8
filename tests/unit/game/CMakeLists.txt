# core/game: strategy counts, enumeration and the payoff matrix, the best-response oracles.
ng_add_unit_test(test_game test_game.c)
ng_add_unit_test(test_oracle test_oracle.c)
