/* test_fictplay.c: fictitious play brackets the LP value, narrows, and certifies what it returns.
 */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include <cmocka.h>

#include "fixtures.h"
#include "game/enumerate.h"
#include "game/game.h"
#include "solve/fictplay.h"
#include "solve/solve.h"

static double lp_value(const ng_game *g) {
  ng_solver_params p;
  ng_solver_params_init(&p);
  p.method = NG_METHOD_MATRIX_LP;
  ng_solution s;
  ng_error err;
  ng_error_init(&err);
  assert_int_equal(ng_solve(g, &p, &s, &err), NG_OK);
  assert_true(s.exact);
  double v = s.value;
  ng_solution_free(&s);
  return v;
}

static void test_implicit_bounds_bracket_lp_value_and_narrow(void **state) {
  (void)state;
  ng_game g;
  ng_test_synthetic_game(&g, 12, 6, 5, 12, NG_IMPACT_SEPARABLE, 3);
  double v = lp_value(&g), eps = 1e-12 * fabs(v);
  long iters[3] = {100, 1000, 10000};
  double gaps[3];
  for (int k = 0; k < 3; k++) {
    ng_fictplay_params p;
    ng_fictplay_params_init(&p);
    p.max_iterations = iters[k];
    p.tolerance = 0.0;
    ng_solution s;
    ng_fictplay_stats st;
    ng_error err;
    ng_error_init(&err);
    assert_int_equal(ng_fictplay_implicit(&g, &p, &s, &st, &err), NG_OK);
    assert_int_equal(st.iterations, iters[k]);
    assert_true(st.lower <= v + eps && v <= st.upper + eps);
    assert_true(st.best_lower <= v + eps && v <= st.best_upper + eps);
    assert_true(st.best_lower >= st.lower && st.best_upper <= st.upper);
    /* The returned mixtures are the ones the last round's bounds speak of. */
    assert_int_equal(ng_solution_certify(&g, &s, &err), NG_OK);
    assert_true(fabs(s.lower - st.lower) <= 1e-12 * fabs(v));
    assert_true(fabs(s.upper - st.upper) <= 1e-12 * fabs(v));
    /* Empirical frequencies: one play per side per round (the first round plays the openings). */
    double sum = 0.0;
    for (size_t a = 0; a < s.n_attacks; a++) {
      double plays = s.attack_prob[a] * (double)iters[k];
      assert_true(fabs(plays - round(plays)) < 1e-6);
      sum += s.attack_prob[a];
    }
    assert_true(fabs(sum - 1.0) < 1e-12);
    gaps[k] = st.best_upper - st.best_lower;
    ng_solution_free(&s);
  }
  assert_true(gaps[1] < gaps[0]);
  assert_true(gaps[2] < gaps[1]);
  ng_game_free(&g);
}

static void test_matrix_bounds_bracket_lp_value_and_narrow(void **state) {
  (void)state;
  ng_game g;
  ng_test_synthetic_game(&g, 9, 3, 3, 8, NG_IMPACT_SEPARABLE, 5);
  double v = lp_value(&g), eps = 1e-12 * fabs(v);
  ng_payoff_matrix pm;
  ng_error err;
  ng_error_init(&err);
  assert_int_equal(ng_payoff_matrix_build(&g, (size_t)64 << 20, 0.0, &pm, &err), NG_OK);
  double prev = INFINITY;
  for (long it = 100; it <= 10000; it *= 10) {
    ng_fictplay_params p;
    ng_fictplay_params_init(&p);
    p.max_iterations = it;
    p.tolerance = 0.0;
    ng_solution s;
    ng_fictplay_stats st;
    assert_int_equal(ng_fictplay_listed(&g, &pm, &p, &s, &st, &err), NG_OK);
    assert_true(st.lower <= v + eps && v <= st.upper + eps);
    assert_int_equal(ng_solution_certify(&g, &s, &err), NG_OK);
    assert_true(fabs(s.lower - st.lower) <= 1e-12 * fabs(v));
    assert_true(fabs(s.upper - st.upper) <= 1e-12 * fabs(v));
    assert_true(st.best_upper - st.best_lower < prev);
    prev = st.best_upper - st.best_lower;
    ng_solution_free(&s);
  }
  ng_payoff_matrix_free(&pm);
  ng_game_free(&g);
}

