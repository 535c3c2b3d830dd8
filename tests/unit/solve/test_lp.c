/* test_lp.c: the matrix-game LP against known game values, closed forms and a second solve. */
#include <math.h>
#include <pthread.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>

#include <cmocka.h>
#include <glpk.h>

#include "rng.h"
#include "solve/lp.h"

#define TOL 1e-9

/* cmocka 1.1.5 has no double comparison: |a - b| <= tol, printing both on failure. */
#define assert_near(a, b, tol) assert_near_at((a), (b), (tol), __FILE__, __LINE__)
static void assert_near_at(double a, double b, double tol, const char *file, int line) {
  if (!(fabs(a - b) <= tol)) {
    print_error("%.17g != %.17g (tolerance %g)\n", a, b, tol);
    _fail(file, line);
  }
}

static void solve_ok(const double *P, size_t m, size_t n, ng_matrix_solution *s) {
  ng_lp_params p;
  ng_lp_params_init(&p);
  ng_error err;
  ng_error_init(&err);
  int rc = ng_lp_matrix_game(P, m, n, &p, s, &err);
  if (rc != NG_OK)
    print_error("solve failed: %s\n", err.message);
  assert_int_equal(rc, NG_OK);
  assert_int_equal(s->rows, m);
  assert_int_equal(s->cols, n);
}

/* Both mixtures are probability vectors and the certificate brackets the value. */
static void assert_valid(const ng_matrix_solution *s) {
  double rs = 0.0, cs = 0.0;
  for (size_t i = 0; i < s->rows; i++) {
    assert_true(s->row[i] >= 0.0);
    rs += s->row[i];
  }
  for (size_t j = 0; j < s->cols; j++) {
    assert_true(s->col[j] >= 0.0);
    cs += s->col[j];
  }
  assert_near(rs, 1.0, 1e-12);
  assert_near(cs, 1.0, 1e-12);
  assert_true(s->lower <= s->value && s->value <= s->upper);
  assert_true(s->gap <= TOL);
  assert_true(s->exact);
}

static void test_lp_matching_pennies_has_value_zero_and_even_mixtures(void **state) {
  const double P[] = {1, -1, -1, 1};
  ng_matrix_solution s;
  solve_ok(P, 2, 2, &s);
  assert_valid(&s);
  assert_near(s.value, 0.0, TOL);
  for (int k = 0; k < 2; k++) {
    assert_near(s.row[k], 0.5, TOL);
    assert_near(s.col[k], 0.5, TOL);
  }
  ng_matrix_solution_free(&s);
}

static void test_lp_rock_paper_scissors_is_uniform_with_value_zero(void **state) {
  const double P[] = {0, -1, 1, 1, 0, -1, -1, 1, 0};
  ng_matrix_solution s;
  solve_ok(P, 3, 3, &s);
  assert_near(s.value, 0.0, TOL);
  assert_near(s.lower, 0.0, TOL);
  assert_near(s.upper, 0.0, TOL);
  for (int k = 0; k < 3; k++) {
    assert_near(s.row[k], 1.0 / 3.0, TOL);
    assert_near(s.col[k], 1.0 / 3.0, TOL);
  }
  ng_matrix_solution_free(&s);
}

static void test_lp_diagonal_2_1_has_value_two_thirds(void **state) {
  const double P[] = {2, 0, 0, 1};
  ng_matrix_solution s;
  solve_ok(P, 2, 2, &s);
  assert_valid(&s);
  assert_near(s.value, 2.0 / 3.0, TOL);
  assert_near(s.row[0], 1.0 / 3.0, TOL);
  assert_near(s.row[1], 2.0 / 3.0, TOL);
  assert_near(s.col[0], 1.0 / 3.0, TOL);
  assert_near(s.col[1], 2.0 / 3.0, TOL);
  ng_matrix_solution_free(&s);
}

static void test_lp_rps_with_fourth_row_has_value_one_ninth(void **state) {
  const double P[] = {0, -1, 1, 1, 0, -1, -1, 1, 0, 1, -1, 1};
  ng_matrix_solution s;
  solve_ok(P, 4, 3, &s);
  assert_valid(&s);
  assert_near(s.value, 1.0 / 9.0, TOL);
  assert_near(s.row[0], 0.0, TOL);
  assert_near(s.row[1], 2.0 / 9.0, TOL);
  assert_near(s.row[2], 4.0 / 9.0, TOL);
  assert_near(s.row[3], 1.0 / 3.0, TOL);
  ng_matrix_solution_free(&s);
}

