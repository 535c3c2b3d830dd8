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

/* The cost model by hand: 3.3e-9 (1.4 nd^3 + 0.45 (na^3 + na^2 nd + na nd^2) + nw nd^2 / 40). */
static void test_estimate_follows_the_cubic_cost_model(void **state) {
  (void)state;
  ng_descriptor d;
  diagonal(&d, 1000, 1000, false); /* all differential, none weighted: 3.3e-9 * 1.4e9 = 4.62 s */
  assert_true(fabs(ng_model_analysis_estimate_s(&d) - 4.62) < 1e-9);
  ng_descriptor_free(&d);
  /* 600 differential, 400 algebraic, all weighted: units 1.4 * 2.16e8 + 0.45 * (6.4e7 + 9.6e7 +
   * 1.44e8) + 1000 * 3.6e5 / 40 = 3.024e8 + 1.368e8 + 9e6 = 4.482e8 */
  diagonal(&d, 1000, 600, true);
  assert_true(fabs(ng_model_analysis_estimate_s(&d) - 3.3e-9 * 4.482e8) < 1e-9);
  ng_descriptor_free(&d);
}

/* 800 differential states would take about 2.4 s: refused within 0.5 s with a 422 naming the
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
  assert_non_null(strstr(p.detail, "would take about 2.4 s"));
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
      cmocka_unit_test(test_estimate_follows_the_cubic_cost_model),
      cmocka_unit_test(test_analysis_over_the_budget_is_refused_with_its_estimate),
      cmocka_unit_test(test_small_analysis_runs_even_on_a_tiny_budget),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
