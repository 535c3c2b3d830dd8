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
 * set, bounded by g->deadline_s (NG_ETIMEOUT, pointer "/solver/time_limit_s"). NG_EUNSUPPORTED
 * when K > 64. */
int ng_baseline_equal(const ng_game *g, const ng_solution *s, ng_equal_baseline *b, ng_error *err);

typedef enum ng_restriction {
  NG_RESTRICT_DEFEND_POWER_ONLY, /* non-power subsystems keep the quantum */
  NG_RESTRICT_ATTACK_POWER_ONLY  /* only power states are targets */
} ng_restriction;

/* Value of the restricted game built from the same model and params; *value is its certified
 * value, *exact its status. gp->deadline_s bounds its damage table, sp->deadline_s its solve. */
int ng_baseline_restricted(const ng_model *m, const ng_game_params *gp, ng_restriction r,
                           const ng_solver_params *sp, double *value, bool *exact, ng_error *err);

/* The same value from the full game g built from those model and params, without evaluating any
 * damage: the restricted game takes g's targets and table rows (ng_game_init_restricted). Errors
 * as ng_baseline_restricted (NG_EINVAL "/attackable_states" when no target is a power state) and
 * those of ng_solve. Prefer it whenever the full game is at hand. */
int ng_baseline_restricted_game(const ng_game *g, ng_restriction r, const ng_solver_params *sp,
                                double *value, bool *exact, ng_error *err);

#endif
