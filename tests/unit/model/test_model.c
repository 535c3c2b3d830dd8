/* test_model.c: descriptor validation, index-1 reduction and exact responses with jumps. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "model/model.h"
#include "model/response.h"

/* A descriptor of n states in one subsystem named s0, states x0, x1, ... */
static void make(ng_descriptor *d, size_t n, const double *E, const double *A) {
  assert_int_equal(ng_descriptor_alloc(d, n, 1, NULL), NG_OK);
  snprintf(d->subsystems[0].name, NG_NAME_MAX, "s0");
  for (size_t i = 0; i < n; i++) {
    snprintf(d->states[i].name, NG_NAME_MAX, "x%zu", i);
    d->E[i] = E[i];
  }
  assert_int_equal(ng_descriptor_set_A_dense(d, A, NULL), NG_OK);
}

/* Column j of G (nd), of J (n) and H x_d for x_d = e_k (n) of an analysed model, through the
 * model's solves (G, H and J are not stored). */
static void g_column(const ng_model *m, size_t j, double *g, double *jcol) {
  ng_model_work w;
  assert_int_equal(ng_model_work_init(&w, m, NULL), NG_OK);
  ng_model_input_state(m, j, 1.0, g, jcol, &w);
  ng_model_work_free(&w);
}

static void h_column(const ng_model *m, size_t k, double *h) {
  ng_model_work w;
  double xd[8] = {0};
  assert_int_equal(ng_model_work_init(&w, m, NULL), NG_OK);
  xd[k] = 1.0;
  ng_model_output(m, xd, NULL, h, &w);
  ng_model_work_free(&w);
}

/* x0' = -x0 + x1 + u0, 0 = x0 - 2 x1 + u1: x1 = (x0 + u1) / 2, so x0' = -x0/2 + u0 + u1/2. */
static void make_index1(ng_descriptor *d) {
  double E[2] = {1, 0}, A[4] = {-1, 1, 1, -2};
  make(d, 2, E, A);
}

static void test_index1_reduction_gives_documented_matrices(void **state) {
  (void)state;
  ng_descriptor d;
  ng_model m;
  make_index1(&d);
  assert_int_equal(ng_model_init(&m, &d, NULL), NG_OK);
  assert_int_equal(m.nd, 1);
  assert_int_equal(m.na, 1);
  assert_int_equal(m.diff[0], 0);
  assert_int_equal(m.alg[0], 1);
  assert_true(fabs(m.F[0] + 0.5) < 1e-15);
  /* G = [1, 1/2] (nd x n), H = [1; 1/2] (n x nd), J = [0 0; 0 1/2] (n x n) */
  double G[2], H[2], J[4];
  g_column(&m, 0, &G[0], (double[2]){0});
  g_column(&m, 1, &G[1], (double[2]){0});
  h_column(&m, 0, H);
  double j0[2], j1[2];
  g_column(&m, 0, (double[1]){0}, j0);
  g_column(&m, 1, (double[1]){0}, j1);
  J[0] = j0[0], J[1] = j1[0], J[2] = j0[1], J[3] = j1[1];
  assert_true(fabs(G[0] - 1.0) < 1e-15 && fabs(G[1] - 0.5) < 1e-15);
  assert_true(fabs(H[0] - 1.0) < 1e-15 && fabs(H[1] - 0.5) < 1e-15);
  assert_true(J[0] == 0 && J[1] == 0 && J[2] == 0 && fabs(J[3] - 0.5) < 1e-15);
  assert_true(fabs(m.spectral_abscissa + 0.5) < 1e-15);
  assert_true(m.stable);
  assert_true(m.rcond > 0.1);
  ng_model_free(&m);
  ng_descriptor_free(&d);
}

static void test_algebraic_state_jumps_when_attack_starts_and_stops(void **state) {
  (void)state;
  ng_descriptor d;
  ng_model m;
  make_index1(&d);
  assert_int_equal(ng_model_init(&m, &d, NULL), NG_OK);
  /* attack v on the algebraic equation over [0.5, 2): x0 = v (1 - e^{-(t - 0.5)/2}),
   * x1 = (x0 + v) / 2 (jumps to v/2 at 0.5+); after 2: x0 decays, x1 = x0 / 2 (jumps by -v/2). */
  double v = 1.5, u[2] = {0, v}, on = 0.5, off = 2.0;
  double t[6] = {0.2, 0.5, 1.1, 2.0, 2.0, 3.7}, x[12];
  assert_int_equal(ng_response_sample(&m, u, on, off, t, 6, x, NULL), NG_OK);
  double xoff = v * (1 - exp(-(off - on) / 2));
  for (int k = 0; k < 6; k++) {
    double x0, x1;
    if (t[k] < on) {
      x0 = x1 = 0.0;
    } else if (t[k] < off) {
      x0 = v * (1 - exp(-(t[k] - on) / 2));
      x1 = (x0 + v) / 2;
    } else {
      x0 = xoff * exp(-(t[k] - off) / 2);
      x1 = x0 / 2;
    }
    assert_true(fabs(x[2 * k] - x0) <= 1e-14 * v);
    assert_true(fabs(x[2 * k + 1] - x1) <= 1e-14 * v);
  }
  /* the jump itself: just after the start x1 = v / 2 while x0 = 0 */
  assert_true(fabs(x[3] - v / 2) < 1e-15 && fabs(x[2]) < 1e-15);
  ng_model_free(&m);
  ng_descriptor_free(&d);
}

