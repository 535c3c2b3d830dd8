/* test_solve.c: ng_solve's methods agree, every answer certifies, errors and fallback behave. */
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
#include "model/descriptor.h"
#include "model/model.h"
#include "solve/baseline.h"
#include "solve/fictplay.h"
#include "solve/solve.h"

static double rel_diff(double a, double b) {
  return fabs(a - b) / fmax(fmax(fabs(a), fabs(b)), 1e-300);
}

/* Independent certificate from the full payoff matrix: upper = max_r (P p_def)_r, lower =
 * min_c (p_att^T P)_c, mixtures matched to rows/columns by ng_game_payoff sums. */
static void matrix_certificate(const ng_game *g, const ng_solution *s, double *lower,
                               double *upper) {
  ng_payoff_matrix pm;
  ng_error err;
  ng_error_init(&err);
  assert_int_equal(ng_payoff_matrix_build(g, (size_t)512 << 20, 0.0, &pm, &err), NG_OK);
  size_t R = pm.rows.n, C = pm.cols.n, N = g->n_subsystems;
  *upper = -INFINITY;
  *lower = INFINITY;
  for (size_t r = 0; r < R; r++) {
    double v = 0.0;
    for (size_t b = 0; b < s->n_allocs; b++) {
      double x;
      assert_int_equal(ng_game_payoff(g, pm.rows.set + r * pm.rows.K, pm.rows.size[r],
                                      s->alloc + b * N, &x, &err),
                       NG_OK);
      v += s->alloc_prob[b] * x;
    }
    *upper = fmax(*upper, v);
  }
  for (size_t c = 0; c < C; c++) {
    double v = 0.0;
    for (size_t a = 0; a < s->n_attacks; a++) {
      double x;
      assert_int_equal(ng_game_payoff(g, s->attack_set + a * s->K, s->attack_size[a],
                                      pm.cols.alloc + c * N, &x, &err),
                       NG_OK);
      v += s->attack_prob[a] * x;
    }
    *lower = fmin(*lower, v);
  }
  ng_payoff_matrix_free(&pm);
}

/* The structural promises of every answer: probabilities positive and summing to 1, strategies
 * legal, marginals and expected connections consistent. */
static void check_solution_shape(const ng_game *g, const ng_solution *s) {
  double sa = 0.0, sd = 0.0, ksum = 0.0;
  for (size_t a = 0; a < s->n_attacks; a++) {
    assert_true(s->attack_prob[a] > 0.0);
    assert_true(s->attack_size[a] <= g->K);
    sa += s->attack_prob[a];
    ksum += s->attack_prob[a] * (double)s->attack_size[a];
  }
  double msum = 0.0;
  for (size_t j = 0; j < g->n_targets; j++) {
    assert_true(s->marginal[j] >= -1e-12 && s->marginal[j] <= 1.0 + 1e-12);
    msum += s->marginal[j];
  }
  assert_true(fabs(msum - ksum) < 1e-9);
  double conn[64] = {0};
  for (size_t b = 0; b < s->n_allocs; b++) {
    assert_true(s->alloc_prob[b] > 0.0);
    sd += s->alloc_prob[b];
    long used = 0;
    for (size_t i = 0; i < g->n_subsystems; i++) {
      long m = s->alloc[b * g->n_subsystems + i];
      assert_true(m >= g->q && m % g->q == 0);
      used += m;
      conn[i] += s->alloc_prob[b] * (double)m;
    }
    assert_true(used <= g->B);
  }
  for (size_t i = 0; i < g->n_subsystems; i++)
    assert_true(fabs(conn[i] - s->expected_connections[i]) < 1e-9);
  assert_true(fabs(sa - 1.0) < 1e-9);
  assert_true(fabs(sd - 1.0) < 1e-9);
}

static void solve_with(const ng_game *g, ng_method m, ng_solution *s) {
  ng_solver_params p;
  ng_solver_params_init(&p);
  p.method = m;
  ng_error err;
  ng_error_init(&err);
  int rc = ng_solve(g, &p, s, &err);
  if (rc != NG_OK)
    fail_msg("%s: %s (%s)", ng_method_name(m), err.message, err.pointer);
}

