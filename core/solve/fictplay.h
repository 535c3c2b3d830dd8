/* fictplay.h: fictitious play (the paper's method) on the implicit game or on listed strategies. */
#ifndef NG_FICTPLAY_H
#define NG_FICTPLAY_H

#include <stdbool.h>
#include <stddef.h>

#include "base/error.h"
#include "game/enumerate.h"
#include "game/game.h"
#include "solve/solution.h"

/* Options; fill with ng_fictplay_params_init(). */
typedef struct ng_fictplay_params {
  double tolerance;    /* stop when the current mixtures' relative gap is <= this (1e-9) */
  double payoff_scale; /* max |payoff| (0 = unknown): floors the gap (core/gap.h) */
  long max_iterations; /* at most this many best-response rounds (100000) */
  double time_limit_s; /* wall clock (10 s); <= 0: no limit */
} ng_fictplay_params;

void ng_fictplay_params_init(ng_fictplay_params *p);

/* How a run ended. lower/upper bound the game value from the last round's exact best responses
 * to the current empirical mixtures (so they certify the returned mixtures when converged);
 * best_lower/best_upper are the tightest bounds seen over all rounds. */
typedef struct ng_fictplay_stats {
  long iterations;
  double lower, upper, gap;
  double best_lower, best_upper;
  bool converged; /* gap <= tolerance */
  bool timed_out;
} ng_fictplay_stats;

/* Simultaneous fictitious play on the implicit separable or signed game (no matrix): the attacker
 * best-responds (ng_oracle_attacker) to the cumulative per-target expected damage of the
 * defender's plays, the defender (ng_oracle_defender) to the cumulative attacker marginals. Each
 * round costs O(n + N (B/q) n_levels). Converges like O(t^-1/2) or slower, so 1e-9 is reached
 * only on easy games; the caller must certify. Fills the empirical mixtures (distinct pure
 * strategies with their frequencies) into s, s->iterations and s->value (midpoint of the last
 * bounds). NG_EUNSUPPORTED for joint impact (NG_BASE_GAME "/impact"); NG_ENOMEM (NG_BASE_NONE) on
 * allocation failure (also of the defender oracle's work arrays; s is then empty). A time limit
 * ends the run with an answer (stats->timed_out), never an error. A table with a non-finite entry
 * is refused as by ng_game_check_table; non-finite bounds never count as converged (core/gap.h). */
int ng_fictplay_implicit(const ng_game *g, const ng_fictplay_params *p, ng_solution *s,
                         ng_fictplay_stats *stats, ng_error *err);

/* Fictitious play over the listed strategies of pm: with pm->P (the payoff matrix) each round is
 * O(rows + cols); with pm->P NULL the needed row and column of payoffs are computed each round by
 * ng_game_payoff (joint impact without a stored matrix; slow). The time limit and g->deadline_s
 * (the earlier of the two) are checked every round and every 16 computed payoffs: a deadline
 * inside a round ends the run with the mixtures and bounds of the last complete round
 * (stats->timed_out), or, when not even the first round completed, with NG_ETIMEOUT
 * (NG_BASE_DEADLINE). Without a stored matrix, stats->lower/upper are exactly the
 * certificate of the returned mixtures (the cumulative payoffs are sums over all rows and
 * columns), up to the rounding of the summation order. Otherwise the outputs and stopping rules
 * of ng_fictplay_implicit; other errors of ng_game_payoff are passed on, those relative to its
 * arguments (never expected: the profiles come from pm) at NG_BASE_NONE. */
int ng_fictplay_listed(const ng_game *g, const ng_payoff_matrix *pm, const ng_fictplay_params *p,
                       ng_solution *s, ng_fictplay_stats *stats, ng_error *err);

#endif
