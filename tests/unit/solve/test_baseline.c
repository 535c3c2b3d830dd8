/* test_baseline.c: equal allocation and restricted games on a random stable descriptor system. */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cmocka.h>

#include "fixtures.h"
#include "game/enumerate.h"
#include "game/game.h"
#include "model/damage.h"
#include "model/descriptor.h"
#include "model/model.h"
#include "solve/baseline.h"
#include "solve/solve.h"

static void solve_exact(const ng_game *g, ng_solution *s) {
  ng_solver_params p;
  ng_solver_params_init(&p);
  ng_error err;
  ng_error_init(&err);
  assert_int_equal(ng_solve(g, &p, s, &err), NG_OK);
  assert_true(s->exact);
}

static void test_equal_allocation_best_response_beats_equilibrium_mixture(void **state) {
  (void)state;
  ng_test_model f;
  ng_test_model_random(&f, 7);
  ng_game_params gp;
  ng_game_params_init(&gp); /* K = 5, B = 12, 6 subsystems: equal allocation m = 2 is legal */
  ng_game g;
  ng_error err;
  ng_error_init(&err);
  assert_int_equal(ng_game_init(&g, &f.m, &gp, &err), NG_OK);
  ng_solution s;
  solve_exact(&g, &s);
  ng_equal_baseline b;
  assert_int_equal(ng_baseline_equal(&g, &s, &b, &err), NG_OK);
  assert_true(b.vs_best_response >= b.vs_equilibrium - 1e-12);
  /* Equal allocation is one defender strategy: the attacker gets at least the value there. */
  assert_true(b.vs_best_response >= s.value * (1.0 - 1e-9));
  /* m = 2 everywhere: the same numbers from the game's own table and ng_game_payoff. */
  long alloc[6] = {2, 2, 2, 2, 2, 2};
  double v;
  assert_int_equal(ng_game_payoff(&g, b.best_response, b.best_response_size, alloc, &v, &err),
                   NG_OK);
  assert_true(fabs(v - b.vs_best_response) <= 1e-9 * v);
  double mix = 0.0;
  for (size_t a = 0; a < s.n_attacks; a++) {
    assert_int_equal(ng_game_payoff(&g, s.attack_set + a * s.K, s.attack_size[a], alloc, &v, &err),
                     NG_OK);
    mix += s.attack_prob[a] * v;
  }
  assert_true(fabs(mix - b.vs_equilibrium) <= 1e-9 * mix);
  /* The best response is the best over every attack set against m = 2. */
  ng_attack_list rows;
  assert_int_equal(ng_enumerate_attacks(&g, &rows, &err), NG_OK);
  double best = 0.0;
  for (size_t r = 0; r < rows.n; r++) {
    assert_int_equal(ng_game_payoff(&g, rows.set + r * rows.K, rows.size[r], alloc, &v, &err),
                     NG_OK);
    best = fmax(best, v);
  }
  assert_true(fabs(best - b.vs_best_response) <= 1e-12 * best);
  ng_attack_list_free(&rows);
  ng_solution_free(&s);
  ng_game_free(&g);
  ng_test_model_free(&f);
}

static void test_unrounded_equal_allocation_lies_between_neighbouring_levels(void **state) {
  (void)state;
  ng_test_model f;
  ng_test_model_random(&f, 8);
  ng_game_params gp;
  ng_game_params_init(&gp);
  gp.connections = 9; /* m = 1.5 per subsystem: tau = 10/3 s, between m = 1 and m = 2 */
  ng_game g;
  ng_error err;
  ng_error_init(&err);
  assert_int_equal(ng_game_init(&g, &f.m, &gp, &err), NG_OK);
  ng_solution s;
  solve_exact(&g, &s);
  ng_equal_baseline b;
  assert_int_equal(ng_baseline_equal(&g, &s, &b, &err), NG_OK);
  /* D_j(tau) grows with tau (separable: an integral of a non-negative function), so the best
   * response at m = 1.5 is bracketed by the top-K sums of the tables at m = 2 and m = 1. */
  double hi[12], lo[12];
  for (size_t j = 0; j < g.n_targets; j++) {
    hi[j] = g.damage[j * g.n_levels + 0];
    lo[j] = g.damage[j * g.n_levels + 1];
  }
  double top_hi = 0.0, top_lo = 0.0;
  for (size_t k = 0; k < g.K; k++) {
    size_t bh = 0, bl = 0;
    for (size_t j = 1; j < g.n_targets; j++) {
      bh = hi[j] > hi[bh] ? j : bh;
      bl = lo[j] > lo[bl] ? j : bl;
    }
    top_hi += hi[bh];
    top_lo += lo[bl];
    hi[bh] = lo[bl] = -1.0;
  }
  assert_true(b.vs_best_response > top_lo && b.vs_best_response < top_hi);
  assert_int_equal(b.best_response_size, g.K);
  ng_solution_free(&s);
  ng_game_free(&g);
  ng_test_model_free(&f);
}