static void test_saddle_point_game_is_exact_by_fictitious_play(void **state) {
  (void)state;
  /* One subsystem and B = q: a single allocation, so the attacker's top-K set is a saddle point
   * and the value is the sum of the K largest damages. */
  ng_game g;
  ng_test_synthetic_game(&g, 7, 1, 3, 1, NG_IMPACT_SEPARABLE, 7);
  double d[7];
  for (size_t j = 0; j < 7; j++)
    d[j] = g.damage[j];
  double top = 0.0;
  for (int k = 0; k < 3; k++) {
    size_t best = 0;
    for (size_t j = 1; j < 7; j++)
      if (d[j] > d[best])
        best = j;
    top += d[best];
    d[best] = -1.0;
  }
  ng_solver_params p;
  ng_solver_params_init(&p);
  p.method = NG_METHOD_FICTITIOUS_PLAY;
  ng_solution s;
  ng_error err;
  ng_error_init(&err);
  assert_int_equal(ng_solve(&g, &p, &s, &err), NG_OK);
  assert_true(s.exact);
  assert_int_equal(s.method, NG_METHOD_FICTITIOUS_PLAY);
  assert_true(fabs(s.value - top) <= 1e-14);
  assert_int_equal(s.iterations, 1);
  ng_solution_free(&s);
  ng_game_free(&g);
}

static void test_fictitious_play_is_inexact_until_its_gap_meets_the_tolerance(void **state) {
  (void)state;
  ng_game g;
  ng_test_synthetic_game(&g, 12, 6, 5, 12, NG_IMPACT_SEPARABLE, 9);
  ng_solver_params p;
  ng_solver_params_init(&p);
  p.method = NG_METHOD_FICTITIOUS_PLAY;
  p.max_iterations = 200;
  ng_solution s;
  ng_error err;
  ng_error_init(&err);
  assert_int_equal(ng_solve(&g, &p, &s, &err), NG_OK);
  assert_false(s.exact);
  assert_true(s.gap > 1e-9);
  assert_int_equal(s.iterations, 200);
  assert_true(fabs(s.value - 0.5 * (s.lower + s.upper)) <= 1e-15 * fabs(s.value));
  ng_solution_free(&s);
  ng_game_free(&g);
}

static void test_time_limit_ends_the_run_with_an_answer(void **state) {
  (void)state;
  ng_game g;
  ng_test_synthetic_game(&g, 12, 6, 5, 12, NG_IMPACT_SEPARABLE, 11);
  ng_fictplay_params p;
  ng_fictplay_params_init(&p);
  p.max_iterations = 1000000000;
  p.tolerance = 0.0;
  p.time_limit_s = 0.01;
  ng_solution s;
  ng_fictplay_stats st;
  ng_error err;
  ng_error_init(&err);
  assert_int_equal(ng_fictplay_implicit(&g, &p, &s, &st, &err), NG_OK);
  assert_true(st.timed_out);
  assert_false(st.converged);
  assert_true(st.iterations > 0 && st.iterations < p.max_iterations);
  assert_true(s.n_attacks > 0 && s.n_allocs > 0);
  ng_solution_free(&s);
  ng_game_free(&g);
}

/* A defender oracle that fails returns NaN (out of memory for its work arrays; here, without
 * exhausting memory, a table with no allocation level, which it refuses the same way). Fictitious
 * play took the NaN bound as a converged run and the certificate as bounds; both must fail. */
static void test_defender_oracle_failure_is_an_error_in_fictitious_play(void **state) {
  (void)state;
  const double damage[] = {1.0};
  ng_game g;
  ng_test_game_of_table(&g, 1, 1, 1, 1, damage);
  g.n_levels = 0;
  ng_solution s;
  ng_fictplay_stats st;
  ng_error err;
  assert_int_equal(ng_test_fictplay_implicit(&g, 5, 1.0, &s, &st, &err), NG_ENOMEM);
  assert_false(st.converged);
  assert_int_equal(s.n_attacks, 0);
  assert_int_equal(ng_solution_alloc(&s, 1, 1, 1, 1, 1), NG_OK);
  s.attack_size[0] = 1;
  s.attack_prob[0] = 1.0;
  s.alloc[0] = 1;
  s.alloc_prob[0] = 1.0;
  ng_error_init(&err);
  assert_int_equal(ng_solution_certify(&g, &s, &err), NG_ENOMEM);
  assert_false(s.exact);
  ng_solution_free(&s);
  ng_game_free(&g);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_implicit_bounds_bracket_lp_value_and_narrow),
      cmocka_unit_test(test_matrix_bounds_bracket_lp_value_and_narrow),
      cmocka_unit_test(test_saddle_point_game_is_exact_by_fictitious_play),
      cmocka_unit_test(test_fictitious_play_is_inexact_until_its_gap_meets_the_tolerance),
      cmocka_unit_test(test_time_limit_ends_the_run_with_an_answer),
      cmocka_unit_test(test_defender_oracle_failure_is_an_error_in_fictitious_play),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
