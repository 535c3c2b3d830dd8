/* fixtures.h: shared unit-test fixtures: a random stable descriptor model and synthetic games. */
#ifndef NG_TEST_FIXTURES_H
#define NG_TEST_FIXTURES_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#include "game/game.h"
#include "model/descriptor.h"
#include "model/model.h"
#include "rng.h"
#include "solve/fictplay.h"

/* A paper-sized random stable descriptor system and its analysed model. */
typedef struct ng_test_model {
  ng_descriptor d;
  ng_model m;
} ng_test_model;

/* Fills f from seed (ng_test_lcg_uniform): 14 states, 12 differential attackable ones two per
 * subsystem (subsystems 0-1 power, 2-3 gas, 4-5 water) and 2 algebraic power states;
 * A_dd = -diag(1 + u) + 0.05 coupling (stable by Gershgorin), A_aa = -2 I, cost weights
 * 0.5 + u on the power states. Fails the calling cmocka test if allocation or analysis fails or
 * the model is not stable. */
void ng_test_model_random(ng_test_model *f, uint64_t seed);
void ng_test_model_free(ng_test_model *f);

/* Fills f with two differential states x0, x1 (subsystems s0, s1), both of cost weight 1 and
 * attackable, E = I: x0' = a x0 + v (unstable for a > 0) and x1' = -x1 + v. Fails the calling
 * cmocka test if allocation or analysis fails. Free with ng_test_model_free. */
void ng_test_model_scalar_pair(ng_test_model *f, double a);

/* Fills g (heap arrays, model NULL, free with ng_game_free) with n targets round-robin over N
 * subsystems (target j is state j, magnitude 1), all subsystems defended, K = min(K, n), budget
 * B in quanta of q, T = 5 s, and n_levels = B / q - (N - 1); the damage table is left NULL.
 * Fails the calling cmocka test on allocation failure. */
void ng_test_game_skeleton(ng_game *g, size_t n, size_t N, size_t K, long B, long q,
                           ng_impact impact);

/* ng_test_game_skeleton with q = 1, separable impact and a heap copy of the caller's damage rows
 * (n x n_levels, n_levels = B - (N - 1)). Fails the calling cmocka test on allocation failure. */
void ng_test_game_of_table(ng_game *g, size_t n, size_t N, size_t K, long B, const double *damage);

/* ng_test_game_skeleton with q = 1 and a separable table drawn from seed (ng_test_lcg_uniform):
 * D_j(l) = s_j w_j (1 - exp(-r_j T / (l + 1))), w_j = 0.2 + u, r_j = 0.3 + u per second, and for
 * NG_IMPACT_SIGNED a sign s_j = -1 with probability 0.3 (else 1). */
void ng_test_synthetic_game(ng_game *g, size_t n, size_t N, size_t K, long B, ng_impact impact,
                            uint64_t seed);

/* ng_fictplay_implicit on g with ng_fictplay_params_init's parameters but max_iterations and
 * payoff_scale, err initialised first: returns its code, s and st as it leaves them. */
int ng_test_fictplay_implicit(const ng_game *g, long max_iterations, double payoff_scale,
                              ng_solution *s, ng_fictplay_stats *st, ng_error *err);

#define NG_TEST_TABLE_MAX_TARGETS 48
#define NG_TEST_TABLE_MAX_SUBSYSTEMS 16
#define NG_TEST_TABLE_MAX_LEVELS 64

/* A game with only the fields the oracles and solvers read (model, target_state and magnitude
 * NULL), its arrays inside the struct. */
typedef struct ng_test_table_game {
  ng_game g;
  size_t sub[NG_TEST_TABLE_MAX_TARGETS];
  bool defended[NG_TEST_TABLE_MAX_SUBSYSTEMS];
  double damage[NG_TEST_TABLE_MAX_TARGETS * NG_TEST_TABLE_MAX_LEVELS];
} ng_test_table_game;

/* How ng_test_table_game_make draws a table game. */
typedef struct ng_test_table_recipe {
  double rate_lo_per_s, rate_span_per_s; /* b_j = rate_lo + rate_span u */
  /* targets j >= N on a random subsystem (one draw each, before the table); else j mod N */
  bool random_subsystems;
} ng_test_table_recipe;

/* Fills f with n targets over N subsystems (all defended), K = min(K, n), budget B in quanta of
 * q, T = 5 s, n_levels = (B - (N - 1) q) / q, drawing from *rng (ng_test_xorshift_uniform) per
 * target a = 0.5 + 2 u and b per the recipe, then the table: signed_table, 2 u - 1 per entry
 * (either sign, no order); else a (1 - exp(-b T / m)) at m = (l + 1) q. Fails the calling cmocka
 * test if the sizes exceed the NG_TEST_TABLE_MAX_* arrays. */
void ng_test_table_game_make(ng_test_table_game *f, uint64_t *rng,
                             const ng_test_table_recipe *recipe, size_t n, size_t N, long B, long q,
                             size_t K, bool signed_table);

#endif
