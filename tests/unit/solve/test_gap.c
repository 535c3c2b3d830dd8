/* test_gap.c: the certificate gap, including games whose value is zero. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>

#include <cmocka.h>

#include <math.h>

#include "solve/gap.h"
#include "solve/lp.h"

static void test_gap_is_relative_to_the_larger_bound(void **state) {
  (void)state;
  assert_float_equal(ng_gap_relative(99.0, 100.0, 100.0), 0.01, 1e-15);
  assert_float_equal(ng_gap_relative(-100.0, -99.0, 100.0), 0.01, 1e-15);
}

static void test_gap_clamps_crossed_bounds_to_zero(void **state) {
  (void)state;
  assert_true(ng_gap_relative(1.0 + 1e-15, 1.0, 1.0) == 0.0);
}

static void test_gap_of_a_zero_value_is_floored_at_the_payoff_scale(void **state) {
  (void)state;
  /* rounding noise around a value of 0: exact against a payoff scale of 1 */
  assert_true(ng_gap_relative(0.0, 1e-17, 1.0) <= 1e-9);
  /* a real gap of 1e-3 of the payoff scale is not */
  assert_true(ng_gap_relative(0.0, 1e-3, 1.0) > 1e-9);
  /* without a scale the same noise is a gap of 1 */
  assert_float_equal(ng_gap_relative(0.0, 1e-17, 0.0), 1.0, 1e-12);
}

/* An antisymmetric game has value 0; with entries a, b, c as below its unique equilibrium is
 * proportional to (c, b, a) for both players: irrational here, so no rounding trick can make the
 * certificate close exactly. */
static void test_zero_value_game_with_irrational_mixture_certifies_exact(void **state) {
  (void)state;
  double a = 1.0, b = sqrt(2.0), c = sqrt(3.0);
  double P[9] = {0.0, a, -b, -a, 0.0, c, b, -c, 0.0};
  ng_lp_params p;
  ng_lp_params_init(&p);
  ng_matrix_solution s;
  ng_error err;
  ng_error_init(&err);
  assert_int_equal(ng_lp_matrix_game(P, 3, 3, &p, &s, &err), NG_OK);
  double sum = a + b + c;
  assert_float_equal(s.value, 0.0, 1e-12);
  assert_float_equal(s.row[0], c / sum, 1e-9);
  assert_float_equal(s.row[1], b / sum, 1e-9);
  assert_float_equal(s.row[2], a / sum, 1e-9);
  assert_float_equal(s.col[0], c / sum, 1e-9);
  assert_true(s.exact);
  ng_matrix_solution_free(&s);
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
  /* finite bounds keep their meaning (solve/gap.h) */
  double up = 1.0 + 1e-12;
  assert_true(fabs(ng_gap_relative(1.0, up, 1.0) - (up - 1.0) / up) <= 1e-15 * 1e-12);
  assert_true(ng_gap_relative(0.0, 1e-16, 1.0) <= NG_EXACT_GAP);
  assert_true(ng_gap_relative(2.0, 1.0, 1.0) == 0.0);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_gap_is_relative_to_the_larger_bound),
      cmocka_unit_test(test_gap_clamps_crossed_bounds_to_zero),
      cmocka_unit_test(test_gap_of_a_zero_value_is_floored_at_the_payoff_scale),
      cmocka_unit_test(test_zero_value_game_with_irrational_mixture_certifies_exact),
      cmocka_unit_test(test_gap_of_nan_or_infinite_bounds_is_not_exact),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
