/* test_expm.c: the matrix exponential and Van Loan step against known closed forms. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>
#include <math.h>
#include <string.h>

#include "model/expm.h"

/* Largest entrywise error relative to the largest entry of the reference. */
static double rel_err(const double *x, const double *ref, size_t count) {
  double num = 0.0, den = 0.0;
  for (size_t k = 0; k < count; k++) {
    if (fabs(x[k] - ref[k]) > num)
      num = fabs(x[k] - ref[k]);
    if (fabs(ref[k]) > den)
      den = fabs(ref[k]);
  }
  return num / den;
}

/* Largest entrywise error relative to each entry (entries of the reference are all non-zero). */
static double entry_rel_err(const double *x, const double *ref, size_t count) {
  double e = 0.0;
  for (size_t k = 0; k < count; k++) {
    double r = fabs(x[k] - ref[k]) / fabs(ref[k]);
    if (r > e)
      e = r;
  }
  return e;
}

static void test_expm_of_diagonal_is_entrywise_exp(void **state) {
  (void)state;
  double A[9] = {1.0, 0, 0, 0, -2.5, 0, 0, 0, 0.01};
  double X[9], R[9] = {exp(1.0), 0, 0, 0, exp(-2.5), 0, 0, 0, exp(0.01)};
  assert_int_equal(ng_expm(A, 3, X, NULL), NG_OK);
  assert_true(rel_err(X, R, 9) < 1e-15 * 4);
  for (int k = 0; k < 9; k++)
    if (R[k] == 0.0)
      assert_true(fabs(X[k]) < 1e-300);
}

static void test_expm_of_rotation_generator_is_rotation(void **state) {
  (void)state;
  const double angles[] = {1e-3, 0.2, 3.0, 60.0}; /* degrees 3..13 and squarings */
  for (size_t k = 0; k < 4; k++) {
    double w = angles[k];
    double A[4] = {0, -w, w, 0}, X[4], R[4] = {cos(w), -sin(w), sin(w), cos(w)};
    assert_int_equal(ng_expm(A, 2, X, NULL), NG_OK);
    /* the exponential's condition grows with the angle: allow w * 1e-15 */
    assert_true(rel_err(X, R, 4) < 2e-15 * (1.0 + w));
  }
}

static void test_expm_of_defective_jordan_block_has_t_term(void **state) {
  (void)state;
  double l = -0.7;
  double A[4] = {l, 1, 0, l}, X[4], R[4] = {exp(l), exp(l), 0, exp(l)};
  assert_int_equal(ng_expm(A, 2, X, NULL), NG_OK);
  assert_true(rel_err(X, R, 4) < 4e-16 * 4);
  assert_true(fabs(X[2]) < 1e-300);
  /* 3x3 Jordan block: e^l [[1, 1, 1/2], [0, 1, 1], [0, 0, 1]] */
  double B[9] = {l, 1, 0, 0, l, 1, 0, 0, l}, Y[9];
  double S[9] = {1, 1, 0.5, 0, 1, 1, 0, 0, 1};
  for (int k = 0; k < 9; k++)
    S[k] *= exp(l);
  assert_int_equal(ng_expm(B, 3, Y, NULL), NG_OK);
  assert_true(rel_err(Y, S, 9) < 2e-15);
}

static void test_expm_of_badly_scaled_matrix_matches_similarity(void **state) {
  (void)state;
  /* D J D^-1 with D = diag(1e4, 1, 1e-4) and J a 3x3 Jordan block at l: entries up to 1e8, and
   * exp(D J D^-1) = D exp(J) D^-1. */
  double l = -1.3, d[3] = {1e4, 1.0, 1e-4};
  double J[9] = {l, 1, 0, 0, l, 1, 0, 0, l}, EJ[9] = {1, 1, 0.5, 0, 1, 1, 0, 0, 1};
  double A[9], X[9], R[9];
  for (int i = 0; i < 3; i++)
    for (int j = 0; j < 3; j++) {
      A[i * 3 + j] = d[i] * J[i * 3 + j] / d[j];
      R[i * 3 + j] = d[i] * EJ[i * 3 + j] * exp(l) / d[j];
    }
  assert_int_equal(ng_expm(A, 3, X, NULL), NG_OK);
  for (int k = 0; k < 9; k++) {
    if (R[k] == 0.0)
      assert_true(fabs(X[k]) < 1e-300);
    else
      assert_true(fabs(X[k] - R[k]) / fabs(R[k]) < 1e-13);
  }
}

