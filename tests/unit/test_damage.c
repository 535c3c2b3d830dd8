/* test_damage.c: separable, signed and joint damage against closed forms and each other. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "damage.h"
#include "model.h"

#define NG_PI 3.14159265358979323846

static void make(ng_descriptor *d, size_t n, const double *E, const double *A, const double *c) {
  assert_int_equal(ng_descriptor_alloc(d, n, 1, NULL), NG_OK);
  snprintf(d->subsystems[0].name, NG_NAME_MAX, "s0");
  for (size_t i = 0; i < n; i++) {
    snprintf(d->states[i].name, NG_NAME_MAX, "x%zu", i);
    d->E[i] = E[i];
    d->states[i].cost_weight = c[i];
    d->states[i].attackable = true;
  }
  memcpy(d->A, A, n * n * sizeof *A);
}

static double rel(double x, double ref) {
  return fabs(x - ref) / fabs(ref);
}

/* x' = -a x + v from rest: D(tau) = v/a (tau - (1 - e^{-a tau})/a). */
static double scalar_D(double a, double v, double tau) {
  return v / a * (tau + expm1(-a * tau) / a);
}

static void test_scalar_decay_damage_matches_closed_form(void **state) {
  (void)state;
  double a = 1.3, E[1] = {1}, A[1] = {-a}, c[1] = {1};
  ng_descriptor d;
  ng_model m;
  make(&d, 1, E, A, c);
  assert_int_equal(ng_model_init(&m, &d, NULL), NG_OK);
  size_t st[2] = {0, 0};
  double mag[2] = {0.8, -2.0}, taus[5] = {5.0, 0.7142857, 2.5, 0.0, 1.25}, out[10], sg[10];
  assert_int_equal(ng_damage_table(&m, NG_IMPACT_SEPARABLE, st, mag, 2, taus, 5, out, NULL), NG_OK);
  assert_int_equal(ng_damage_table(&m, NG_IMPACT_SIGNED, st, mag, 2, taus, 5, sg, NULL), NG_OK);
  for (int s = 0; s < 2; s++)
    for (int k = 0; k < 5; k++) {
      double ref = scalar_D(a, mag[s], taus[k]);
      if (taus[k] == 0.0) {
        assert_true(out[s * 5 + k] == 0.0 && sg[s * 5 + k] == 0.0);
        continue;
      }
      assert_true(rel(out[s * 5 + k], fabs(ref)) < 1e-12);
      assert_true(rel(sg[s * 5 + k], ref) < 1e-12);
    }
  ng_model_free(&m);
  ng_descriptor_free(&d);
}

/* Damped oscillator x0' = x1, x1' = -w0^2 x0 - 2 s x1 + v from rest:
 * x1 = v/wd e^{-s t} sin(wd t) changes sign at k pi / wd, x0 = v/w0^2 (1 - e^{-st}(cos + s/wd sin))
 * stays >= 0. Reference: pieces between the closed-form roots, closed-form piece integrals. */
static double osc_ref(double w0, double s, double v, double c0, double c1, double tau) {
  double wd = sqrt(w0 * w0 - s * s), q = s * s + wd * wd;
  /* primitives of e^{-st} sin(wd t) and e^{-st} cos(wd t) */
#define PS(t) (exp(-s * (t)) * (-s * sin(wd * (t)) - wd * cos(wd * (t))) / q)
#define PC(t) (exp(-s * (t)) * (-s * cos(wd * (t)) + wd * sin(wd * (t))) / q)
  double i0 = v / (w0 * w0) * (tau - (PC(tau) - PC(0.0)) - s / wd * (PS(tau) - PS(0.0)));
  double i1 = 0.0, a = 0.0;
  for (int k = 1;; k++) {
    double r = k * NG_PI / wd;
    double b = r < tau ? r : tau;
    i1 += fabs(PS(b) - PS(a));
    if (r >= tau)
      break;
    a = r;
  }
#undef PS
#undef PC
  return c0 * fabs(i0) + c1 * fabs(v) / wd * i1; /* x0 keeps the sign of v */
}