static void test_matrix_lp_equals_compact_lp_on_random_separable_games(void **state) {
  (void)state;
  for (uint64_t seed = 1; seed <= 6; seed++) {
    ng_game g;
    size_t n = 6 + (size_t)seed, N = 2 + (size_t)seed % 3, K = 1 + (size_t)seed % 4;
    ng_test_synthetic_game(&g, n, N, K, (long)(N + 5), NG_IMPACT_SEPARABLE, seed);
    ng_solution a, b;
    solve_with(&g, NG_METHOD_MATRIX_LP, &a);
    solve_with(&g, NG_METHOD_COMPACT_LP, &b);
    assert_true(a.exact && b.exact);
    assert_true(a.gap <= 1e-9 && b.gap <= 1e-9);
    assert_true(rel_diff(a.value, b.value) <= 1e-9);
    assert_true(rel_diff(a.lower, b.upper) <= 1e-9);
    assert_int_equal(a.method, NG_METHOD_MATRIX_LP);
    assert_int_equal(b.method, NG_METHOD_COMPACT_LP);
    check_solution_shape(&g, &a);
    check_solution_shape(&g, &b);
    ng_solution_free(&a);
    ng_solution_free(&b);
    ng_game_free(&g);
  }
}

static void test_matrix_lp_equals_compact_lp_on_signed_games(void **state) {
  (void)state;
  for (uint64_t seed = 11; seed <= 14; seed++) {
    ng_game g;
    ng_test_synthetic_game(&g, 9, 3, 3, 8, NG_IMPACT_SIGNED, seed);
    ng_solution a, b;
    solve_with(&g, NG_METHOD_MATRIX_LP, &a);
    solve_with(&g, NG_METHOD_COMPACT_LP, &b);
    assert_true(a.exact && b.exact);
    assert_true(rel_diff(a.value, b.value) <= 1e-9);
    /* A negative-damage target is never attacked at equilibrium. */
    for (size_t j = 0; j < g.n_targets; j++)
      if (g.damage[j * g.n_levels] < 0.0)
        assert_true(a.marginal[j] == 0.0 && b.marginal[j] < 1e-12);
    ng_solution_free(&a);
    ng_solution_free(&b);
    ng_game_free(&g);
  }
}

static void test_certificates_match_the_full_matrix(void **state) {
  (void)state;
  ng_game g;
  ng_test_synthetic_game(&g, 10, 4, 3, 9, NG_IMPACT_SEPARABLE, 21);
  for (int m = NG_METHOD_MATRIX_LP; m <= NG_METHOD_FICTITIOUS_PLAY; m++) {
    ng_solution s;
    solve_with(&g, (ng_method)m, &s);
    double lo, up;
    matrix_certificate(&g, &s, &lo, &up);
    assert_true(fabs(lo - s.lower) <= 1e-12 * fmax(1.0, fabs(lo)));
    assert_true(fabs(up - s.upper) <= 1e-12 * fmax(1.0, fabs(up)));
    assert_true(s.lower <= s.upper + 1e-12);
    assert_true(s.elapsed_ms > 0.0);
    ng_solution_free(&s);
  }
  ng_game_free(&g);
}

static void test_degenerate_game_with_duplicate_targets_certifies(void **state) {
  (void)state;
  ng_game g;
  ng_test_synthetic_game(&g, 8, 2, 2, 6, NG_IMPACT_SEPARABLE, 31);
  /* Targets 0, 2, 4 identical (subsystem 0); 1 and 3 identical (subsystem 1): many equilibria. */
  for (size_t l = 0; l < g.n_levels; l++) {
    g.damage[2 * g.n_levels + l] = g.damage[4 * g.n_levels + l] = g.damage[l];
    g.damage[3 * g.n_levels + l] = g.damage[1 * g.n_levels + l];
  }
  ng_solution a, b;
  solve_with(&g, NG_METHOD_MATRIX_LP, &a);
  solve_with(&g, NG_METHOD_COMPACT_LP, &b);
  assert_true(a.exact && b.exact);
  assert_true(rel_diff(a.value, b.value) <= 1e-9);
  check_solution_shape(&g, &a);
  ng_solution_free(&a);
  ng_solution_free(&b);
  ng_game_free(&g);
}