static void test_expm_of_strongly_non_normal_matrix_matches_divided_difference(void **state) {
  (void)state;
  /* [[a, b], [0, d]]: exp = [[e^a, b e^d expm1(a - d) / (a - d)], [0, e^d]], close eigenvalues
   * and a coupling b of 1e4: the off-diagonal entry is a divided difference. */
  double a = -1.0, dd = -1.001, b = 1e4;
  double A[4] = {a, b, 0, dd}, X[4];
  double R[4] = {exp(a), b * exp(dd) * expm1(a - dd) / (a - dd), 0, exp(dd)};
  assert_int_equal(ng_expm(A, 2, X, NULL), NG_OK);
  double Xn[3] = {X[0], X[1], X[3]}, Rn[3] = {R[0], R[1], R[3]};
  /* the exponential's condition is about ||A|| = 1e4; the diagonal is exact to ~1e-16 * 1e4 */
  assert_true(entry_rel_err(Xn, Rn, 3) < 1e-11);
  assert_true(fabs(X[1] - R[1]) / fabs(R[1]) < 1e-12); /* condition ~ 1e4: 1e4 eps */
}

static void test_expm_with_large_norm_needs_squaring_and_stays_accurate(void **state) {
  (void)state;
  /* a damped oscillator over a long time: 1-norm about 250 -> many squarings */
  double s = 0.2, w = 25.0, t = 10.0;
  double A[4] = {-s * t, w * t, -w * t, -s * t}, X[4];
  double e = exp(-s * t);
  double R[4] = {e * cos(w * t), e * sin(w * t), -e * sin(w * t), e * cos(w * t)};
  assert_int_equal(ng_expm(A, 2, X, NULL), NG_OK);
  assert_true(rel_err(X, R, 4) < 250 * 4e-15);
}

static void test_expm_refuses_non_finite_entry(void **state) {
  (void)state;
  double A[4] = {1, NAN, 0, 1}, X[4];
  ng_error err;
  ng_error_init(&err);
  assert_int_equal(ng_expm(A, 2, X, &err), NG_EINVAL);
  assert_int_equal(err.code, NG_EINVAL);
}

static void test_expm_step_gives_scalar_decay_and_its_integral(void **state) {
  (void)state;
  double a = 1.7, v = 2.5, h = 0.9;
  double F = -a, g = v, Phi, gam;
  assert_int_equal(ng_expm_step(&F, &g, 1, h, &Phi, &gam, NULL), NG_OK);
  assert_true(fabs(Phi - exp(-a * h)) < 1e-16 * 2);
  double ref = v * (-expm1(-a * h)) / a;
  assert_true(fabs(gam - ref) / ref < 1e-15);
  /* rotation with an input: gam = int_0^h exp(F s) ds g */
  double w = 3.0, F2[4] = {0, -w, w, 0}, g2[2] = {1.0, 0.0}, P2[4], gm2[2];
  assert_int_equal(ng_expm_step(F2, g2, 2, h, P2, gm2, NULL), NG_OK);
  assert_true(fabs(gm2[0] - sin(w * h) / w) < 1e-15);
  assert_true(fabs(gm2[1] - (1 - cos(w * h)) / w) < 1e-15);
  assert_true(fabs(P2[0] - cos(w * h)) < 1e-15 && fabs(P2[2] - sin(w * h)) < 1e-15);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_expm_of_diagonal_is_entrywise_exp),
      cmocka_unit_test(test_expm_of_rotation_generator_is_rotation),
      cmocka_unit_test(test_expm_of_defective_jordan_block_has_t_term),
      cmocka_unit_test(test_expm_of_badly_scaled_matrix_matches_similarity),
      cmocka_unit_test(test_expm_of_strongly_non_normal_matrix_matches_divided_difference),
      cmocka_unit_test(test_expm_with_large_norm_needs_squaring_and_stays_accurate),
      cmocka_unit_test(test_expm_refuses_non_finite_entry),
      cmocka_unit_test(test_expm_step_gives_scalar_decay_and_its_integral),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