static void test_damped_oscillator_damage_matches_piecewise_closed_form(void **state) {
  (void)state;
  double w0 = 2 * NG_PI, s = 0.25, v = 1.5;
  double E[2] = {1, 1}, A[4] = {0, 1, -w0 * w0, -2 * s}, c[2] = {0.7, 1.3};
  ng_descriptor d;
  ng_model m;
  make(&d, 2, E, A, c);
  assert_int_equal(ng_model_init(&m, &d, NULL), NG_OK);
  size_t st[1] = {1};
  double mag[1] = {v}, taus[6] = {5.0, 0.5, 2.5, 1.6666666666666667, 1.25, 3.3}, out[6];
  assert_int_equal(ng_damage_table(&m, NG_IMPACT_SEPARABLE, st, mag, 1, taus, 6, out, NULL), NG_OK);
  for (int k = 0; k < 6; k++) {
    double ref = osc_ref(w0, s, v, c[0], c[1], taus[k]);
    assert_true(rel(out[k], ref) < 1e-11);
  }
  /* ten sign changes in the window: the signed damage is much smaller than the separable one */
  double sg[6];
  assert_int_equal(ng_damage_table(&m, NG_IMPACT_SIGNED, st, mag, 1, taus, 6, sg, NULL), NG_OK);
  /* signed: int x1 = x0(tau), int x0 from the closed form (x0 >= 0) */
  for (int k = 0; k < 6; k++) {
    double t = taus[k], wd = sqrt(w0 * w0 - s * s);
    double x0 = v / (w0 * w0) * (1 - exp(-s * t) * (cos(wd * t) + s / wd * sin(wd * t)));
    double ref = osc_ref(w0, s, v, c[0], 0.0, t) + c[1] * x0;
    assert_true(fabs(sg[k] - ref) < 1e-12 * out[k]);
  }
  /* a negative weight enters as c_i |x_i| */
  d.states[1].cost_weight = -1.3;
  assert_int_equal(ng_damage_table(&m, NG_IMPACT_SEPARABLE, st, mag, 1, taus, 1, out, NULL), NG_OK);
  assert_true(rel(out[0], osc_ref(w0, s, v, c[0], -1.3, 5.0)) < 1e-11);
  ng_model_free(&m);
  ng_descriptor_free(&d);
}

static void test_joint_with_one_attack_detected_at_window_end_equals_separable(void **state) {
  (void)state;
  double w0 = 2 * NG_PI, s = 0.25;
  double E[2] = {1, 1}, A[4] = {0, 1, -w0 * w0, -2 * s}, c[2] = {0.7, 1.3};
  ng_descriptor d;
  ng_model m;
  make(&d, 2, E, A, c);
  assert_int_equal(ng_model_init(&m, &d, NULL), NG_OK);
  size_t st[1] = {1};
  double mag[1] = {-0.9}, T = 5.0, sep, joint;
  assert_int_equal(ng_damage_table(&m, NG_IMPACT_SEPARABLE, st, mag, 1, &T, 1, &sep, NULL), NG_OK);
  double tau = T;
  assert_int_equal(ng_damage_joint(&m, st, mag, &tau, 1, T, &joint, NULL), NG_OK);
  assert_true(rel(joint, sep) < 1e-12);
  assert_true(rel(sep, osc_ref(w0, s, -0.9, c[0], c[1], T)) < 1e-11);
  /* detection after the window is cut at the window */
  tau = 7.0;
  assert_int_equal(ng_damage_joint(&m, st, mag, &tau, 1, T, &joint, NULL), NG_OK);
  assert_true(rel(joint, sep) < 1e-12);
  ng_model_free(&m);
  ng_descriptor_free(&d);
}

/* x' = -a x from x0 over [0, L]: int = x0 (1 - e^{-a L}) / a. */
static double scalar_pulse(double a, double v, double tau, double T) {
  double x_tau = v / a * (-expm1(-a * tau));
  return scalar_D(a, v, tau) + x_tau * (-expm1(-a * (T - tau))) / a;
}

static void test_joint_of_two_attacks_on_positive_system_adds_closed_forms(void **state) {
  (void)state;
  /* decoupled, nonnegative responses: the |.| is inactive and the joint damage is the sum of two
   * pulse responses that each relax after detection */
  double a0 = 0.8, a1 = 3.0, E[2] = {1, 2}, A[4] = {-a0, 0, 0, -2 * a1}, c[2] = {1.0, 0.5};
  ng_descriptor d;
  ng_model m;
  make(&d, 2, E, A, c);
  assert_int_equal(ng_model_init(&m, &d, NULL), NG_OK);
  size_t st[2] = {1, 0};
  double mag[2] = {1.2, 0.4}, taus[2] = {0.7, 2.5}, T = 5.0, joint;
  assert_int_equal(ng_damage_joint(&m, st, mag, taus, 2, T, &joint, NULL), NG_OK);
  /* state 1: E = 2, so x1' = -a1 x1 + v/2 */
  double ref =
      c[1] * scalar_pulse(a1, mag[0] / 2, taus[0], T) + c[0] * scalar_pulse(a0, mag[1], taus[1], T);
  assert_true(rel(joint, ref) < 1e-12);
  ng_model_free(&m);
  ng_descriptor_free(&d);
}