static void test_auto_uses_compact_for_separable(void **state) {
  (void)state;
  ng_game g;
  ng_test_synthetic_game(&g, 8, 3, 2, 7, NG_IMPACT_SEPARABLE, 41);
  ng_solution s;
  solve_with(&g, NG_METHOD_AUTO, &s);
  assert_int_equal(s.method, NG_METHOD_COMPACT_LP);
  assert_true(s.exact);
  assert_false(s.fallback);
  ng_solution_free(&s);
  ng_game_free(&g);
}

static void test_errors_name_the_field_and_the_alternative(void **state) {
  (void)state;
  ng_game g;
  ng_test_synthetic_game(&g, 12, 6, 5, 12, NG_IMPACT_SEPARABLE, 51);
  ng_solver_params p;
  ng_solution s;
  ng_error err;

  ng_solver_params_init(&p);
  p.method = NG_METHOD_MATRIX_LP;
  p.matrix_limit_bytes = 1 << 20; /* the paper-sized matrix needs ~12 MiB */
  ng_error_init(&err);
  assert_int_equal(ng_solve(&g, &p, &s, &err), NG_ETOOBIG);
  assert_int_equal(err.base, NG_BASE_SOLVER);
  assert_string_equal(err.pointer, "/method");
  assert_non_null(strstr(err.message, "compact-lp"));
  assert_null(s.attack_prob);

  ng_solver_params_init(&p);
  p.time_limit_s = 1e-9;
  ng_error_init(&err);
  assert_int_equal(ng_solve(&g, &p, &s, &err), NG_ETIMEOUT);

  ng_solver_params_init(&p);
  p.tolerance = -1.0;
  ng_error_init(&err);
  assert_int_equal(ng_solve(&g, &p, &s, &err), NG_EINVAL);
  assert_int_equal(err.base, NG_BASE_SOLVER);
  assert_string_equal(err.pointer, "/tolerance");

  g.impact = NG_IMPACT_JOINT; /* compact-lp cannot answer joint impact */
  ng_solver_params_init(&p);
  p.method = NG_METHOD_COMPACT_LP;
  ng_error_init(&err);
  assert_int_equal(ng_solve(&g, &p, &s, &err), NG_EUNSUPPORTED);
  assert_int_equal(err.base, NG_BASE_SOLVER);
  assert_string_equal(err.pointer, "/method");
  g.impact = NG_IMPACT_SEPARABLE;
  ng_game_free(&g);
}

static void test_timed_out_lp_falls_back_to_fictitious_play(void **state) {
  (void)state;
  /* 120 targets, 30 subsystems, K = 16, B = 300: compact-lp needs seconds, so it times out
   * after its three quarters of the 0.2 s and fictitious play answers, inexact, in the rest. */
  ng_game g;
  ng_test_synthetic_game(&g, 120, 30, 16, 300, NG_IMPACT_SEPARABLE, 61);
  ng_solver_params p;
  ng_solver_params_init(&p);
  p.method = NG_METHOD_COMPACT_LP;
  p.time_limit_s = 0.2;
  ng_solution s;
  ng_error err;
  ng_error_init(&err);
  int rc = ng_solve(&g, &p, &s, &err);
  if (rc == NG_OK && !s.fallback) {
    /* compact-lp was fast enough: then it must be exact. */
    assert_true(s.exact);
  } else {
    assert_int_equal(rc, NG_OK);
    assert_true(s.fallback);
    assert_int_equal(s.method, NG_METHOD_FICTITIOUS_PLAY);
    assert_non_null(strstr(s.fallback_reason, "compact-lp"));
    assert_true(s.lower <= s.upper);
    assert_true(s.exact == (s.gap <= 1e-9));
    assert_true(s.elapsed_ms < 400.0);
    check_solution_shape(&g, &s);
  }
  ng_solution_free(&s);

  /* Without fallback the timeout is the answer. */
  p.allow_fallback = false;
  ng_error_init(&err);
  rc = ng_solve(&g, &p, &s, &err);
  assert_true(rc == NG_ETIMEOUT || (rc == NG_OK && s.exact));
  ng_solution_free(&s);
  ng_game_free(&g);
}