static void test_restricted_games_bound_the_full_value(void **state) {
  (void)state;
  ng_test_model f;
  ng_test_model_random(&f, 9);
  ng_game_params gp;
  ng_game_params_init(&gp);
  ng_game g;
  ng_error err;
  ng_error_init(&err);
  assert_int_equal(ng_game_init(&g, &f.m, &gp, &err), NG_OK);
  ng_solution s;
  solve_exact(&g, &s);
  ng_solver_params sp;
  ng_solver_params_init(&sp);
  double v_def, v_att;
  bool ex_def, ex_att;
  assert_int_equal(
      ng_baseline_restricted(&f.m, &gp, NG_RESTRICT_DEFEND_POWER_ONLY, &sp, &v_def, &ex_def, &err),
      NG_OK);
  assert_int_equal(
      ng_baseline_restricted(&f.m, &gp, NG_RESTRICT_ATTACK_POWER_ONLY, &sp, &v_att, &ex_att, &err),
      NG_OK);
  assert_true(ex_def && ex_att);
  /* A defender that guards less concedes more; an attacker with fewer targets gets less. */
  assert_true(v_def >= s.value * (1.0 - 1e-9));
  assert_true(v_att <= s.value * (1.0 + 1e-9));
  assert_true(v_att > 0.0);
  ng_solution_free(&s);
  ng_game_free(&g);
  ng_test_model_free(&f);
}

/* The restricted game taken from the full game's table has exactly the value of the restricted
 * game rebuilt from the model (separable and signed impacts, both restrictions). */
static void test_restricted_game_from_full_game_equals_rebuilt_restricted_game(void **state) {
  (void)state;
  ng_test_model f;
  ng_test_model_random(&f, 11);
  for (int impact = NG_IMPACT_SEPARABLE; impact <= NG_IMPACT_SIGNED; impact++) {
    ng_game_params gp;
    ng_game_params_init(&gp);
    gp.impact = (ng_impact)impact;
    ng_game g;
    ng_error err;
    ng_error_init(&err);
    assert_int_equal(ng_game_init(&g, &f.m, &gp, &err), NG_OK);
    ng_solver_params sp;
    ng_solver_params_init(&sp);
    for (int r = NG_RESTRICT_DEFEND_POWER_ONLY; r <= NG_RESTRICT_ATTACK_POWER_ONLY; r++) {
      double v_old, v_new;
      bool ex_old, ex_new;
      assert_int_equal(
          ng_baseline_restricted(&f.m, &gp, (ng_restriction)r, &sp, &v_old, &ex_old, &err), NG_OK);
      assert_int_equal(
          ng_baseline_restricted_game(&g, (ng_restriction)r, &sp, &v_new, &ex_new, &err), NG_OK);
      assert_true(ex_old && ex_new);
      assert_true(fabs(v_new - v_old) <= 1e-12 * fabs(v_old));
      assert_true(v_old > 0.0);
    }
    ng_game_free(&g);
  }
  ng_test_model_free(&f);
}

/* The game's table holds the equal allocation's damages (tau = T N / B, here between two levels:
 * B = 15 over 6 subsystems); they equal a separate table at that tau to 1e-12, and so do the
 * baseline's values. */