/* 2x2 games without a saddle point: v = (ad - bc) / (a + d - b - c), p = (d - c) / (a + d - b - c).
 * The third row is the first minus 1/4 (strictly dominated) and the third column the second plus
 * 1/2 (dominated for the minimiser): the value and mixtures must be those of the 2x2 core. */
static void test_lp_matches_2x2_closed_form_with_dominated_lines(void **state) {
  const double a = 3.5, b = -1.25, c = 0.5, d = 2.0;
  const double P[] = {a, b, b + 0.5, c, d, d + 0.5, a - 0.25, b - 0.25, b + 0.25};
  ng_matrix_solution s;
  solve_ok(P, 3, 3, &s);
  assert_valid(&s);
  double den = a + d - b - c;
  assert_near(s.value, (a * d - b * c) / den, TOL);
  assert_near(s.row[0], (d - c) / den, TOL);
  assert_near(s.row[1], (a - b) / den, TOL);
  assert_near(s.row[2], 0.0, 0.0);
  assert_near(s.col[0], (d - b) / den, TOL);
  assert_near(s.col[1], (a - c) / den, TOL);
  assert_near(s.col[2], 0.0, 0.0);
  ng_matrix_solution_free(&s);
}

/* Duplicated rows and columns give a continuum of equilibria (any split of the mass over the
 * copies); the answer must be one of them, certified. */
static void test_lp_degenerate_duplicates_certify_one_equilibrium(void **state) {
  const double P[] = {2, 0, 2, 0, 2, 0, 2, 0, 2};
  ng_matrix_solution s;
  solve_ok(P, 3, 3, &s);
  assert_valid(&s);
  assert_near(s.value, 1.0, TOL);
  assert_near(s.row[0] + s.row[2], 0.5, TOL);
  assert_near(s.row[1], 0.5, TOL);
  assert_near(s.col[0] + s.col[2], 0.5, TOL);
  ng_matrix_solution_free(&s);
}

static void test_lp_constant_game_has_its_constant_value(void **state) {
  const double P[] = {5, 5, 5, 5, 5, 5};
  ng_matrix_solution s;
  solve_ok(P, 2, 3, &s);
  assert_valid(&s);
  assert_near(s.value, 5.0, 0.0);
  assert_near(s.gap, 0.0, 0.0);
  ng_matrix_solution_free(&s);
}

static void test_lp_single_row_picks_the_smallest_column(void **state) {
  const double P[] = {3, 1, 2};
  ng_matrix_solution s;
  solve_ok(P, 1, 3, &s);
  assert_valid(&s);
  assert_near(s.value, 1.0, TOL);
  assert_near(s.row[0], 1.0, 0.0);
  assert_near(s.col[1], 1.0, TOL);
  ng_matrix_solution_free(&s);
}

static void test_lp_single_column_picks_the_largest_row(void **state) {
  const double P[] = {3, -1, 2};
  ng_matrix_solution s;
  solve_ok(P, 3, 1, &s);
  assert_valid(&s);
  assert_near(s.value, 3.0, TOL);
  assert_near(s.row[0], 1.0, TOL);
  assert_near(s.col[0], 1.0, 0.0);
  ng_matrix_solution_free(&s);
}

static uint64_t rng_state = 0x9E3779B97F4A7C15ull;

static double *random_matrix(size_t m, size_t n, double lo, double hi) {
  double *P = malloc(m * n * sizeof *P);
  assert_non_null(P);
  for (size_t k = 0; k < m * n; k++)
    P[k] = lo + (hi - lo) * ng_test_xorshift_uniform(&rng_state);
  return P;
}

/* Second method: the transposed, negated game swaps the players, so its value is -v. */
static void test_lp_random_200x150_is_exact_and_matches_transposed_game(void **state) {
  const size_t m = 200, n = 150;
  double *P = random_matrix(m, n, 0.5, 3.0);
  double *Q = malloc(m * n * sizeof *Q);
  assert_non_null(Q);
  for (size_t i = 0; i < m; i++)
    for (size_t j = 0; j < n; j++)
      Q[j * m + i] = -P[i * n + j];
  ng_matrix_solution s, t;
  solve_ok(P, m, n, &s);
  assert_valid(&s);
  solve_ok(Q, n, m, &t);
  assert_valid(&t);
  assert_near(s.value, -t.value, TOL * fabs(s.value));
  size_t support = 0;
  for (size_t i = 0; i < m; i++)
    support += s.row[i] > 0.0;
  assert_true(support > 10); /* a random game mixes over many rows: not a trivial case */
  ng_matrix_solution_free(&s);
  ng_matrix_solution_free(&t);
  free(P);
  free(Q);
}