static void test_oscillator_response_matches_closed_form(void **state) {
  (void)state;
  /* x0' = x1, x1' = -w0^2 x0 - 2 s x1 + v: x1 = v/wd e^{-s t} sin(wd t) */
  double w0 = 5.0, s = 0.3, wd = sqrt(w0 * w0 - s * s), v = 0.8;
  double E[2] = {1, 1}, A[4] = {0, 1, -w0 * w0, -2 * s};
  ng_descriptor d;
  ng_model m;
  make(&d, 2, E, A);
  assert_int_equal(ng_model_init(&m, &d, NULL), NG_OK);
  assert_true(fabs(m.spectral_abscissa + s) < 1e-14);
  double u[2] = {0, v}, t[3] = {0.1, 1.7, 4.9}, x[6];
  assert_int_equal(ng_response_sample(&m, u, 0.0, INFINITY, t, 3, x, NULL), NG_OK);
  for (int k = 0; k < 3; k++) {
    double ref = v / wd * exp(-s * t[k]) * sin(wd * t[k]);
    assert_true(fabs(x[2 * k + 1] - ref) < 1e-14);
  }
  ng_model_free(&m);
  ng_descriptor_free(&d);
}

/* A uniform grid of 2001 samples across the attack's start and end (the stepped path, one
 * exponential per step length) equals the closed form of the oscillator to 1e-13 of the
 * amplitude, and equals sample-by-sample evaluation (one exponential per sample) to 1e-13. */
static void test_uniform_grid_steps_match_closed_form_and_single_samples(void **state) {
  (void)state;
  double w0 = 5.0, s = 0.3, wd = sqrt(w0 * w0 - s * s), v = 0.8;
  double E[2] = {1, 1}, A[4] = {0, 1, -w0 * w0, -2 * s};
  ng_descriptor d;
  ng_model m;
  make(&d, 2, E, A);
  assert_int_equal(ng_model_init(&m, &d, NULL), NG_OK);
  enum { NT = 2001 };
  static double t[NT], x[2 * NT];
  double on = 0.5, off = 6.25, u[2] = {0, v}, amp = v / wd;
  for (size_t k = 0; k < NT; k++)
    t[k] = 0.005 * (double)k; /* 0 .. 10 s */
  assert_int_equal(ng_response_sample(&m, u, on, off, t, NT, x, NULL), NG_OK);
  double worst_ref = 0.0, worst_single = 0.0;
  for (size_t k = 0; k < NT; k++) {
    double one[2];
    assert_int_equal(ng_response_sample(&m, u, on, off, &t[k], 1, one, NULL), NG_OK);
    worst_single = fmax(worst_single, fabs(one[1] - x[2 * k + 1]) + fabs(one[0] - x[2 * k]));
    if (t[k] < off) {
      double tt = t[k] - on;
      double ref = t[k] < on ? 0.0 : amp * exp(-s * tt) * sin(wd * tt);
      worst_ref = fmax(worst_ref, fabs(x[2 * k + 1] - ref));
    }
  }
  assert_true(worst_ref <= 1e-13 * amp);
  assert_true(worst_single <= 1e-13 * amp);
  /* a non-uniform grid (no two equal steps) is evaluated sample by sample, as before */
  for (size_t k = 0; k < 50; k++)
    t[k] = 0.01 * (double)(k * k);
  assert_int_equal(ng_response_sample(&m, u, on, off, t, 50, x, NULL), NG_OK);
  for (size_t k = 0; k < 50; k++) {
    double one[2];
    assert_int_equal(ng_response_sample(&m, u, on, off, &t[k], 1, one, NULL), NG_OK);
    assert_true(one[0] == x[2 * k] && one[1] == x[2 * k + 1]);
  }
  ng_model_free(&m);
  ng_descriptor_free(&d);
}