static void test_matrix_lp_equals_compact_lp_on_random_stable_descriptor_systems(void **state) {
  (void)state;
  for (uint64_t seed = 1; seed <= 2; seed++) {
    for (int imp = NG_IMPACT_SEPARABLE; imp <= NG_IMPACT_SIGNED; imp++) {
      ng_test_model f;
      ng_test_model_random(&f, seed);
      ng_game_params gp;
      ng_game_params_init(&gp); /* paper size: 12 targets, 6 subsystems, K = 5, B = 12, q = 1 */
      gp.impact = (ng_impact)imp;
      ng_game g;
      ng_error err;
      ng_error_init(&err);
      assert_int_equal(ng_game_init(&g, &f.m, &gp, &err), NG_OK);
      assert_int_equal(g.n_targets, 12);
      ng_solution a, b;
      solve_with(&g, NG_METHOD_MATRIX_LP, &a);
      solve_with(&g, NG_METHOD_AUTO, &b);
      assert_int_equal(b.method, NG_METHOD_COMPACT_LP);
      assert_true(a.exact && b.exact);
      assert_true(rel_diff(a.value, b.value) <= 1e-9);
      check_solution_shape(&g, &a);
      check_solution_shape(&g, &b);
      ng_solution_free(&a);
      ng_solution_free(&b);
      ng_game_free(&g);
      ng_test_model_free(&f);
    }
  }
}

/* A small joint game on a descriptor system: 12 targets, K = 2, B = 8 (m_i in 1..3). */
static void joint_game(ng_test_model *f, ng_game *g, uint64_t seed) {
  ng_test_model_random(f, seed);
  ng_game_params gp;
  ng_game_params_init(&gp);
  gp.impact = NG_IMPACT_JOINT;
  gp.max_attacked = 2;
  gp.connections = 8;
  ng_error err;
  ng_error_init(&err);
  assert_int_equal(ng_game_init(g, &f->m, &gp, &err), NG_OK);
}

/* joint_game(f, g, seed), answering the game's value from the matrix LP (exact). */
static double joint_game_value(ng_test_model *f, ng_game *g, uint64_t seed) {
  joint_game(f, g, seed);
  ng_solution exact;
  solve_with(g, NG_METHOD_MATRIX_LP, &exact);
  double v = exact.value;
  ng_solution_free(&exact);
  return v;
}

static void test_joint_auto_is_matrix_lp_and_certifies_by_enumeration(void **state) {
  (void)state;
  ng_test_model f;
  ng_game g;
  joint_game(&f, &g, 4);
  ng_solution s;
  solve_with(&g, NG_METHOD_AUTO, &s);
  assert_int_equal(s.method, NG_METHOD_MATRIX_LP);
  assert_true(s.exact);
  check_solution_shape(&g, &s);
  /* The public certificate enumerates best responses itself (no matrix): same bounds. */
  double lo = s.lower, up = s.upper;
  ng_error err;
  ng_error_init(&err);
  assert_int_equal(ng_solution_certify(&g, &s, &err), NG_OK);
  assert_true(fabs(s.lower - lo) <= 1e-12 * fabs(lo) && fabs(s.upper - up) <= 1e-12 * fabs(up));
  double mlo, mup;
  matrix_certificate(&g, &s, &mlo, &mup);
  assert_true(fabs(mlo - lo) <= 1e-12 * fabs(lo) && fabs(mup - up) <= 1e-12 * fabs(up));
  ng_solution_free(&s);
  ng_game_free(&g);
  ng_test_model_free(&f);
}