static void test_signed_equals_separable_when_weighted_states_stay_nonnegative(void **state) {
  (void)state;
  /* a coupled Metzler system (nonnegative exponential) with an algebraic output: every c_i x_i
   * stays >= 0 under a positive attack */
  double E[3] = {1, 1, 0}, A[9] = {-1.0, 0.5, 0, 0.3, -2.0, 0, 1.0, 2.0, -1.0}, c[3] = {1, 2, 0.5};
  ng_descriptor d;
  ng_model m;
  make(&d, 3, E, A, c);
  assert_int_equal(ng_model_init(&m, &d, NULL), NG_OK);
  size_t st[3] = {0, 1, 2};
  double mag[3] = {1.0, 0.5, 2.0}, taus[3] = {5.0, 1.0, 0.3}, sep[9], sg[9];
  assert_int_equal(ng_damage_table(&m, NG_IMPACT_SEPARABLE, st, mag, 3, taus, 3, sep, NULL), NG_OK);
  assert_int_equal(ng_damage_table(&m, NG_IMPACT_SIGNED, st, mag, 3, taus, 3, sg, NULL), NG_OK);
  for (int k = 0; k < 9; k++)
    assert_true(rel(sep[k], sg[k]) < 1e-12);
  ng_model_free(&m);
  ng_descriptor_free(&d);
}

static void test_defective_model_uses_exact_exponentials_and_finds_root(void **state) {
  (void)state;
  /* Jordan block x0' = -x0 + x1, x1' = -x1 + v, and x2 = x0 - x1/2 algebraic:
   * x2 = v (1/2 - e^{-t}/2 - t e^{-t}) is negative until e^t = 1 + 2t, then positive. */
  double E[3] = {1, 1, 0}, A[9] = {-1, 1, 0, 0, -1, 0, 1, -0.5, -1}, c[3] = {0, 0, 1};
  ng_descriptor d;
  ng_model m;
  make(&d, 3, E, A, c);
  assert_int_equal(ng_model_init(&m, &d, NULL), NG_OK);
  double r = 1.25;
  for (int it = 0; it < 50; it++)
    r -= (exp(r) - 1 - 2 * r) / (exp(r) - 2);
  double v = 1.0;
#define P(t) (0.5 * (t) + ((t) + 1.5) * exp(-(t)))
  size_t st[1] = {1};
  double mag[1] = {v}, taus[3] = {0.5, 3.0, r}, out[3], sg[3];
  assert_int_equal(ng_damage_table(&m, NG_IMPACT_SEPARABLE, st, mag, 1, taus, 3, out, NULL), NG_OK);
  assert_int_equal(ng_damage_table(&m, NG_IMPACT_SIGNED, st, mag, 1, taus, 3, sg, NULL), NG_OK);
  double neg = fabs(P(r) - P(0.0));
  assert_true(rel(out[0], fabs(P(0.5) - P(0.0))) < 1e-11);
  assert_true(rel(out[1], neg + fabs(P(3.0) - P(r))) < 1e-11);
  assert_true(rel(out[2], neg) < 1e-11);
  assert_true(rel(sg[1], P(3.0) - P(0.0)) < 1e-11);
  double joint, tau = 3.0;
  assert_int_equal(ng_damage_joint(&m, st, mag, &tau, 1, 3.0, &joint, NULL), NG_OK);
  assert_true(rel(joint, out[1]) < 1e-11);
#undef P
  ng_model_free(&m);
  ng_descriptor_free(&d);
}

static void test_damage_rejects_bad_arguments_with_pointers(void **state) {
  (void)state;
  double E[1] = {1}, A[1] = {-1}, c[1] = {1};
  ng_descriptor d;
  ng_model m;
  ng_error err;
  make(&d, 1, E, A, c);
  assert_int_equal(ng_model_init(&m, &d, NULL), NG_OK);
  size_t st[1] = {3};
  double mag[1] = {1}, tau[1] = {1}, out[1];
  ng_error_init(&err);
  assert_int_equal(ng_damage_table(&m, NG_IMPACT_SEPARABLE, st, mag, 1, tau, 1, out, &err),
                   NG_EINVAL);
  assert_string_equal(err.pointer, "/states/0");
  st[0] = 0;
  tau[0] = -1;
  ng_error_init(&err);
  assert_int_equal(ng_damage_table(&m, NG_IMPACT_SEPARABLE, st, mag, 1, tau, 1, out, &err),
                   NG_EINVAL);
  assert_string_equal(err.pointer, "/taus_s/0");
  ng_error_init(&err);
  assert_int_equal(ng_damage_table(&m, NG_IMPACT_JOINT, st, mag, 1, tau, 1, out, &err), NG_EINVAL);
  ng_model_free(&m);
  ng_descriptor_free(&d);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_scalar_decay_damage_matches_closed_form),
      cmocka_unit_test(test_damped_oscillator_damage_matches_piecewise_closed_form),
      cmocka_unit_test(test_joint_with_one_attack_detected_at_window_end_equals_separable),
      cmocka_unit_test(test_joint_of_two_attacks_on_positive_system_adds_closed_forms),
      cmocka_unit_test(test_signed_equals_separable_when_weighted_states_stay_nonnegative),
      cmocka_unit_test(test_defective_model_uses_exact_exponentials_and_finds_root),
      cmocka_unit_test(test_damage_rejects_bad_arguments_with_pointers),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