static void test_unstable_model_is_reported_not_refused(void **state) {
  (void)state;
  double E[1] = {2.0}, A[1] = {0.6};
  ng_descriptor d;
  ng_model m;
  make(&d, 1, E, A);
  assert_int_equal(ng_model_init(&m, &d, NULL), NG_OK);
  assert_true(fabs(m.spectral_abscissa - 0.3) < 1e-15);
  assert_false(m.stable);
  ng_model_free(&m);
  ng_descriptor_free(&d);
}

static void test_singular_algebraic_block_is_refused_with_pointer(void **state) {
  (void)state;
  /* two algebraic equations that are multiples of each other */
  double E[3] = {1, 0, 0}, A[9] = {-1, 1, 0, 1, 1, 2, 0, 2, 4};
  ng_descriptor d;
  ng_model m;
  ng_error err;
  make(&d, 3, E, A);
  ng_error_init(&err);
  assert_int_equal(ng_model_init(&m, &d, &err), NG_ESINGULAR);
  assert_int_equal(err.code, NG_ESINGULAR);
  assert_string_equal(err.pointer, "/E");
  assert_null(m.F);
  ng_model_free(&m);
  /* nearly singular: rcond about 1e-15 < 1e-12 */
  A[4] = 1.0;
  A[5] = 1.0;
  A[7] = 1.0;
  A[8] = 1.0 + 4e-15;
  assert_int_equal(ng_descriptor_set_A_dense(&d, A, NULL), NG_OK);
  ng_error_init(&err);
  assert_int_equal(ng_model_init(&m, &d, &err), NG_ESINGULAR);
  assert_string_equal(err.pointer, "/E");
  ng_descriptor_free(&d);
}

static void test_validation_names_the_offending_field(void **state) {
  (void)state;
  double E[2] = {1, 1}, A[4] = {-1, 0, 0, -1};
  ng_descriptor d;
  ng_error err;
  make(&d, 2, E, A);
  assert_int_equal(ng_descriptor_validate(&d, NULL), NG_OK);

  snprintf(d.states[1].name, NG_NAME_MAX, "x0");
  ng_error_init(&err);
  assert_int_equal(ng_descriptor_validate(&d, &err), NG_EINVAL);
  assert_string_equal(err.pointer, "/states/1/name");
  snprintf(d.states[1].name, NG_NAME_MAX, "x1");

  A[2] = NAN;
  assert_int_equal(ng_descriptor_set_A_dense(&d, A, NULL), NG_OK);
  ng_error_init(&err);
  assert_int_equal(ng_descriptor_validate(&d, &err), NG_EINVAL);
  assert_string_equal(err.pointer, "/A/1/0");
  A[2] = 0.0;
  assert_int_equal(ng_descriptor_set_A_dense(&d, A, NULL), NG_OK);

  d.E[1] = INFINITY;
  ng_error_init(&err);
  assert_int_equal(ng_descriptor_validate(&d, &err), NG_EINVAL);
  assert_string_equal(err.pointer, "/E/1");
  d.E[1] = 1.0;

  d.states[0].subsystem = 3;
  ng_error_init(&err);
  ng_model m;
  assert_int_equal(ng_model_init(&m, &d, &err), NG_EINVAL);
  assert_string_equal(err.pointer, "/states/0/subsystem");
  d.states[0].subsystem = 0;

  d.states[1].name[0] = '\0';
  ng_error_init(&err);
  assert_int_equal(ng_descriptor_validate(&d, &err), NG_EINVAL);
  assert_string_equal(err.pointer, "/states/1/name");
  ng_descriptor_free(&d);
}

/* Triplets become sorted rows: duplicates summed in the order added (0.1 + 0.2 then - 0.3 is not
 * exactly 0 in double, 1e16 + 1 - 1e16 is 0 and dropped), an index outside the states refused. */
