/* test_review_core.c: regressions for the defects found reviewing core/ (certificates, overflow).
 */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cmocka.h>

#include "base/clock.h"
#include "fixtures.h"
#include "game/enumerate.h"
#include "game/game.h"
#include "model/damage.h"
#include "model/descriptor.h"
#include "model/model.h"
#include "solve/compact.h"
#include "solve/fictplay.h"
#include "solve/gap.h"
#include "solve/solve.h"

/* A hand-built separable game without a model: n targets, target j in subsystem j % N, all
 * subsystems defended, q = 1, K as given, damage rows from the caller (n x n_levels). */
static void hand_game(ng_game *g, size_t n, size_t N, size_t K, long B, const double *damage) {
  ng_test_game_skeleton(g, n, N, K, B, 1, NG_IMPACT_SEPARABLE);
  g->damage = calloc(n * g->n_levels, sizeof *g->damage);
  assert_non_null(g->damage);
  memcpy(g->damage, damage, n * g->n_levels * sizeof *damage);
}

/* Two differential states, one per subsystem, both weighted and attackable: x0' = a x0 + v
 * (unstable for a > 0), x1' = -x1 + v. */
typedef struct scalar_fixture {
  ng_descriptor d;
  ng_model m;
} scalar_fixture;

static void scalar_model(scalar_fixture *f, double a) {
  ng_error err;
  ng_error_init(&err);
  assert_int_equal(ng_descriptor_alloc(&f->d, 2, 2, &err), NG_OK);
  for (size_t i = 0; i < 2; i++) {
    snprintf(f->d.states[i].name, NG_NAME_MAX, "x%zu", i);
    snprintf(f->d.subsystems[i].name, NG_NAME_MAX, "s%zu", i);
    f->d.states[i].subsystem = i;
    f->d.states[i].cost_weight = 1.0;
    f->d.states[i].attackable = true;
    f->d.E[i] = 1.0;
  }
  f->d.A[0] = a;
  f->d.A[3] = -1.0;
  assert_int_equal(ng_model_init(&f->m, &f->d, &err), NG_OK);
}

static void scalar_free(scalar_fixture *f) {
  ng_model_free(&f->m);
  ng_descriptor_free(&f->d);
}

/* NaN or infinite bounds can never certify: the gap of such bounds was 0 (NaN fails every
 * comparison, and x / inf = 0), which made the answer `exact`. */
static void test_gap_of_nan_or_infinite_bounds_is_not_exact(void **state) {
  (void)state;
  assert_false(ng_gap_relative(NAN, 1.0, 1.0) <= NG_EXACT_GAP);
  assert_false(ng_gap_relative(0.0, NAN, 1.0) <= NG_EXACT_GAP);
  assert_false(ng_gap_relative(1.0, INFINITY, 1.0) <= NG_EXACT_GAP);
  assert_false(ng_gap_relative(-INFINITY, 1.0, 1.0) <= NG_EXACT_GAP);
  assert_false(ng_gap_relative(INFINITY, INFINITY, 0.0) <= NG_EXACT_GAP);
  /* an overflowed payoff scale floors nothing: the plain relative gap is kept */
  assert_true(fabs(ng_gap_relative(0.5, 1.0, INFINITY) - 0.5) <= 1e-15);
  assert_false(ng_gap_relative(0.5, 1.0, NAN) <= NG_EXACT_GAP);
  /* finite bounds keep their meaning (core/gap.h) */
  double up = 1.0 + 1e-12;
  assert_true(fabs(ng_gap_relative(1.0, up, 1.0) - (up - 1.0) / up) <= 1e-15 * 1e-12);
  assert_true(ng_gap_relative(0.0, 1e-16, 1.0) <= NG_EXACT_GAP);
  assert_true(ng_gap_relative(2.0, 1.0, 1.0) == 0.0);
}