static void test_equal_allocation_damages_from_game_table_equal_separate_table(void **state) {
  (void)state;
  ng_test_model f;
  ng_test_model_random(&f, 13);
  ng_game_params gp;
  ng_game_params_init(&gp);
  gp.connections = 15;
  ng_game g;
  ng_error err;
  ng_error_init(&err);
  assert_int_equal(ng_game_init(&g, &f.m, &gp, &err), NG_OK);
  assert_non_null(g.equal_damage);
  double tau = 5.0 * 6.0 / 15.0, sep[12];
  assert_int_equal(g.n_targets, 12);
  assert_int_equal(ng_damage_table(&f.m, NG_IMPACT_SEPARABLE, g.target_state, g.magnitude, 12, &tau,
                                   1, sep, &err),
                   NG_OK);
  for (size_t j = 0; j < 12; j++)
    assert_true(fabs(g.equal_damage[j] - sep[j]) <= 1e-12 * fabs(sep[j]));
  ng_solution s;
  solve_exact(&g, &s);
  ng_equal_baseline from_table, separate;
  assert_int_equal(ng_baseline_equal(&g, &s, &from_table, &err), NG_OK);
  double *kept = g.equal_damage;
  g.equal_damage = NULL; /* as in a game built by hand: the baseline evaluates its own table */
  assert_int_equal(ng_baseline_equal(&g, &s, &separate, &err), NG_OK);
  g.equal_damage = kept;
  assert_true(fabs(from_table.vs_equilibrium - separate.vs_equilibrium) <=
              1e-12 * separate.vs_equilibrium);
  assert_true(fabs(from_table.vs_best_response - separate.vs_best_response) <=
              1e-12 * separate.vs_best_response);
  assert_int_equal(from_table.best_response_size, separate.best_response_size);
  ng_solution_free(&s);
  ng_game_free(&g);
  ng_test_model_free(&f);
}

static void test_joint_equal_allocation_best_response_is_the_enumerated_maximum(void **state) {
  (void)state;
  ng_test_model f;
  ng_test_model_random(&f, 10);
  ng_game_params gp;
  ng_game_params_init(&gp);
  gp.impact = NG_IMPACT_JOINT;
  gp.max_attacked = 2;
  ng_game g;
  ng_error err;
  ng_error_init(&err);
  assert_int_equal(ng_game_init(&g, &f.m, &gp, &err), NG_OK);
  /* A one-strategy "solution" is enough for the baseline: the attacker plays {0, 3}. */
  ng_solution s;
  assert_int_equal(ng_solution_alloc(&s, g.K, 1, g.n_targets, g.n_subsystems, 1), NG_OK);
  s.attack_size[0] = 2;
  s.attack_set[0] = 0;
  s.attack_set[1] = 3;
  s.attack_prob[0] = 1.0;
  for (size_t i = 0; i < g.n_subsystems; i++)
    s.alloc[i] = 2;
  s.alloc_prob[0] = 1.0;
  ng_equal_baseline b;
  assert_int_equal(ng_baseline_equal(&g, &s, &b, &err), NG_OK);
  long alloc[6] = {2, 2, 2, 2, 2, 2};
  double v;
  size_t set[2] = {0, 3};
  assert_int_equal(ng_game_payoff(&g, set, 2, alloc, &v, &err), NG_OK);
  assert_true(fabs(v - b.vs_equilibrium) <= 1e-12 * v);
  ng_attack_list rows;
  assert_int_equal(ng_enumerate_attacks(&g, &rows, &err), NG_OK);
  double best = 0.0;
  for (size_t r = 0; r < rows.n; r++) {
    assert_int_equal(ng_game_payoff(&g, rows.set + r * rows.K, rows.size[r], alloc, &v, &err),
                     NG_OK);
    best = fmax(best, v);
  }
  assert_true(fabs(best - b.vs_best_response) <= 1e-12 * best);
  assert_true(b.vs_best_response >= b.vs_equilibrium);
  ng_attack_list_free(&rows);
  ng_solution_free(&s);
  ng_game_free(&g);
  ng_test_model_free(&f);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_equal_allocation_best_response_beats_equilibrium_mixture),
      cmocka_unit_test(test_unrounded_equal_allocation_lies_between_neighbouring_levels),
      cmocka_unit_test(test_restricted_games_bound_the_full_value),
      cmocka_unit_test(test_restricted_game_from_full_game_equals_rebuilt_restricted_game),
      cmocka_unit_test(test_equal_allocation_damages_from_game_table_equal_separate_table),
      cmocka_unit_test(test_joint_equal_allocation_best_response_is_the_enumerated_maximum),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
