/* test_damage.c: separable, signed and joint damage against closed forms and each other. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>
#include <math.h>
#include <stdbool.h>
#include <stdio.h>
#include <string.h>

#include "base/progress.h"
#include "fixtures.h"
#include "model/damage.h"
#include "model/model.h"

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
  assert_int_equal(ng_descriptor_set_A_dense(d, A, NULL), NG_OK);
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

/* x0' = -a x0 + b x1, 0 = c x0 - d x1 (+ the attack on either): with lam = a - b c / d, attacking
 * the algebraic x1 with v gives x0 = K (1 - e^{-lam t}), K = b v / (d lam), and x1 = (c x0 + v) /
 * d, which jumps to v / d at t = 0+ and keeps its sign (1 + c b / (d lam) > 0); attacking x0 gives
 * x0 = v / lam (1 - e^{-lam t}), x1 = c x0 / d. With I(tau) = tau - (1 - e^{-lam tau}) / lam:
 *   algebraic: D = c0 |K| I + c1 |v tau + c K I| / d,   differential: D = (c0 + c1 |c| / d) |v| /
 * lam I, and the signed damages the same without the |.|. One table holds both kinds of attack,
 * each more than once, so the fast table's solves for many states are checked against them. */
static void test_algebraic_and_differential_attacks_match_closed_forms(void **state) {
  (void)state;
  double a = 1.0, b = 2.0, cc = -0.5, dd = 4.0, lam = a - b * cc / dd;
  double E[2] = {1, 0}, A[4] = {-a, b, cc, -dd}, c[2] = {1.0, 0.7};
  ng_descriptor d;
  ng_model m;
  make(&d, 2, E, A, c);
  assert_int_equal(ng_model_init(&m, &d, NULL), NG_OK);
  enum { NS = 4, NT = 3 };
  size_t st[NS] = {1, 0, 1, 0};
  double mag[NS] = {1.5, -0.8, -2.0, 0.3}, taus[NT] = {0.5, 5.0, 2.0}, sep[NS * NT], sg[NS * NT];
  assert_int_equal(ng_damage_table(&m, NG_IMPACT_SEPARABLE, st, mag, NS, taus, NT, sep, NULL),
                   NG_OK);
  assert_int_equal(ng_damage_table(&m, NG_IMPACT_SIGNED, st, mag, NS, taus, NT, sg, NULL), NG_OK);
  for (int s = 0; s < NS; s++)
    for (int k = 0; k < NT; k++) {
      double v = mag[s], tau = taus[k], I = tau + expm1(-lam * tau) / lam, ref_sep, ref_sg;
      if (st[s] == 1) {
        double K = b * v / (dd * lam), ix1 = (v * tau + cc * K * I) / dd;
        ref_sep = c[0] * fabs(K) * I + c[1] * fabs(ix1);
        ref_sg = c[0] * K * I + c[1] * ix1;
      } else {
        ref_sep = (c[0] + c[1] * fabs(cc) / dd) * fabs(v) / lam * I;
        ref_sg = (c[0] + c[1] * cc / dd) * v / lam * I;
      }
      assert_true(rel(sep[s * NT + k], ref_sep) < 1e-12);
      assert_true(rel(sg[s * NT + k], ref_sg) < 1e-12);
    }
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

/* The paper-sized city of examples/ (as /v1/models/assemble gives it): 20 states, 12 of them
 * differential, 6 subsystems; A as (row, column, value) triplets. */
static const struct {
  const char *name;
  size_t subsystem;
  ng_infra infra;
  double cost_weight;
  bool attackable;
} city_states[20] = {
    {"delta.G1", 0, NG_INFRA_POWER, 1.0, true},  {"delta.G2", 0, NG_INFRA_POWER, 0.8, true},
    {"delta.G3", 1, NG_INFRA_POWER, 1.0, true},  {"delta.G4", 1, NG_INFRA_POWER, 0.8, true},
    {"omega.G1", 0, NG_INFRA_POWER, 2.0, true},  {"omega.G2", 0, NG_INFRA_POWER, 1.6, true},
    {"omega.G3", 1, NG_INFRA_POWER, 2.0, true},  {"omega.G4", 1, NG_INFRA_POWER, 1.6, true},
    {"theta.b1", 0, NG_INFRA_POWER, 0.0, false}, {"theta.b2", 0, NG_INFRA_POWER, 0.0, false},
    {"theta.b3", 1, NG_INFRA_POWER, 0.0, false}, {"theta.b4", 1, NG_INFRA_POWER, 0.0, false},
    {"head.gs1", 2, NG_INFRA_GAS, 0.0, true},    {"head.gj1", 2, NG_INFRA_GAS, 0.0, false},
    {"head.gs2", 3, NG_INFRA_GAS, 0.0, true},    {"head.gj2", 3, NG_INFRA_GAS, 0.0, false},
    {"head.wt1", 4, NG_INFRA_WATER, 0.0, true},  {"head.wj1", 4, NG_INFRA_WATER, 0.0, false},
    {"head.wt2", 5, NG_INFRA_WATER, 0.0, true},  {"head.wj2", 5, NG_INFRA_WATER, 0.0, false},
};
static const ng_infra city_subsystems[6] = {NG_INFRA_POWER, NG_INFRA_POWER, NG_INFRA_GAS,
                                            NG_INFRA_GAS,   NG_INFRA_WATER, NG_INFRA_WATER};
static const double city_E[20] = {1.0, 1.0, 1.0,  1.0, 0.08, 0.1, 0.09, 0.11, 0.0, 0.0,
                                  0.0, 0.0, 0.08, 0.0, 0.08, 0.0, 0.1,  0.0,  0.1, 0.0};
static const struct {
  size_t i, j;
  double v;
} city_A[] = {
    {0, 4, 1.0},
    {1, 5, 1.0},
    {2, 6, 1.0},
    {3, 7, 1.0},
    {4, 0, -4.0},
    {4, 4, -0.75},
    {4, 8, 4.0},
    {4, 13, 3.0},
    {4, 17, 0.8999999999999999},
    {5, 1, -5.0},
    {5, 5, -1.0},
    {5, 9, 5.0},
    {5, 17, 0.8999999999999999},
    {6, 2, -4.0},
    {6, 6, -0.75},
    {6, 10, 4.0},
    {6, 15, 3.0},
    {6, 19, 0.8999999999999999},
    {7, 3, -5.0},
    {7, 7, -1.0},
    {7, 11, 5.0},
    {7, 19, 0.8999999999999999},
    {8, 0, 4.0},
    {8, 8, -17.0},
    {8, 9, 10.0},
    {8, 11, 3.0},
    {8, 19, -0.27999999999999997},
    {9, 1, 5.0},
    {9, 8, 10.0},
    {9, 9, -24.0},
    {9, 10, 4.0},
    {9, 13, -0.0014822880618665304},
    {9, 15, 0.0018116854089479815},
    {10, 2, 4.0},
    {10, 9, 4.0},
    {10, 10, -18.0},
    {10, 11, 10.0},
    {10, 17, -0.27999999999999997},
    {11, 3, 5.0},
    {11, 8, 3.0},
    {11, 10, 10.0},
    {11, 11, -23.0},
    {12, 12, -0.2713207481536447},
    {12, 13, 0.17243940882653863},
    {13, 12, 0.18811571871986033},
    {13, 13, -0.6730140680367671},
    {13, 15, 0.0007023612569458442},
    {14, 14, -0.24993703563683034},
    {14, 15, 0.1571032795431505},
    {15, 13, 0.000574659210228418},
    {15, 14, 0.17455919949238946},
    {15, 15, -0.6578056408000963},
    {16, 16, -0.8005051767097111},
    {16, 17, 0.4574315295484064},
    {17, 16, 0.4574315295484064},
    {17, 17, -1.575365371600355},
    {17, 19, 0.11793384205194866},
    {18, 18, -0.8005051767097111},
    {18, 19, 0.4574315295484064},
    {19, 17, 0.11793384205194866},
    {19, 18, 0.4574315295484064},
    {19, 19, -1.575365371600355},
};

/* Reference damages of the city's 12 targets (v = 1) at the 15 detection times of city_taus, and a
 * joint damage, computed by the damage code as of the first exact implementation (each step
 * evaluated from scratch); the shared-grid evaluation must reproduce them to 1e-12. */
static const double city_taus[15] = {0.05,      0.025,     5.0 / 300, 0.0125,  0.01,
                                     5.0 / 600, 5.0 / 700, 5.0,       2.5,     5.0 / 3,
                                     1.25,      1.0,       5.0 / 6,   5.0 / 7, 30.0 / 1100};
static const double city_separable[12][15] = {
    {0.002929377609935667, 0.000535557155375898, 0.00020632337356351241, 0.00010686100549820888,
     6.4801633841366917e-05, 4.3322388175259293e-05, 3.0941573432525795e-05, 12.079897175347439,
     5.7877267414785107, 3.6872241531064849, 2.6315391709566462, 1.9889517174474745,
     1.5520312547039423, 1.2359968210141052, 0.00065990190777217607},
    {0.0026518618819189486, 0.00046965196249153761, 0.0001775401781459714, 9.0812592611626747e-05,
     5.4585076107643123e-05, 3.625270948612588e-05, 2.5760707675328701e-05, 10.339519385997296,
     5.0292384277092612, 3.2515247769189481, 2.3506160611964475, 1.7957770692712482,
     1.4135335079065192, 1.1335097800462319, 0.00058109669194281221},
    {0.0028459214576636712, 0.00052354919992549662, 0.00020259854829120341, 0.00010525346402871173,
     6.3967319976179483e-05, 4.2835189127847327e-05, 3.0632784815777999e-05, 12.071147703546309,
     5.7957361735868975, 3.7006604837188037, 2.6481999613104574, 2.0056927082854248,
     1.5658813412742638, 1.2458809015632422, 0.00064450740101871639},
    {0.0025297247800612497, 0.00045264873608395778, 0.00017232060217660066, 8.857146184334726e-05,
     5.3425463349732237e-05, 3.5576915493754766e-05, 2.533300070320806e-05, 10.299580278091813,
     5.0072527507515634, 3.2357622774563941, 2.3386245693176808, 1.7850800206099158,
     1.4022518842073843, 1.1211804985772535, 0.0005592349677183418},
    {0.027010732258815732, 0.0072594080005981554, 0.0033059548062077753, 0.0018824690424268727,
     0.0012136655470340858, 0.00084696715542890641, 0.00062444717011703958, 4.4452287319224713,
     2.7188480030525666, 2.118497824610877, 1.7805071361156906, 1.5445667707258619,
     1.3623699483903837, 1.2138343516011072, 0.0085822724698451369},
    {0.017147671180128009, 0.0046246073370626245, 0.0021090304858856009, 0.001201824403286362,
     0.00077520278200409831, 0.00054115430736711165, 0.00039907120709572607, 3.3515269321619434,
     2.0387644951724608, 1.578986218725545, 1.3150754744929278, 1.1255300422234582,
     0.97636956311259537, 0.85491809466337843, 0.0054653587035443235},
    {0.024414656760579148, 0.0065080617303381171, 0.0029554806762722863, 0.0016805201321529596,
     0.0010825398509987721, 0.00075502851264884073, 0.00055643561111345529, 4.3896118959903774,
     2.6858906370310236, 2.0946138259876732, 1.7638983223569045, 1.5337671018671466,
     1.3544738516007646, 1.2061989205792716, 0.0076998560207338059},
    {0.015814469512220465, 0.0042353433937051656, 0.0019268439310419661, 0.0010966614952980418,
     0.00070684695357239066, 0.00049319187778799683, 0.00036357245239619363, 3.3071409997036425,
     2.012506137581151, 1.5601241392010152, 1.3016370865888098, 1.1154179803882083,
     0.96771048321349773, 0.84656763526940426, 0.0050085905850699849},
    {0.0047272666686481706, 0.00063498827323431946, 0.00019274424250635981, 8.2307510799913079e-05,
     4.2450274582870515e-05, 2.4686079550347579e-05, 1.5599918371801652e-05, 15.789726557969816,
     9.2429282898084164, 6.7598380012821844, 5.2062695289549819, 4.0885186396566295,
     3.2528190330697244, 2.6177386956029975, 0.0008189897432485777},
    {0.0040532458483871388, 0.00054044224986341417, 0.00016363051369453797, 6.978316166083849e-05,
     3.5962076341601937e-05, 2.0901857587266319e-05, 1.3203548610345455e-05, 15.807226797756776,
     9.221203439750326, 6.7104607739024065, 5.1391836272608797, 4.0090948809357849,
     3.165337039693386, 2.5268306079689689, 0.00069752242145400788},
    {0.0018187511233123559, 0.00025066796613605591, 7.6741096639240138e-05, 3.2909795009193724e-05,
     1.701637164857948e-05, 9.9122599400131408e-06, 6.2714564568031224e-06, 2.9084352612323365,
     1.745738242672624, 1.3301649366651971, 1.0807726901246795, 0.8960682826825338,
     0.74936341260918082, 0.63033825593030901, 0.00032254962001232923},
    {0.0016645325437215611, 0.00022813700849809741, 6.9710923157239246e-05, 2.9866398157000508e-05,
     1.5433859465311569e-05, 8.9869663672563293e-06, 5.6844604886164581e-06, 2.8676366590746278,
     1.7222019769804031, 1.3140619025364313, 1.0701078970226721, 0.88821107352418049,
     0.74206120608227444, 0.62252296831371434, 0.00029370865174071397},
};
/* The signed references of the rows where they differ from the separable ones (rows 0-3, 8, 10
 * and 11); in the other rows the weighted states stay nonnegative and the signed damage is the
 * separable one, so city_signed_ref takes those from city_separable. */
static const double city_signed_differs[7][15] = {
    {0.00048455552903184346, 0.00021143446482866653, 0.00010838797391506911, 6.5138292859850193e-05,
     4.3313885292008636e-05, 3.083862035439078e-05, 2.3058087157727828e-05, -6.6109680099849495,
     -2.9049515058713151, -1.6835581077053705, -1.0943144386895858, -0.7598266402450724,
     -0.55092018961846012, -0.41194685707387246, 0.00024134497126024383},
    {0.00061309777577971429, 0.00019837888514508755, 9.5470974663094163e-05, 5.5827100038706268e-05,
     3.6560195528792141e-05, 2.5778089045522261e-05, 1.9144783427260217e-05, -4.5961121874125235,
     -1.9079765411199532, -1.0288866726440282, -0.61528208659954964, -0.39130312833473246,
     -0.26055166625688853, -0.18007548669838835, 0.00023090554420307608},
    {0.00059783948712576829, 0.00022733890661855686, 0.00011328520595686708, 6.7244337735971102e-05,
     4.4404650171774414e-05, 3.1474703404348674e-05, 2.3460848871118863e-05, -6.6465984332092418,
     -2.9235420837944606, -1.695086110014391, -1.0999634822306492, -0.75971126380767739,
     -0.54602052316803174, -0.40376254999566297, 0.00026177733841327297},
    {0.00067117234443681527, 0.00020669056146308933, 9.8047188721040807e-05, 5.6938687519023445e-05,
     3.7137066327194544e-05, 2.6114944848744113e-05, 1.9358282304717319e-05, -4.6360507112358755,
     -1.9297506539063629, -1.0431071090048789, -0.62331787070035427, -0.39434969684253129,
     -0.26017354778116708, -0.1775884939039219, 0.00024156451329246473},
    {0.0047272576053965639, 0.00063497920998271278, 0.00019273518060568143, 8.2298891365329845e-05,
     4.2444083795025384e-05, 2.4681815969906846e-05, 1.5596966050733411e-05, 15.789726548906566,
     9.2429282807451649, 6.7598379922189329, 5.2062695198917304, 4.0885186305933781,
     3.2528190240064725, 2.6177386865397461, 0.00081898067999697113},
    {0.0017656357237463287, 0.00024303410885564134, 7.4381493858100293e-05, 3.1893831632321155e-05,
     1.648992132675474e-05, 9.605185550132998e-06, 6.0769955907431891e-06, 2.9076923133509318,
     1.7449952947912191, 1.3294219887837921, 1.0800297422432745, 0.89532533480112875,
     0.74862046472777577, 0.62959530804890396, 0.00031275594921810598},
    {0.0015952575363669505, 0.00021821843378144051, 6.6645508111244916e-05, 2.8546351966813937e-05,
     1.4749738807427404e-05, 8.5878741532488279e-06, 5.4317016673984284e-06, 2.8663768413976047,
     1.7209421593033796, 1.3128020848594077, 1.0688480793456485, 0.88695125584715695,
     0.74080138840525089, 0.62126315063669069, 0.00028098220553438578},
};
static const int city_signed_index[12] = {0, 1, 2, 3, -1, -1, -1, -1, 4, -1, 5, 6};

/* Row r of the signed reference table (15 values, one per city_taus). */
static const double *city_signed_ref(size_t r) {
  int k = city_signed_index[r];
  return k < 0 ? city_separable[r] : city_signed_differs[k];
}
static const double city_joint = 0.81725146042896046;

/* The city descriptor of city_states, city_E, city_A, analysed. */
static void make_city(ng_descriptor *d, ng_model *m) {
  assert_int_equal(ng_descriptor_alloc(d, 20, 6, NULL), NG_OK);
  for (size_t k = 0; k < 6; k++) {
    snprintf(d->subsystems[k].name, NG_NAME_MAX, "s%zu", k);
    d->subsystems[k].infra = city_subsystems[k];
  }
  for (size_t i = 0; i < 20; i++) {
    ng_state *s = &d->states[i];
    snprintf(s->name, NG_NAME_MAX, "%s", city_states[i].name);
    s->subsystem = city_states[i].subsystem;
    s->infra = city_states[i].infra;
    s->cost_weight = city_states[i].cost_weight;
    s->attackable = city_states[i].attackable;
    d->E[i] = city_E[i];
  }
  ng_triplets t;
  ng_triplets_init(&t);
  for (size_t k = 0; k < sizeof city_A / sizeof city_A[0]; k++)
    ng_triplets_add(&t, city_A[k].i, city_A[k].j, city_A[k].v);
  assert_int_equal(ng_descriptor_set_A(d, &t, NULL), NG_OK);
  ng_triplets_free(&t);
  assert_int_equal(ng_model_init(m, d, NULL), NG_OK);
  assert_int_equal(m->nd, 12);
}

static size_t city_targets(size_t *st, double *mag) {
  size_t n = 0;
  for (size_t i = 0; i < 20; i++)
    if (city_states[i].attackable) {
      st[n] = i;
      mag[n++] = 1.0;
    }
  return n;
}

static void test_city_tables_and_joint_reproduce_reference_values(void **state) {
  (void)state;
  ng_descriptor d;
  ng_model m;
  make_city(&d, &m);
  size_t st[12];
  double mag[12], out[12 * 15];
  assert_int_equal(city_targets(st, mag), 12);
  assert_int_equal(ng_damage_table(&m, NG_IMPACT_SEPARABLE, st, mag, 12, city_taus, 15, out, NULL),
                   NG_OK);
  for (size_t r = 0; r < 12; r++)
    for (size_t k = 0; k < 15; k++)
      assert_true(rel(out[r * 15 + k], city_separable[r][k]) <= 1e-12);
  assert_int_equal(ng_damage_table(&m, NG_IMPACT_SIGNED, st, mag, 12, city_taus, 15, out, NULL),
                   NG_OK);
  for (size_t r = 0; r < 12; r++)
    for (size_t k = 0; k < 15; k++)
      assert_true(fabs(out[r * 15 + k] - city_signed_ref(r)[k]) <= 1e-12 * city_separable[r][k]);
  size_t js[5] = {st[4], st[6], st[7], st[9], st[10]};
  double jm[5] = {1, 1, 1, 1, 1}, jt[5] = {0.0125, 0.025, 5.0 / 300, 0.05, 0.0125}, joint;
  assert_int_equal(ng_damage_joint(&m, js, jm, jt, 5, 5.0, &joint, NULL), NG_OK);
  assert_true(rel(joint, city_joint) <= 1e-12);
  ng_model_free(&m);
  ng_descriptor_free(&d);
}

/* A column does not depend on the other detection times of the call (they only add grid
 * points): each tau alone gives the same damage to 1e-12, for the equal allocation's time too. */
static void test_city_table_column_equals_single_tau_table(void **state) {
  (void)state;
  ng_descriptor d;
  ng_model m;
  make_city(&d, &m);
  size_t st[12];
  double mag[12], out[12 * 15], one[12];
  city_targets(st, mag);
  assert_int_equal(ng_damage_table(&m, NG_IMPACT_SEPARABLE, st, mag, 12, city_taus, 15, out, NULL),
                   NG_OK);
  for (size_t k = 0; k < 15; k += 2) {
    assert_int_equal(
        ng_damage_table(&m, NG_IMPACT_SEPARABLE, st, mag, 12, &city_taus[k], 1, one, NULL), NG_OK);
    for (size_t r = 0; r < 12; r++)
      assert_true(rel(one[r], out[r * 15 + k]) <= 1e-12);
  }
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

/* A deadline already past stops a table and a joint damage at once with NG_ETIMEOUT, pointing at
 * the time limit and naming what was being computed. */
static void test_past_deadline_stops_table_and_joint_with_timeout(void **state) {
  (void)state;
  ng_descriptor d;
  ng_model m;
  make_city(&d, &m);
  size_t st[12];
  double mag[12], out[12 * 15], joint = -1.0;
  city_targets(st, mag);
  double past = ng_damage_clock_s() - 1.0;
  ng_error err;
  ng_error_init(&err);
  assert_int_equal(
      ng_damage_table_until(&m, NG_IMPACT_SEPARABLE, st, mag, 12, city_taus, 15, past, out, &err),
      NG_ETIMEOUT);
  assert_int_equal(err.base, NG_BASE_DEADLINE);
  assert_string_equal(err.pointer, "");
  assert_non_null(strstr(err.message, "damage table (state 1 of 12"));
  ng_error_init(&err);
  assert_int_equal(
      ng_damage_table_until(&m, NG_IMPACT_SIGNED, st, mag, 12, city_taus, 15, past, out, &err),
      NG_ETIMEOUT);
  double jt[2] = {0.0125, 0.05};
  ng_error_init(&err);
  assert_int_equal(ng_damage_joint_until(&m, st, mag, jt, 2, 5.0, past, &joint, &err), NG_ETIMEOUT);
  assert_int_equal(err.base, NG_BASE_DEADLINE);
  assert_string_equal(err.pointer, "");
  assert_non_null(strstr(err.message, "joint damage of 2 attacks"));
  assert_true(joint == 0.0);
  ng_model_free(&m);
  ng_descriptor_free(&d);
}

/* A deadline far ahead changes nothing: tables and joint damages are bitwise those without. */
static void test_generous_deadline_leaves_damages_bitwise_unchanged(void **state) {
  (void)state;
  ng_descriptor d;
  ng_model m;
  make_city(&d, &m);
  size_t st[12];
  double mag[12], ref[12 * 15], out[12 * 15];
  city_targets(st, mag);
  double later = ng_damage_clock_s() + 3600.0;
  for (int impact = NG_IMPACT_SEPARABLE; impact <= NG_IMPACT_SIGNED; impact++) {
    assert_int_equal(ng_damage_table(&m, (ng_impact)impact, st, mag, 12, city_taus, 15, ref, NULL),
                     NG_OK);
    assert_int_equal(
        ng_damage_table_until(&m, (ng_impact)impact, st, mag, 12, city_taus, 15, later, out, NULL),
        NG_OK);
    assert_memory_equal(ref, out, sizeof ref);
  }
  size_t js[5] = {st[4], st[6], st[7], st[9], st[10]};
  double jm[5] = {1, 1, 1, 1, 1}, jt[5] = {0.0125, 0.025, 5.0 / 300, 0.05, 0.0125}, a, b;
  assert_int_equal(ng_damage_joint(&m, js, jm, jt, 5, 5.0, &a, NULL), NG_OK);
  assert_int_equal(ng_damage_joint_until(&m, js, jm, jt, 5, 5.0, later, &b, NULL), NG_OK);
  assert_true(a == b && rel(b, city_joint) <= 1e-12);
  ng_model_free(&m);
  ng_descriptor_free(&d);
}

/* A table over a long detection time (the city at tau = 1e4 s: about 4e4 grid steps per state,
 * a second unbounded) stops within a few milliseconds of a deadline 20 ms ahead. */
static void test_deadline_inside_a_long_table_stops_it_promptly(void **state) {
  (void)state;
  ng_descriptor d;
  ng_model m;
  make_city(&d, &m);
  size_t st[12];
  double mag[12], taus[2] = {1e4, 5e3}, out[24];
  city_targets(st, mag);
  double t0 = ng_damage_clock_s();
  ng_error err;
  ng_error_init(&err);
  assert_int_equal(
      ng_damage_table_until(&m, NG_IMPACT_SEPARABLE, st, mag, 12, taus, 2, t0 + 0.02, out, &err),
      NG_ETIMEOUT);
  double elapsed = ng_damage_clock_s() - t0;
  assert_true(elapsed >= 0.02 && elapsed < 0.5);
  assert_non_null(strstr(err.message, "detection times up to 10000 s"));
  ng_model_free(&m);
  ng_descriptor_free(&d);
}

/* The step count follows the evaluator's grid: about L omega steps of 1 / omega for an
 * oscillating model (omega = the damped frequency), and 16 steps of L / 16 plus the ramp for a
 * non-oscillating one, whatever L. */
static void test_grid_steps_follow_the_fastest_oscillation(void **state) {
  (void)state;
  double w0 = 2 * NG_PI, sd = 0.25, wd = sqrt(w0 * w0 - sd * sd);
  double E[2] = {1, 1}, A[4] = {0, 1, -w0 * w0, -2 * sd}, c[2] = {0.7, 1.3};
  ng_descriptor d;
  ng_model m;
  make(&d, 2, E, A, c);
  assert_int_equal(ng_model_init(&m, &d, NULL), NG_OK);
  double steps;
  for (double L = 1e2; L <= 1e6; L *= 100) {
    assert_int_equal(ng_damage_grid_steps(&m, L, &steps, NULL), NG_OK);
    assert_true(steps >= L * wd - 1.0 && steps <= L * wd + 30.0);
  }
  assert_int_equal(ng_damage_grid_steps(&m, 0.0, &steps, NULL), NG_OK);
  assert_true(steps == 0.0);
  ng_error err;
  ng_error_init(&err);
  assert_int_equal(ng_damage_grid_steps(&m, -1.0, &steps, &err), NG_EINVAL);
  ng_model_free(&m);
  ng_descriptor_free(&d);
  double a = 1.3, E1[1] = {1}, A1[1] = {-a}, c1[1] = {1};
  make(&d, 1, E1, A1, c1);
  assert_int_equal(ng_model_init(&m, &d, NULL), NG_OK);
  for (double L = 16.0; L <= 1.6e7; L *= 1000) {
    assert_int_equal(ng_damage_grid_steps(&m, L, &steps, NULL), NG_OK);
    /* the ramp doubles from 0.25 / (1024 a) up to L / 16 */
    double ramp = ceil(log2((L / 16.0) / (0.25 / a / 1024.0)));
    assert_true(steps >= 14.0 && steps <= 16.0 + ramp + 1.0);
  }
  ng_model_free(&m);
  ng_descriptor_free(&d);
}

/* An unstable model over a long window: e^{t} overflows double precision. The damage table held
 * NaN (and the game built on it reported value 0 as exact); now the table and the joint damage
 * refuse it at /window_s. */
static void test_overflowing_damage_table_and_joint_are_refused_at_window_s(void **state) {
  (void)state;
  ng_test_model f;
  ng_test_model_scalar_pair(&f, 1.0);
  assert_false(f.m.stable);
  ng_error err;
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
  ng_test_model_free(&f);
}

/* What a bound progress context received: every report in order. */
typedef struct reports {
  size_t n;
  ng_phase phase[64];
  size_t done[64], total[64];
} reports;

static void record(void *user, ng_phase phase, size_t done, size_t total) {
  reports *r = user;
  if (r->n < 64) {
    r->phase[r->n] = phase;
    r->done[r->n] = done;
    r->total[r->n] = total;
  }
  r->n++;
}

/* The damage table reports its attacked states as they finish: 0, 1, ..., 12 of 12 for the
 * city's 12 targets, one report per state and a last one when all are done; reporting changes
 * no value (bitwise the table computed with nothing bound). */
static void test_damage_table_reports_each_state_once_up_to_all(void **state) {
  (void)state;
  ng_descriptor d;
  ng_model m;
  make_city(&d, &m);
  size_t st[12];
  double mag[12], ref[12 * 15], out[12 * 15];
  city_targets(st, mag);
  assert_int_equal(ng_damage_table(&m, NG_IMPACT_SEPARABLE, st, mag, 12, city_taus, 15, ref, NULL),
                   NG_OK);
  reports r = {0};
  ng_progress ctx = {0};
  ctx.report = record;
  ctx.user = &r;
  ng_progress_bind(&ctx);
  int rc = ng_damage_table_until(&m, NG_IMPACT_SEPARABLE, st, mag, 12, city_taus, 15,
                                 ng_damage_clock_s() + 3600.0, out, NULL);
  ng_progress_bind(NULL);
  assert_int_equal(rc, NG_OK);
  assert_int_equal(r.n, 13);
  for (size_t i = 0; i < 13; i++) {
    assert_int_equal(r.phase[i], NG_PHASE_DAMAGE);
    assert_int_equal(r.done[i], i);
    assert_int_equal(r.total[i], 12);
  }
  assert_memory_equal(ref, out, sizeof ref);
  assert_false(ctx.stopped);
  ng_model_free(&m);
  ng_descriptor_free(&d);
}

/* A set cancel flag stops a table and a joint damage at their first check even without a
 * deadline, as a passed deadline would (NG_ETIMEOUT at NG_BASE_DEADLINE), and marks the context
 * stopped; cleared again, the same calls succeed. */
static void test_cancel_flag_stops_table_and_joint_like_a_deadline(void **state) {
  (void)state;
  ng_descriptor d;
  ng_model m;
  make_city(&d, &m);
  size_t st[12];
  double mag[12], out[12 * 15], joint = -1.0, jt[2] = {0.0125, 0.05};
  city_targets(st, mag);
  atomic_bool cancel;
  atomic_init(&cancel, true);
  ng_progress ctx = {0};
  ctx.cancel = &cancel;
  ng_progress_bind(&ctx);
  ng_error err;
  ng_error_init(&err);
  assert_int_equal(
      ng_damage_table_until(&m, NG_IMPACT_SEPARABLE, st, mag, 12, city_taus, 15, 0.0, out, &err),
      NG_ETIMEOUT);
  assert_int_equal(err.base, NG_BASE_DEADLINE);
  assert_non_null(strstr(err.message, "damage table (state 1 of 12"));
  assert_true(ctx.stopped);
  ng_error_init(&err);
  assert_int_equal(ng_damage_joint_until(&m, st, mag, jt, 2, 5.0, 0.0, &joint, &err), NG_ETIMEOUT);
  assert_int_equal(err.base, NG_BASE_DEADLINE);
  atomic_store(&cancel, false);
  assert_int_equal(ng_damage_joint_until(&m, st, mag, jt, 2, 5.0, 0.0, &joint, NULL), NG_OK);
  assert_true(joint > 0.0);
  ng_progress_bind(NULL);
  ng_model_free(&m);
  ng_descriptor_free(&d);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_scalar_decay_damage_matches_closed_form),
      cmocka_unit_test(test_damped_oscillator_damage_matches_piecewise_closed_form),
      cmocka_unit_test(test_joint_with_one_attack_detected_at_window_end_equals_separable),
      cmocka_unit_test(test_joint_of_two_attacks_on_positive_system_adds_closed_forms),
      cmocka_unit_test(test_algebraic_and_differential_attacks_match_closed_forms),
      cmocka_unit_test(test_signed_equals_separable_when_weighted_states_stay_nonnegative),
      cmocka_unit_test(test_defective_model_uses_exact_exponentials_and_finds_root),
      cmocka_unit_test(test_damage_rejects_bad_arguments_with_pointers),
      cmocka_unit_test(test_city_tables_and_joint_reproduce_reference_values),
      cmocka_unit_test(test_city_table_column_equals_single_tau_table),
      cmocka_unit_test(test_past_deadline_stops_table_and_joint_with_timeout),
      cmocka_unit_test(test_damage_table_reports_each_state_once_up_to_all),
      cmocka_unit_test(test_cancel_flag_stops_table_and_joint_like_a_deadline),
      cmocka_unit_test(test_generous_deadline_leaves_damages_bitwise_unchanged),
      cmocka_unit_test(test_deadline_inside_a_long_table_stops_it_promptly),
      cmocka_unit_test(test_grid_steps_follow_the_fastest_oscillation),
      cmocka_unit_test(test_overflowing_damage_table_and_joint_are_refused_at_window_s),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
