/* test_analysis_budget.c: the analysis of a large model is estimated before it starts and refused
 * when it would outlast the request's time (ng_api_analyse_network_within), with the estimate of
 * ng_model_analysis_estimate_s. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "api/model_json.h"
#include "api/problem.h"
#include "model/model.h"

/* n states, the first nd differential (E = 1), every weighted when weighted; A = -I. */
static void diagonal(ng_descriptor *d, size_t n, size_t nd, bool weighted) {
  assert_int_equal(ng_descriptor_alloc(d, n, 1, NULL), NG_OK);
  snprintf(d->subsystems[0].name, NG_NAME_MAX, "s0");
  ng_triplets t;
  ng_triplets_init(&t);
  for (size_t i = 0; i < n; i++) {
    snprintf(d->states[i].name, NG_NAME_MAX, "x%zu", i);
    d->E[i] = i < nd ? 1.0 : 0.0;
    ng_triplets_add(&t, i, i, -1.0);
    d->states[i].cost_weight = weighted ? 1.0 : 0.0;
  }
  assert_int_equal(ng_descriptor_set_A(d, &t, NULL), NG_OK);
  ng_triplets_free(&t);
}

/* The cost model by hand: 3.3e-9 (0.6 nd^3 + nw nd^2 / 40 + flops(LU) + (nd + nw + 8) (2 nnz(LU)
 * + na + nnz)), with AMD's counts for a diagonal A_aa: no entry below the diagonal, so nnz(LU) =
 * na and no flops. */
static void test_estimate_follows_the_cost_model(void **state) {
  (void)state;
  ng_descriptor d;
  diagonal(&d, 1000, 1000, false); /* all differential, none weighted: 0.6e9 + 1008 * 1000 */
  assert_true(fabs(ng_model_analysis_estimate_s(&d) - 3.3e-9 * 6.01008e8) < 1e-9);
  ng_descriptor_free(&d);
  /* 600 differential, 400 algebraic, all weighted: 0.6 * 2.16e8 + 1000 * 3.6e5 / 40 + 0 +
   * 1608 * (2 * 400 + 400 + 1000) = 1.296e8 + 9e6 + 3.5376e6 = 1.421376e8. A dense factor of the
   * 400 algebraic states would have added 4.3e7 flops and 1608 * 3.2e5 passes: AMD saw it is
   * diagonal. */
  diagonal(&d, 1000, 600, true);
  assert_true(fabs(ng_model_analysis_estimate_s(&d) - 3.3e-9 * 1.421376e8) < 1e-9);
  ng_descriptor_free(&d);
}

/* 800 differential states would take about 1.1 s (0.6 * 800^3 + 800 * 800^2 / 40 + 1608 * 800
 * units): refused within 0.5 s with a 422 naming the
 * estimate, at the network's source pointer, and the model left empty. */
static void test_analysis_over_the_budget_is_refused_with_its_estimate(void **state) {
  (void)state;
  ng_descriptor d;
  diagonal(&d, 800, 800, true);
  ng_network_info info;
  memset(&info, 0, sizeof info);
  snprintf(info.source, sizeof info.source, "/network/components");
  ng_problem p;
  ng_problem_init(&p);
  ng_model m;
  assert_false(ng_api_analyse_network_within(&p, &d, &info, 0.5, &m));
  assert_int_equal(p.status, 422);
  assert_non_null(strstr(p.detail, "would take about 1.1 s"));
  assert_non_null(strstr(p.detail, "/v1/jobs"));
  assert_null(m.F);
  ng_problem_clear(&p);
  ng_descriptor_free(&d);
}

/* A small model (estimated far under a second) is analysed whatever the budget left. */
static void test_small_analysis_runs_even_on_a_tiny_budget(void **state) {
  (void)state;
  ng_descriptor d;
  diagonal(&d, 20, 12, true);
  ng_network_info info;
  memset(&info, 0, sizeof info);
  ng_problem p;
  ng_problem_init(&p);
  ng_model m;
  assert_true(ng_api_analyse_network_within(&p, &d, &info, 1e-9, &m));
  assert_int_equal(m.nd, 12);
  assert_true(m.spectral_abscissa == -1.0);
  ng_model_free(&m);
  ng_problem_clear(&p);
  ng_descriptor_free(&d);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_estimate_follows_the_cost_model),
      cmocka_unit_test(test_analysis_over_the_budget_is_refused_with_its_estimate),
      cmocka_unit_test(test_small_analysis_runs_even_on_a_tiny_budget),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