static void test_triplets_sum_duplicates_in_order_and_drop_zeros(void **state) {
  (void)state;
  ng_descriptor d;
  assert_int_equal(ng_descriptor_alloc(&d, 3, 1, NULL), NG_OK);
  ng_triplets t;
  ng_triplets_init(&t);
  ng_triplets_add(&t, 2, 1, 0.1);
  ng_triplets_add(&t, 0, 2, 5.0);
  ng_triplets_add(&t, 2, 1, 0.2);
  ng_triplets_add(&t, 0, 0, 1e16);
  ng_triplets_add(&t, 2, 1, -0.3);
  ng_triplets_add(&t, 0, 0, 1.0);
  ng_triplets_add(&t, 0, 0, -1e16);
  ng_triplets_add(&t, 1, 1, -2.0);
  assert_int_equal(ng_descriptor_set_A(&d, &t, NULL), NG_OK);
  assert_int_equal(d.A.nnz, 3); /* (0, 2), (1, 1), (2, 1) */
  assert_int_equal(d.A.rowptr[0], 0);
  assert_int_equal(d.A.rowptr[1], 1);
  assert_int_equal(d.A.rowptr[2], 2);
  assert_int_equal(d.A.rowptr[3], 3);
  assert_true(ng_descriptor_A_at(&d, 0, 0) == 0.0);
  assert_true(ng_descriptor_A_at(&d, 0, 2) == 5.0);
  assert_true(ng_descriptor_A_at(&d, 1, 1) == -2.0);
  assert_true(ng_descriptor_A_at(&d, 2, 1) == (0.1 + 0.2) - 0.3); /* 5.55e-17 */
  assert_true(ng_descriptor_A_at(&d, 2, 1) != 0.0);
  assert_true(ng_descriptor_A_at(&d, 2, 2) == 0.0);
  ng_triplets_add(&t, 3, 0, 1.0);
  ng_error err;
  ng_error_init(&err);
  assert_int_equal(ng_descriptor_set_A(&d, &t, &err), NG_EINVAL);
  assert_int_equal(d.A.nnz, 3); /* unchanged */
  ng_triplets_free(&t);
  /* a copy has its own rows */
  ng_descriptor c;
  assert_int_equal(ng_descriptor_copy(&c, &d, NULL), NG_OK);
  assert_true(c.A.col != d.A.col && c.A.nnz == 3 && ng_descriptor_A_at(&c, 0, 2) == 5.0);
  ng_descriptor_free(&c);
  ng_descriptor_free(&d);
}

/* The analysis estimate counts the factor of A_aa from AMD's ordering of its pattern alone: 600
 * differential and 400 algebraic states, all weighted, A = -I with a lower bidiagonal A_aa (0.5
 * below the diagonal: an unsymmetric pattern, a path once symmetrised) and couplings A_ad, A_da
 * that the count must leave out. A path is ordered without fill: L holds 399 entries below the
 * diagonal, so nnz(LU) = 2 * 399 + 400 = 1198, with 399 divisions and 399 multiply-subtracts:
 * flops(LU) = 399 + 2 * 399 = 1197. With nnz(A) = 1000 + 399 + 2 * 400 = 2199 the cost model
 * (model.h) gives 0.6 * 600^3 + 1000 * 600^2 / 40 + 1197 + (600 + 1000 + 8) (2 * 1198 + 400 +
 * 2199) = 146633157 units; a dense factor would have counted 4.3e7 flops more. */
static void test_analysis_estimate_counts_the_sparse_factor_of_a_chain(void **state) {
  (void)state;
  enum { N = 1000, ND = 600, NA = 400 };
  ng_descriptor d;
  assert_int_equal(ng_descriptor_alloc(&d, N, 1, NULL), NG_OK);
  snprintf(d.subsystems[0].name, NG_NAME_MAX, "s0");
  ng_triplets t;
  ng_triplets_init(&t);
  for (size_t i = 0; i < N; i++) {
    snprintf(d.states[i].name, NG_NAME_MAX, "x%zu", i);
    d.E[i] = i < ND ? 1.0 : 0.0;
    d.states[i].cost_weight = 1.0;
    ng_triplets_add(&t, i, i, -1.0);
  }
  for (size_t a = 0; a < NA; a++) {
    if (a > 0)
      ng_triplets_add(&t, ND + a, ND + a - 1, 0.5);
    ng_triplets_add(&t, ND + a, a, 0.1);
    ng_triplets_add(&t, a, ND + a, 0.2);
  }
  assert_int_equal(ng_descriptor_set_A(&d, &t, NULL), NG_OK);
  ng_triplets_free(&t);
  assert_int_equal(d.A.nnz, 2199);
  double units = ng_model_analysis_estimate_s(&d) / NG_MODEL_ANALYSIS_S_PER_UNIT;
  assert_true(fabs(units - 146633157.0) < 1e-3);
  ng_descriptor_free(&d);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_triplets_sum_duplicates_in_order_and_drop_zeros),
      cmocka_unit_test(test_index1_reduction_gives_documented_matrices),
      cmocka_unit_test(test_algebraic_state_jumps_when_attack_starts_and_stops),
      cmocka_unit_test(test_oscillator_response_matches_closed_form),
      cmocka_unit_test(test_uniform_grid_steps_match_closed_form_and_single_samples),
      cmocka_unit_test(test_unstable_model_is_reported_not_refused),
      cmocka_unit_test(test_singular_algebraic_block_is_refused_with_pointer),
      cmocka_unit_test(test_validation_names_the_offending_field),
      cmocka_unit_test(test_analysis_estimate_counts_the_sparse_factor_of_a_chain),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