/* Damages of 1e308 make the payoff scale K max|D| overflow to inf: the certificate of a mixture
 * pair far from equilibrium (upper about 1e308, lower 0.5) was called exact. */
static void test_overflowed_payoff_scale_does_not_certify_a_wrong_answer(void **state) {
  (void)state;
  const double damage[] = {1e308, 1e307, 1.0, 0.5}; /* 2 targets x 2 levels */
  ng_game g;
  hand_game(&g, 2, 2, 2, 3, damage);
  assert_true(isinf(ng_game_payoff_scale(&g)));
  ng_solution s;
  assert_int_equal(ng_solution_alloc(&s, 2, 1, 2, 2, 1), NG_OK);
  s.attack_size[0] = 1; /* the attacker always hits target 1 */
  s.attack_set[0] = 1;
  s.attack_prob[0] = 1.0;
  s.alloc[0] = 1; /* the defender always guards subsystem 1 */
  s.alloc[1] = 2;
  s.alloc_prob[0] = 1.0;
  ng_error err;
  ng_error_init(&err);
  assert_int_equal(ng_solution_certify(&g, &s, &err), NG_OK);
  /* independent: best attack on (1, 2) is both targets, 1e308 + 0.5; best defence against
   * target 1 alone gives it 2 connections, 0.5 */
  assert_true(s.upper == 1e308);
  assert_true(s.lower == 0.5);
  assert_false(s.exact);
  assert_true(s.gap > 0.99);
  ng_solution_free(&s);
  ng_game_free(&g);
}

/* A table with NaN entries, as an unstable model over a long window produced: the attacker never
 * attacks a NaN target and the defender's cost ignores it, so both bounds were 0 and every method
 * (compact-lp via its fallback) answered value 0 as exact. Such a table is now refused by every
 * solver, before any fallback, at /window_s. */
static void test_nan_damage_never_yields_an_exact_answer(void **state) {
  (void)state;
  const double damage[] = {NAN, NAN, 1.0, NAN, NAN, 2.0}; /* 2 targets x 3 levels */
  ng_game g;
  hand_game(&g, 2, 2, 1, 4, damage);
  for (int m = NG_METHOD_AUTO; m <= NG_METHOD_FICTITIOUS_PLAY; m++) {
    ng_solver_params p;
    ng_solver_params_init(&p);
    p.method = (ng_method)m;
    p.max_iterations = 50;
    ng_solution s;
    ng_error err;
    ng_error_init(&err);
    assert_int_equal(ng_solve(&g, &p, &s, &err), NG_ETOOBIG);
    assert_string_equal(err.pointer, "/window_s");
    assert_int_equal(s.n_attacks, 0);
    assert_false(s.exact);
  }
  ng_fictplay_params fp;
  ng_fictplay_params_init(&fp);
  fp.max_iterations = 50;
  fp.payoff_scale = 2.0;
  ng_fictplay_stats st;
  ng_solution s;
  ng_error err;
  ng_error_init(&err);
  assert_int_equal(ng_fictplay_implicit(&g, &fp, &s, &st, &err), NG_ETOOBIG);
  assert_false(st.converged);
  ng_game_free(&g);
}

/* A defender oracle that fails returns NaN (out of memory for its work arrays; here, without
 * exhausting memory, a table with no allocation level, which it refuses the same way). Fictitious
 * play took the NaN bound as a converged run and the certificate as bounds; both must fail. */