static void test_joint_fictitious_play_brackets_the_matrix_lp_value(void **state) {
  (void)state;
  ng_test_model f;
  ng_game g;
  double v = joint_game_value(&f, &g, 5), eps = 1e-12 * fabs(v);
  ng_solver_params p;
  ng_solver_params_init(&p);
  ng_error err;
  ng_solution s;
  /* With the matrix stored. */
  p.method = NG_METHOD_FICTITIOUS_PLAY;
  p.max_iterations = 1000;
  ng_error_init(&err);
  assert_int_equal(ng_solve(&g, &p, &s, &err), NG_OK);
  assert_true(s.lower <= v + eps && v <= s.upper + eps);
  assert_true(s.gap < 0.05);
  ng_solution_free(&s);
  /* Matrix over the limit: auto plays on the lists, computing payoffs as it goes. */
  p.method = NG_METHOD_AUTO;
  p.matrix_limit_bytes = 20000;
  p.max_iterations = 30;
  ng_error_init(&err);
  assert_int_equal(ng_solve(&g, &p, &s, &err), NG_OK);
  assert_int_equal(s.method, NG_METHOD_FICTITIOUS_PLAY);
  assert_int_equal(s.iterations, 30);
  assert_true(s.lower <= v + eps && v <= s.upper + eps);
  check_solution_shape(&g, &s);
  ng_solution_free(&s);
  ng_game_free(&g);
  ng_test_model_free(&f);
}

/* A deadline already past: ng_game_init stops in the damage table and ng_solve before its method,
 * both with NG_ETIMEOUT at /solver/time_limit_s, leaving empty outputs. */
static void test_past_deadline_makes_game_init_and_solve_time_out(void **state) {
  (void)state;
  ng_test_model f;
  ng_test_model_random(&f, 7);
  ng_game_params gp;
  ng_game_params_init(&gp);
  gp.deadline_s = ng_clock_s() - 1.0;
  ng_game g;
  ng_error err;
  ng_error_init(&err);
  assert_int_equal(ng_game_init(&g, &f.m, &gp, &err), NG_ETIMEOUT);
  assert_int_equal(err.base, NG_BASE_DEADLINE);
  assert_string_equal(err.pointer, "");
  assert_non_null(strstr(err.message, "damage table"));
  assert_null(g.damage);
  assert_int_equal(g.n_targets, 0);
  gp.deadline_s = 0.0;
  assert_int_equal(ng_game_init(&g, &f.m, &gp, NULL), NG_OK);
  for (ng_method m = NG_METHOD_AUTO; m <= NG_METHOD_FICTITIOUS_PLAY; m++) {
    ng_solver_params p;
    ng_solver_params_init(&p);
    p.method = m;
    p.deadline_s = ng_clock_s() - 1.0;
    ng_solution s;
    ng_error_init(&err);
    assert_int_equal(ng_solve(&g, &p, &s, &err), NG_ETIMEOUT);
    assert_int_equal(err.base, NG_BASE_DEADLINE);
    assert_string_equal(err.pointer, "");
    assert_int_equal(s.n_attacks, 0);
    assert_null(s.attack_prob);
  }
  ng_game_free(&g);
  ng_test_model_free(&f);
}

/* A deadline far ahead changes nothing: the same damage table bit for bit, the same value. */
static void test_generous_deadline_leaves_game_and_solution_unchanged(void **state) {
  (void)state;
  ng_test_model f;
  ng_test_model_random(&f, 8);
  ng_game_params gp;
  ng_game_params_init(&gp);
  ng_game a, b;
  assert_int_equal(ng_game_init(&a, &f.m, &gp, NULL), NG_OK);
  gp.deadline_s = ng_clock_s() + 3600.0;
  assert_int_equal(ng_game_init(&b, &f.m, &gp, NULL), NG_OK);
  assert_memory_equal(a.damage, b.damage, a.n_targets * a.n_levels * sizeof *a.damage);
  assert_memory_equal(a.equal_damage, b.equal_damage, a.n_targets * sizeof *a.equal_damage);
  ng_solver_params p;
  ng_solver_params_init(&p);
  ng_solution sa, sb;
  assert_int_equal(ng_solve(&a, &p, &sa, NULL), NG_OK);
  p.deadline_s = gp.deadline_s;
  assert_int_equal(ng_solve(&b, &p, &sb, NULL), NG_OK);
  assert_true(sa.value == sb.value && sa.lower == sb.lower && sa.upper == sb.upper);
  assert_true(sb.exact);
  ng_solution_free(&sa);
  ng_solution_free(&sb);
  ng_game_free(&a);
  ng_game_free(&b);
  ng_test_model_free(&f);
}

