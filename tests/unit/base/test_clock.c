/* test_clock.c: core's one monotonic clock against clock_gettime(CLOCK_MONOTONIC). */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <time.h>

#include <cmocka.h>

#include "base/clock.h"
#include "model/damage.h"

static double monotonic_s(void) {
  struct timespec ts;
  assert_int_equal(clock_gettime(CLOCK_MONOTONIC, &ts), 0);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

/* ng_clock_s is CLOCK_MONOTONIC in seconds: it lies between two direct readings taken around it
 * (one microsecond of slack for the rounding of either conversion to a double). */
static void test_clock_reads_the_monotonic_clock_in_seconds(void **state) {
  (void)state;
  double before = monotonic_s(), t = ng_clock_s(), after = monotonic_s();
  assert_true(before - 1e-6 <= t && t <= after + 1e-6);
}

/* core has one monotonic clock: ng_clock_s (base/clock.h); ng_damage_clock_s is the same one. */
static void test_core_has_one_clock(void **state) {
  (void)state;
  double a = ng_clock_s(), b = ng_damage_clock_s(), c = ng_clock_s();
  assert_true(a <= b && b <= c);
  assert_true(c - a < 1.0);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_clock_reads_the_monotonic_clock_in_seconds),
      cmocka_unit_test(test_core_has_one_clock),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