static void test_defender_oracle_failure_is_an_error_in_fictitious_play(void **state) {
  (void)state;
  const double damage[] = {1.0};
  ng_game g;
  hand_game(&g, 1, 1, 1, 1, damage);
  g.n_levels = 0;
  ng_fictplay_params fp;
  ng_fictplay_params_init(&fp);
  fp.max_iterations = 5;
  fp.payoff_scale = 1.0;
  ng_solution s;
  ng_fictplay_stats st;
  ng_error err;
  ng_error_init(&err);
  assert_int_equal(ng_fictplay_implicit(&g, &fp, &s, &st, &err), NG_ENOMEM);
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

/* An unstable model over a long window: e^{t} overflows double precision. The damage table held
 * NaN and the game was built; the solve then reported value 0 as exact. Now the table, the joint
 * damage and the game refuse it at /window_s. */
static void test_overflowing_damage_is_refused_at_window_s(void **state) {
  (void)state;
  scalar_fixture f;
  scalar_model(&f, 1.0);
  assert_false(f.m.stable);
  ng_error err;
  ng_error_init(&err);
  ng_game_params gp;
  ng_game_params_init(&gp);
  gp.window_s = 2000.0;
  gp.max_attacked = 1;
  gp.connections = 4;
  ng_game g;
  assert_int_equal(ng_game_init(&g, &f.m, &gp, &err), NG_ETOOBIG);
  assert_string_equal(err.pointer, "/window_s");
  assert_non_null(strstr(err.message, "window_s"));
  assert_null(g.damage);

  size_t st = 0;
  double mag = 1.0, tau = 2000.0, out = 0.0;
  ng_error_init(&err);
  assert_int_equal(ng_damage_table(&f.m, NG_IMPACT_SEPARABLE, &st, &mag, 1, &tau, 1, &out, &err),
                   NG_ETOOBIG);
  /* relative to the table's arguments: the detection time that overflowed (ng_game_init, which
   * chose it, reports its window) */
  assert_int_equal(err.base, NG_BASE_INPUT);
  assert_string_equal(err.pointer, "/taus_s/0");
  ng_error_init(&err);
  assert_int_equal(ng_damage_table(&f.m, NG_IMPACT_SIGNED, &st, &mag, 1, &tau, 1, &out, &err),
                   NG_ETOOBIG);
  ng_error_init(&err);
  assert_int_equal(ng_damage_joint(&f.m, &st, &mag, &tau, 1, 2000.0, &out, &err), NG_ETOOBIG);
  assert_string_equal(err.pointer, "/window_s");
  assert_true(out == 0.0);

  /* a 1e308-sized table whose payoff scale K max|D| overflows is refused as well: e^{709.5} */
  gp.window_s = 709.5;
  gp.max_attacked = 2;
  ng_error_init(&err);
  assert_int_equal(ng_game_init(&g, &f.m, &gp, &err), NG_ETOOBIG);
  assert_string_equal(err.pointer, "/window_s");

  /* the same unstable model over a short window is fine and exact: closed form of x' = x + 1,
   * D(tau) = (e^tau - 1) - tau, and of x' = -x + 1, D(tau) = tau - (1 - e^-tau) */
  gp.window_s = 5.0;
  gp.max_attacked = 1;
  ng_error_init(&err);
  assert_int_equal(ng_game_init(&g, &f.m, &gp, &err), NG_OK);
  for (size_t l = 0; l < g.n_levels; l++) {
    double t = 5.0 / (double)(l + 1);
    double d0 = expm1(t) - t, d1 = t - (1.0 - exp(-t));
    assert_true(fabs(g.damage[l] - d0) <= 1e-9 * d0);
    assert_true(fabs(g.damage[g.n_levels + l] - d1) <= 1e-9 * d1);
  }
  ng_game_free(&g);
  scalar_free(&f);
}

/* Deterministic uniform [0, 1) from a 64-bit LCG. */
static double uniform(uint64_t *s) {
  *s = *s * 6364136223846793005ull + 1442695040888963407ull;
  return (double)(*s >> 11) / 9007199254740992.0;
}

/* Every solver's value lies in its certified bracket [lower, upper]. It did not: the compact
 * LP's objective and the matrix LP's value (clamped to bounds from its own, unrenormalised
 * mixtures) sat a few ulps above upper on about a quarter of paper-sized games (12 targets,
 * 6 subsystems, K = 5, B = 12; damages w (1 - e^{-r tau})). */
static void test_value_lies_within_its_certificate(void **state) {
  (void)state;
  enum { n = 12, N = 6, L = 7 };
  for (uint64_t seed = 1; seed <= 20; seed++) {
    uint64_t st = seed;
    double damage[n * L];
    for (size_t j = 0; j < n; j++) {
      double w = 0.2 + uniform(&st), r = 0.3 + uniform(&st);
      for (size_t l = 0; l < L; l++)
        damage[j * L + l] = w * (1.0 - exp(-r * 5.0 / (double)(l + 1)));
    }
    ng_game g;
    hand_game(&g, n, N, 5, 12, damage);
    for (int m = NG_METHOD_MATRIX_LP; m <= NG_METHOD_FICTITIOUS_PLAY; m++) {
      ng_solver_params p;
      ng_solver_params_init(&p);
      p.method = (ng_method)m;
      p.max_iterations = 2000;
      ng_solution s;
      ng_error err;
      ng_error_init(&err);
      assert_int_equal(ng_solve(&g, &p, &s, &err), NG_OK);
      assert_true(s.lower <= s.value && s.value <= s.upper);
      if (m != NG_METHOD_FICTITIOUS_PLAY)
        assert_true(s.exact);
      ng_solution_free(&s);
    }
    ng_game_free(&g);
  }
}

/* ng_compact_solve honours ng_solver_params.deadline_s as ng_solve does (it read only
 * time_limit_s, so a caller's request deadline was ignored): a past deadline times out. */
static void test_compact_solve_honours_the_request_deadline(void **state) {
  (void)state;
  const double damage[] = {3.0, 2.0, 1.0, 4.0, 2.5, 1.5}; /* 2 targets x 3 levels */
  ng_game g;
  hand_game(&g, 2, 2, 1, 4, damage);
  ng_solver_params p;
  ng_solver_params_init(&p);
  p.deadline_s = ng_clock_s() - 1.0;
  ng_solution s;
  ng_error err;
  ng_error_init(&err);
  assert_int_equal(ng_compact_solve(&g, &p, &s, &err), NG_ETIMEOUT);
  assert_int_equal(err.base, NG_BASE_DEADLINE);
  assert_string_equal(err.pointer, "");
  assert_int_equal(s.n_attacks, 0);
  /* a generous deadline changes nothing: the value equals the matrix LP's */
  p.deadline_s = ng_clock_s() + 3600.0;
  ng_error_init(&err);
  assert_int_equal(ng_compact_solve(&g, &p, &s, &err), NG_OK);
  ng_solver_params pm;
  ng_solver_params_init(&pm);
  pm.method = NG_METHOD_MATRIX_LP;
  ng_solution sm;
  assert_int_equal(ng_solve(&g, &pm, &sm, &err), NG_OK);
  assert_true(sm.exact);
  assert_true(fabs(s.value - sm.value) <= 1e-12 * sm.value);
  ng_solution_free(&sm);
  ng_solution_free(&s);
  ng_game_free(&g);
}

/* core has one monotonic clock: ng_clock_s (core/clock.h); ng_damage_clock_s is the same one. */
static void test_core_has_one_clock(void **state) {
  (void)state;
  double a = ng_clock_s(), b = ng_damage_clock_s(), c = ng_clock_s();
  assert_true(a <= b && b <= c);
  assert_true(c - a < 1.0);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_gap_of_nan_or_infinite_bounds_is_not_exact),
      cmocka_unit_test(test_overflowed_payoff_scale_does_not_certify_a_wrong_answer),
      cmocka_unit_test(test_nan_damage_never_yields_an_exact_answer),
      cmocka_unit_test(test_defender_oracle_failure_is_an_error_in_fictitious_play),
      cmocka_unit_test(test_overflowing_damage_is_refused_at_window_s),
      cmocka_unit_test(test_value_lies_within_its_certificate),
      cmocka_unit_test(test_compact_solve_honours_the_request_deadline),
      cmocka_unit_test(test_core_has_one_clock),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
