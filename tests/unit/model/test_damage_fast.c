/* test_damage_fast.c: the fast damage table (ng_damage_table) against the reference evaluator
 * (ng_damage_table_reference) on the embedded coupled examples. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>
#include <jansson.h>
#include <math.h>
#include <stdbool.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "api/model_json.h"
#include "api/problem.h"
#include "model/damage.h"
#include "model/model.h"

/* Decodes and analyses the embedded example name. */
static void load_example(const char *name, ng_descriptor *d, ng_model *m) {
  json_t *net = json_pack("{s:s}", "example", name);
  assert_non_null(net);
  ng_problem p;
  ng_problem_init(&p);
  ng_network_info info;
  memset(&info, 0, sizeof info);
  bool ok = ng_api_decode_network(&p, net, "/network", d, &info);
  if (!ok)
    fprintf(stderr, "%s: %s\n", name, p.detail);
  assert_true(ok);
  json_decref(info.diagnostics);
  ng_problem_clear(&p);
  json_decref(net);
  ng_error err;
  ng_error_init(&err);
  assert_int_equal(ng_model_init(m, d, &err), NG_OK);
  assert_true(m->modes.usable);
}

/* The table of every stride-th attackable state at the detection times of the paper's game (a
 * 5 s window, 1200 connections in quanta of 100: tau = 5 / (100 l), l = 1..12) by both
 * evaluators. *rel: the largest relative difference among the entries of at least 1e-3 of their
 * column's largest (the damages an attacker weighs); *abs: the largest difference of any entry
 * relative to its column's largest (entries at the rounding level of their own modal terms, where
 * the reference integrates |rounding noise| and the fast evaluator does not). Returns the number
 * of entries compared. */
static size_t compare(const ng_model *m, ng_impact impact, size_t stride, double *rel,
                      double *abs) {
  const ng_descriptor *d = m->d;
  size_t *st = calloc(d->n, sizeof *st);
  double *mag = calloc(d->n, sizeof *mag);
  assert_non_null(st);
  assert_non_null(mag);
  size_t ns = 0, seen = 0;
  for (size_t i = 0; i < d->n; i++)
    if (d->states[i].attackable && seen++ % stride == 0) {
      st[ns] = i;
      mag[ns] = ns % 2 ? -0.5 : 1.0; /* both signs of attack */
      ns++;
    }
  enum { NT = 12 };
  double taus[NT];
  for (int l = 0; l < NT; l++)
    taus[l] = 5.0 / (100.0 * (l + 1));
  double *fast = calloc(ns * NT, sizeof *fast), *ref = calloc(ns * NT, sizeof *ref);
  assert_non_null(fast);
  assert_non_null(ref);
  ng_error err;
  ng_error_init(&err);
  assert_int_equal(ng_damage_table(m, impact, st, mag, ns, taus, NT, fast, &err), NG_OK);
  assert_int_equal(ng_damage_table_reference(m, impact, st, mag, ns, taus, NT, ref, &err), NG_OK);
  size_t nonzero = 0;
  double colmax[NT] = {0};
  for (size_t r = 0; r < ns; r++)
    for (int k = 0; k < NT; k++)
      colmax[k] = fmax(colmax[k], fabs(ref[r * NT + k]));
  *rel = *abs = 0.0;
  for (size_t r = 0; r < ns; r++)
    for (int k = 0; k < NT; k++) {
      double a = fast[r * NT + k], b = ref[r * NT + k];
      assert_true(colmax[k] > 0.0);
      *abs = fmax(*abs, fabs(a - b) / colmax[k]);
      if (fabs(b) >= 1e-3 * colmax[k])
        *rel = fmax(*rel, fabs(a - b) / fabs(b));
      nonzero += b != 0.0;
    }
  assert_true(nonzero > ns * NT / 2); /* the examples' attacks do damage */
  free(st);
  free(mag);
  free(fast);
  free(ref);
  return ns * NT;
}

/* Checks both evaluators' tables of m agree: 1e-9 relative on the damages that matter, 1e-10 of
 * the column's largest on every entry (observed: about 1e-11). */
static void check(const ng_model *m, const char *what, ng_impact impact, size_t stride) {
  double rel, abs;
  size_t n = compare(m, impact, stride, &rel, &abs);
  fprintf(stderr, "%s: %zu entries, relative difference %.3g, against the column's largest %.3g\n",
          what, n, rel, abs);
  assert_true(rel <= 1e-9);
  assert_true(abs <= 1e-10);
}

/* case118 + gaslib-40-E + Net3: power, gas and water states, separable and signed. */
static void test_fast_table_matches_reference_on_gas_power_water(void **state) {
  (void)state;
  ng_descriptor d;
  ng_model m;
  load_example("gas-power-water", &d, &m);
  check(&m, "gas-power-water separable", NG_IMPACT_SEPARABLE, 3);
  check(&m, "gas-power-water signed", NG_IMPACT_SIGNED, 3);
  ng_model_free(&m);
  ng_descriptor_free(&d);
}

/* NG146 + EP36, where most weighted outputs of an attack sit at their rounding level. */
static void test_fast_table_matches_reference_on_northeast(void **state) {
  (void)state;
  ng_descriptor d;
  ng_model m;
  load_example("northeast", &d, &m);
  check(&m, "northeast separable", NG_IMPACT_SEPARABLE, 7);
  ng_model_free(&m);
  ng_descriptor_free(&d);
}

/* gas-power-water with every state attackable and weighed, algebraic ones too: an algebraic
 * attack moves the algebraic states at once (J u), so the fast table's solves for a chunk of
 * states must give each state its own jump; more than one chunk of states is attacked. */
static void test_fast_table_matches_reference_attacking_algebraic_states(void **state) {
  (void)state;
  ng_descriptor d, d2;
  ng_model m, m2;
  load_example("gas-power-water", &d, &m);
  assert_int_equal(ng_descriptor_copy(&d2, &d, NULL), NG_OK);
  size_t n_alg = 0;
  for (size_t i = 0; i < d2.n; i++) {
    d2.states[i].attackable = true;
    d2.states[i].cost_weight = 0.5 + (double)(i % 7) / 7.0;
    n_alg += d2.E[i] == 0.0;
  }
  ng_error err;
  ng_error_init(&err);
  assert_int_equal(ng_model_init(&m2, &d2, &err), NG_OK);
  assert_true(m2.modes.usable);
  assert_true(n_alg > 0 && n_alg < d2.n);
  assert_true(d2.n / 3 > 64); /* more than one chunk of states per solve */
  check(&m2, "gas-power-water, every state attacked, separable", NG_IMPACT_SEPARABLE, 3);
  check(&m2, "gas-power-water, every state attacked, signed", NG_IMPACT_SIGNED, 3);
  ng_model_free(&m2);
  ng_descriptor_free(&d2);
  ng_model_free(&m);
  ng_descriptor_free(&d);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_fast_table_matches_reference_on_gas_power_water),
      cmocka_unit_test(test_fast_table_matches_reference_on_northeast),
      cmocka_unit_test(test_fast_table_matches_reference_attacking_algebraic_states),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
