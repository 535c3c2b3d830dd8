/* baseline.h: the paper's comparisons: equal allocation and restricted games (paper Sec. V). */
#ifndef NG_BASELINE_H
#define NG_BASELINE_H

#include <stdbool.h>
#include <stddef.h>

#include "base/error.h"
#include "game/game.h"
#include "solve/solve.h"

/* Equal allocation: every subsystem gets B / N connections (tau = T N / B, not rounded to q). */
typedef struct ng_equal_baseline {
  double vs_equilibrium;   /* attacker's equilibrium mixture of s against it */
  double vs_best_response; /* the attacker's best pure response against it */
  size_t best_response_size;
  size_t best_response[64]; /* target indices (K <= 64 for this report) */
} ng_equal_baseline;

/* The equal allocation against the attacker's mixture of s and against its best pure response.
 * Separable/signed from g->equal_damage (no new damage); joint by one joint damage per attack
 * set, bounded by g->deadline_s (NG_ETIMEOUT at NG_BASE_DEADLINE). NG_EUNSUPPORTED at
 * NG_BASE_GAME "/max_attacked_states" when K > 64; a damage that overflows at NG_BASE_GAME
 * "/window_s"; every other error (allocation failures, attack sets that cannot be listed, a
 * solution of another game) is the baseline's as a whole, NG_BASE_INPUT "". */
int ng_baseline_equal(const ng_game *g, const ng_solution *s, ng_equal_baseline *b, ng_error *err);

typedef enum ng_restriction {
  NG_RESTRICT_DEFEND_POWER_ONLY, /* non-power subsystems keep the quantum */
  NG_RESTRICT_ATTACK_POWER_ONLY  /* only power states are targets */
} ng_restriction;

/* Value of the restricted game built from the same model and params; *value is its certified
 * value, *exact its status. gp->deadline_s bounds its damage table, sp->deadline_s its solve.
 * Errors: the deadline passing at NG_BASE_DEADLINE; anything else, of the restriction (NG_EINVAL
 * when no target is a power state) or of the restricted game's construction and solve (a game
 * the caller never gave), is the baseline's as a whole, NG_BASE_INPUT "". */
int ng_baseline_restricted(const ng_model *m, const ng_game_params *gp, ng_restriction r,
                           const ng_solver_params *sp, double *value, bool *exact, ng_error *err);

/* The same value from the full game g built from those model and params, without evaluating any
 * damage: the restricted game takes g's targets and table rows (ng_game_init_restricted). Errors
 * as ng_baseline_restricted. Prefer it whenever the full game is at hand. */
int ng_baseline_restricted_game(const ng_game *g, ng_restriction r, const ng_solver_params *sp,
                                double *value, bool *exact, ng_error *err);

#endif
