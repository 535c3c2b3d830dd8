# game sources of ng_core: the game, enumeration and payoff matrix, fictitious play, solve, baselines
target_sources(ng_core PRIVATE game.c enumerate.c fictplay.c solve.c baseline.c)
