/* test_text.c: strict number tokens and bounded warning lists of the file readers. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>

#include <cmocka.h>

#include <string.h>

#include "io/text.h"

static bool parse(const char *s, double *v) {
  return ng_io_parse_double(s, strlen(s), v);
}

static void test_numbers_parse_exactly_as_strtod(void **state) {
  (void)state;
  double v;
  assert_true(parse("100", &v) && v == 100.0);
  assert_true(parse("-0.0005", &v) && v == -0.0005);
  assert_true(parse("1.5e+03", &v) && v == 1500.0);
  assert_true(parse(".25", &v) && v == 0.25);
  /* a token is taken whole: a prefix is no number */
  assert_int_equal(ng_io_parse_double("12.5;", 5, &v), 0);
  assert_true(ng_io_parse_double("12.5;", 4, &v) && v == 12.5);
}

static void test_non_numbers_and_non_finite_values_are_refused(void **state) {
  (void)state;
  double v = 7.0;
  const char *bad[] = {"",     "abc", "1e999", "-1e999", "inf", "nan",
                       "0x19", " 1",  "1 ",    "1..2",   "--1"};
  for (size_t i = 0; i < sizeof bad / sizeof *bad; i++)
    assert_false(parse(bad[i], &v));
  assert_true(v == 7.0);
  char longtok[100];
  memset(longtok, '1', sizeof longtok - 1);
  longtok[99] = '\0';
  assert_false(parse(longtok, &v));
}

static void test_integers_accept_integral_reals_only(void **state) {
  (void)state;
  long n;
  assert_true(ng_io_parse_long("3", 1, &n) && n == 3);
  assert_true(ng_io_parse_long("3.0", 3, &n) && n == 3);
  assert_true(ng_io_parse_long("-12", 3, &n) && n == -12);
  assert_false(ng_io_parse_long("3.5", 3, &n));
  assert_false(ng_io_parse_long("1e300", 5, &n));
}

static void test_warnings_keep_their_lines_and_stop_growing(void **state) {
  (void)state;
  ng_io_warnings w;
  memset(&w, 0, sizeof w);
  assert_true(ng_io_warn(&w, 12, "table %s ignored", "mpc.bus_name2"));
  assert_int_equal(w.n, 1);
  assert_int_equal(w.items[0].line, 12);
  assert_string_equal(w.items[0].message, "table mpc.bus_name2 ignored");
  for (int i = 0; i < 3 * NG_IO_WARNINGS_KEPT; i++)
    assert_true(ng_io_warn(&w, i, "w"));
  assert_int_equal(w.n, NG_IO_WARNINGS_KEPT);
  assert_non_null(strstr(w.items[w.n - 1].message, "dropped"));
  ng_io_warnings_free(&w);
  assert_int_equal(w.n, 0);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_numbers_parse_exactly_as_strtod),
      cmocka_unit_test(test_non_numbers_and_non_finite_values_are_refused),
      cmocka_unit_test(test_integers_accept_integral_reals_only),
      cmocka_unit_test(test_warnings_keep_their_lines_and_stop_growing),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