static void test_lp_time_limit_reports_timeout_and_empty_solution(void **state) {
  const size_t m = 700, n = 700;
  double *P = random_matrix(m, n, -1.0, 1.0);
  ng_lp_params p;
  ng_lp_params_init(&p);
  p.time_limit_s = 1e-3;
  ng_error err;
  ng_error_init(&err);
  ng_matrix_solution s;
  assert_int_equal(ng_lp_matrix_game(P, m, n, &p, &s, &err), NG_ETIMEOUT);
  assert_int_equal(err.code, NG_ETIMEOUT);
  assert_int_equal(err.base, NG_BASE_DEADLINE);
  assert_string_equal(err.pointer, "");
  assert_null(s.row);
  assert_null(s.col);
  ng_matrix_solution_free(&s);
  free(P);
}

static void test_lp_rejects_non_finite_entry_with_its_pointer(void **state) {
  const double P[] = {1, 2, NAN, 4};
  ng_error err;
  ng_error_init(&err);
  ng_matrix_solution s;
  assert_int_equal(ng_lp_matrix_game(P, 2, 2, NULL, &s, &err), NG_EINVAL);
  assert_string_equal(err.pointer, "/1/0");
  assert_null(s.row);
  ng_error_init(&err);
  assert_int_equal(ng_lp_matrix_game(P, 0, 2, NULL, &s, &err), NG_EINVAL);
}

static void test_lp_handles_payoffs_near_the_double_range(void **state) {
  const double P[] = {1e300, -1e300, -1e300, 1e300};
  ng_matrix_solution s;
  solve_ok(P, 2, 2, &s);
  assert_near(s.row[0], 0.5, TOL);
  assert_near(s.col[0], 0.5, TOL);
  assert_near(s.value, 0.0, 1e-9 * 1e300);
  ng_matrix_solution_free(&s);
}

typedef struct job {
  const double *P;
  size_t m, n;
  double value[8];
} job;

static void *solve_many(void *arg) {
  job *j = arg;
  for (int k = 0; k < 8; k++) {
    ng_matrix_solution s;
    ng_error err;
    ng_error_init(&err);
    j->value[k] = ng_lp_matrix_game(j->P, j->m, j->n, NULL, &s, &err) == NG_OK ? s.value : NAN;
    ng_matrix_solution_free(&s);
  }
  glp_free_env(); /* each thread frees its own GLPK environment */
  return NULL;
}

/* GLPK keeps one environment per thread: concurrent solves agree with a sequential one. */
static void test_lp_concurrent_solves_agree_with_sequential(void **state) {
  const size_t m = 60, n = 50;
  double *P = random_matrix(m, n, -2.0, 2.0);
  ng_matrix_solution s;
  solve_ok(P, m, n, &s);
  job jobs[2] = {{P, m, n, {0}}, {P, m, n, {0}}};
  pthread_t th[2];
  for (int t = 0; t < 2; t++)
    assert_int_equal(pthread_create(&th[t], NULL, solve_many, &jobs[t]), 0);
  for (int t = 0; t < 2; t++)
    assert_int_equal(pthread_join(th[t], NULL), 0);
  for (int t = 0; t < 2; t++)
    for (int k = 0; k < 8; k++)
      assert_near(jobs[t].value[k], s.value, 0.0);
  ng_matrix_solution_free(&s);
  free(P);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_lp_matching_pennies_has_value_zero_and_even_mixtures),
      cmocka_unit_test(test_lp_rock_paper_scissors_is_uniform_with_value_zero),
      cmocka_unit_test(test_lp_diagonal_2_1_has_value_two_thirds),
      cmocka_unit_test(test_lp_rps_with_fourth_row_has_value_one_ninth),
      cmocka_unit_test(test_lp_matches_2x2_closed_form_with_dominated_lines),
      cmocka_unit_test(test_lp_degenerate_duplicates_certify_one_equilibrium),
      cmocka_unit_test(test_lp_constant_game_has_its_constant_value),
      cmocka_unit_test(test_lp_single_row_picks_the_smallest_column),
      cmocka_unit_test(test_lp_single_column_picks_the_largest_row),
      cmocka_unit_test(test_lp_random_200x150_is_exact_and_matches_transposed_game),
      cmocka_unit_test(test_lp_time_limit_reports_timeout_and_empty_solution),
      cmocka_unit_test(test_lp_rejects_non_finite_entry_with_its_pointer),
      cmocka_unit_test(test_lp_handles_payoffs_near_the_double_range),
      cmocka_unit_test(test_lp_concurrent_solves_agree_with_sequential),
  };
  int failed = cmocka_run_group_tests(tests, NULL, NULL);
  glp_free_env();
  return failed;
}