/* A lightly damped oscillator (omega = 2 pi) over a window of 1e7 s needs about 6e7 grid steps
 * per target: refused at /window_s naming the limit, before any damage. 1e5 s (1.3e6 steps in
 * all) is allowed and reaches the table (stopped there by a past deadline). */
static void test_window_beyond_the_step_limit_is_refused_at_window_s(void **state) {
  (void)state;
  ng_descriptor d;
  assert_int_equal(ng_descriptor_alloc(&d, 2, 1, NULL), NG_OK);
  snprintf(d.subsystems[0].name, NG_NAME_MAX, "s0");
  double w0 = 2.0 * 3.14159265358979323846, A[4] = {0, 1, -w0 * w0, -0.5};
  for (size_t i = 0; i < 2; i++) {
    snprintf(d.states[i].name, NG_NAME_MAX, "x%zu", i);
    d.E[i] = 1.0;
    d.states[i].cost_weight = 1.0;
    d.states[i].attackable = true;
  }
  assert_int_equal(ng_descriptor_set_A_dense(&d, A, NULL), NG_OK);
  ng_model m;
  assert_int_equal(ng_model_init(&m, &d, NULL), NG_OK);
  ng_game_params gp;
  ng_game_params_init(&gp);
  gp.window_s = 1e7;
  ng_game g;
  ng_error err;
  for (int impact = NG_IMPACT_SEPARABLE; impact <= NG_IMPACT_JOINT; impact++) {
    gp.impact = (ng_impact)impact;
    ng_error_init(&err);
    assert_int_equal(ng_game_init(&g, &m, &gp, &err), NG_ETOOBIG);
    assert_string_equal(err.pointer, "/window_s");
    assert_non_null(strstr(err.message, "over the limit of 1e+07"));
    assert_null(g.damage);
  }
  gp.impact = NG_IMPACT_SEPARABLE;
  gp.window_s = 1e5;
  gp.deadline_s = ng_clock_s() - 1.0;
  ng_error_init(&err);
  assert_int_equal(ng_game_init(&g, &m, &gp, &err), NG_ETIMEOUT);
  ng_model_free(&m);
  ng_descriptor_free(&d);
}

/* Joint fictitious play on the lists (no matrix) stopped by its time limit answers with the
 * bounds of its last complete round; they bracket the matrix LP value and equal the certificate
 * recomputed by enumeration (ng_solution_certify) to rounding. */
static void test_joint_fictitious_play_stopped_by_deadline_certifies_its_mixtures(void **state) {
  (void)state;
  ng_test_model f;
  ng_game g;
  double v = joint_game_value(&f, &g, 6), eps = 1e-12 * fabs(v);
  ng_solver_params p;
  ng_solver_params_init(&p);
  p.method = NG_METHOD_FICTITIOUS_PLAY;
  p.matrix_limit_bytes = 20000; /* the lists fit, the matrix does not */
  p.max_iterations = 1000000000;
  p.tolerance = 1e-15;
  p.time_limit_s = 0.2;
  ng_solution s;
  ng_error err;
  ng_error_init(&err);
  double t0 = ng_clock_s();
  assert_int_equal(ng_solve(&g, &p, &s, &err), NG_OK);
  assert_true(ng_clock_s() - t0 < 1.0);
  assert_true(s.iterations >= 1 && s.iterations < p.max_iterations);
  assert_true(s.lower <= v + eps && v <= s.upper + eps);
  double lo = s.lower, up = s.upper;
  assert_int_equal(ng_solution_certify(&g, &s, NULL), NG_OK);
  assert_true(rel_diff(s.lower, lo) <= 1e-12 && rel_diff(s.upper, up) <= 1e-12);
  ng_solution_free(&s);
  /* With the game's deadline already past not even the first round completes: NG_ETIMEOUT. The
   * equal-allocation baseline's joint damages stop the same way. */
  g.deadline_s = ng_clock_s() - 1.0;
  ng_error_init(&err);
  assert_int_equal(ng_solve(&g, &p, &s, &err), NG_ETIMEOUT);
  assert_int_equal(err.base, NG_BASE_DEADLINE);
  assert_string_equal(err.pointer, "");
  assert_non_null(strstr(err.message, "first round of fictitious play"));
  g.deadline_s = 0.0;
  ng_solution exact;
  solve_with(&g, NG_METHOD_MATRIX_LP, &exact);
  g.deadline_s = ng_clock_s() - 1.0;
  ng_equal_baseline b;
  ng_error_init(&err);
  assert_int_equal(ng_baseline_equal(&g, &exact, &b, &err), NG_ETIMEOUT);
  assert_int_equal(err.base, NG_BASE_DEADLINE);
  assert_string_equal(err.pointer, "");
  assert_non_null(strstr(err.message, "equal-allocation baseline"));
  ng_solution_free(&exact);
  ng_game_free(&g);
  ng_test_model_free(&f);
}

/* Damages of 1e308 make the payoff scale K max|D| overflow to inf: the certificate of a mixture
 * pair far from equilibrium (upper about 1e308, lower 0.5) was called exact. */
static void test_overflowed_payoff_scale_does_not_certify_a_wrong_answer(void **state) {
  (void)state;
  const double damage[] = {1e308, 1e307, 1.0, 0.5}; /* 2 targets x 2 levels */
  ng_game g;
  ng_test_game_of_table(&g, 2, 2, 2, 3, damage);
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
  ng_test_game_of_table(&g, 2, 2, 1, 4, damage);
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
  ng_fictplay_stats st;
  ng_solution s;
  ng_error err;
  assert_int_equal(ng_test_fictplay_implicit(&g, 50, 2.0, &s, &st, &err), NG_ETOOBIG);
  assert_false(st.converged);
  ng_game_free(&g);
}

/* Every solver's value lies in its certified bracket [lower, upper]. It did not: the compact
 * LP's objective and the matrix LP's value (clamped to bounds from its own, unrenormalised
 * mixtures) sat a few ulps above upper on about a quarter of paper-sized games (12 targets,
 * 6 subsystems, K = 5, B = 12; damages w (1 - e^{-r tau})). */
static void test_value_lies_within_its_certificate(void **state) {
  (void)state;
  for (uint64_t seed = 1; seed <= 20; seed++) {
    ng_game g;
    ng_test_synthetic_game(&g, 12, 6, 5, 12, NG_IMPACT_SEPARABLE, seed);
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

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_matrix_lp_equals_compact_lp_on_random_separable_games),
      cmocka_unit_test(test_matrix_lp_equals_compact_lp_on_signed_games),
      cmocka_unit_test(test_certificates_match_the_full_matrix),
      cmocka_unit_test(test_degenerate_game_with_duplicate_targets_certifies),
      cmocka_unit_test(test_auto_uses_compact_for_separable),
      cmocka_unit_test(test_errors_name_the_field_and_the_alternative),
      cmocka_unit_test(test_timed_out_lp_falls_back_to_fictitious_play),
      cmocka_unit_test(test_matrix_lp_equals_compact_lp_on_random_stable_descriptor_systems),
      cmocka_unit_test(test_joint_auto_is_matrix_lp_and_certifies_by_enumeration),
      cmocka_unit_test(test_joint_fictitious_play_brackets_the_matrix_lp_value),
      cmocka_unit_test(test_past_deadline_makes_game_init_and_solve_time_out),
      cmocka_unit_test(test_generous_deadline_leaves_game_and_solution_unchanged),
      cmocka_unit_test(test_window_beyond_the_step_limit_is_refused_at_window_s),
      cmocka_unit_test(test_joint_fictitious_play_stopped_by_deadline_certifies_its_mixtures),
      cmocka_unit_test(test_overflowed_payoff_scale_does_not_certify_a_wrong_answer),
      cmocka_unit_test(test_nan_damage_never_yields_an_exact_answer),
      cmocka_unit_test(test_value_lies_within_its_certificate),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
