/* test_dyr.c: the PSS/E .dyr reader against the fixture files read by hand, and its errors. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>

#include <cmocka.h>

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "io/dyr.h"

#ifndef NG_TEST_DATA_DIR
#error "NG_TEST_DATA_DIR must name tests/data"
#endif

/* The whole file tests/data/<rel> in a heap buffer (fails the test when it cannot be read). */
static char *slurp(const char *rel, size_t *len) {
  char path[512];
  snprintf(path, sizeof path, "%s/%s", NG_TEST_DATA_DIR, rel);
  FILE *f = fopen(path, "rb");
  assert_non_null(f);
  assert_int_equal(fseek(f, 0, SEEK_END), 0);
  long size = ftell(f);
  assert_true(size >= 0);
  rewind(f);
  char *buf = malloc((size_t)size + 1);
  assert_non_null(buf);
  assert_int_equal(fread(buf, 1, (size_t)size, f), (size_t)size);
  fclose(f);
  buf[size] = '\0';
  *len = (size_t)size;
  return buf;
}

/* Reads the fixture tests/data/<rel>, which must read without error, into d and w. */
static void read_fixture(const char *rel, ng_dyr *d, ng_io_warnings *w) {
  size_t len;
  char *text = slurp(rel, &len);
  memset(w, 0, sizeof *w);
  ng_error err;
  ng_error_init(&err);
  assert_int_equal(ng_dyr_read(text, len, d, w, &err), NG_OK);
  free(text);
}

/* Reads a string; returns the code and fills d, w and err. */
static int read_text(const char *text, ng_dyr *d, ng_io_warnings *w, ng_error *err) {
  memset(w, 0, sizeof *w);
  ng_error_init(err);
  return ng_dyr_read(text, strlen(text), d, w, err);
}

/* Asserts that text is refused with NG_EINVAL on line, pointer "", message containing what. */
static void assert_refused(const char *text, long line, const char *what) {
  ng_dyr d;
  ng_io_warnings w;
  ng_error err;
  assert_int_equal(read_text(text, &d, &w, &err), NG_EINVAL);
  assert_int_equal(err.code, NG_EINVAL);
  assert_string_equal(err.pointer, "");
  assert_int_equal(err.line, line);
  if (!strstr(err.message, what))
    fail_msg("message \"%s\" does not contain \"%s\"", err.message, what);
  assert_null(d.machines);
  assert_int_equal(d.n_machines, 0);
  ng_dyr_free(&d);
  ng_io_warnings_free(&w);
}

static void test_dyr_reads_case9_genrou_inertias_and_transient_reactances(void **state) {
  (void)state;
  ng_dyr d;
  ng_io_warnings w;
  read_fixture("networks/power/case9.dyr", &d, &w);
  assert_int_equal(w.n, 0);
  assert_int_equal(d.n_machines, 3);
  /* Anderson and Fouad, Table 2.1, on 100 MVA */
  const double h[3] = {23.64, 6.40, 3.01}, xd1[3] = {0.0608, 0.1198, 0.1813};
  const long lines[3] = {5, 8, 11};
  for (size_t i = 0; i < 3; i++) {
    const ng_dyr_machine *m = &d.machines[i];
    assert_int_equal(m->bus, (long)i + 1);
    assert_string_equal(m->id, "1");
    assert_int_equal(m->model, NG_DYR_GENROU);
    assert_int_equal(m->n_cons, 14);
    assert_true(m->h_s == h[i]);
    assert_true(m->d_pu == 0.0);
    assert_true(m->has_xd_transient);
    assert_true(m->xd_transient_pu == xd1[i]);
    assert_int_equal(m->line, lines[i]);
  }
  /* machine 2 constant by constant, as written on lines 8-10 */
  const double gen2[14] = {6.0,    0.05,   0.535,  0.05,   6.4,    0.0, 0.8958,
                           0.8645, 0.1198, 0.1969, 0.0899, 0.0521, 0.0, 0.0};
  for (size_t k = 0; k < 14; k++)
    assert_true(d.machines[1].cons[k] == gen2[k]);
  /* X'q of machine 1 (a hydro unit) equals its Xq; T'qo is 0 in the source */
  assert_true(d.machines[0].cons[7] == 0.0969 && d.machines[0].cons[9] == 0.0969);
  assert_true(d.machines[0].cons[2] == 0.0);
  ng_dyr_free(&d);
  ng_io_warnings_free(&w);
}

static void test_dyr_reads_gencls_gensal_and_a_genrou_over_three_lines(void **state) {
  (void)state;
  ng_dyr d;
  ng_io_warnings w;
  read_fixture("networks/power/machines.dyr", &d, &w);
  assert_int_equal(d.n_machines, 4);

  const ng_dyr_machine *cls = &d.machines[0];
  assert_int_equal(cls->bus, 101);
  assert_string_equal(cls->id, "1");
  assert_int_equal(cls->model, NG_DYR_GENCLS);
  assert_int_equal(cls->n_cons, 2);
  assert_true(cls->h_s == 5.0 && cls->d_pu == 2.0);
  assert_false(cls->has_xd_transient);
  assert_true(cls->xd_transient_pu == 0.0);
  assert_int_equal(cls->line, 4);

  const ng_dyr_machine *sal = &d.machines[1]; /* comma-separated, model name unquoted */
  assert_int_equal(sal->bus, 102);
  assert_string_equal(sal->id, "2");
  assert_int_equal(sal->model, NG_DYR_GENSAL);
  assert_int_equal(sal->n_cons, 12);
  assert_true(sal->h_s == 4.2 && sal->d_pu == 1.5);
  assert_true(sal->has_xd_transient && sal->xd_transient_pu == 0.30);
  assert_true(sal->cons[0] == 5.00 && sal->cons[8] == 0.22 && sal->cons[11] == 0.35);
  assert_int_equal(sal->line, 5);

  const ng_dyr_machine *rou = &d.machines[2]; /* 'genrou' 'g1' over lines 9-11 */
  assert_int_equal(rou->bus, 103);
  assert_string_equal(rou->id, "G1");
  assert_int_equal(rou->model, NG_DYR_GENROU);
  assert_true(rou->h_s == 3.20 && rou->d_pu == 0.0);
  assert_true(rou->has_xd_transient && rou->xd_transient_pu == 0.32);
  assert_true(rou->cons[0] == 6.50 && rou->cons[3] == 0.06 && rou->cons[13] == 0.40);
  assert_int_equal(rou->line, 9);

  const ng_dyr_machine *inf = &d.machines[3]; /* id ' 1' trimmed, H = 0 accepted */
  assert_int_equal(inf->bus, 105);
  assert_string_equal(inf->id, "1");
  assert_true(inf->h_s == 0.0);
  assert_int_equal(inf->line, 15);
  ng_dyr_free(&d);
  assert_null(d.machines);
  ng_io_warnings_free(&w);
}

static void test_dyr_skips_other_models_naming_each_and_its_line(void **state) {
  (void)state;
  ng_dyr d;
  ng_io_warnings w;
  read_fixture("networks/power/machines.dyr", &d, &w);
  const char *names[4] = {"ESST1A", "TGOV1", "IEEEX1", "USRMDL"};
  const long lines[4] = {6, 12, 13, 14};
  assert_int_equal(w.n, 4);
  for (size_t i = 0; i < 4; i++) {
    assert_int_equal(w.items[i].line, lines[i]);
    assert_non_null(strstr(w.items[i].message, names[i]));
  }
  ng_dyr_free(&d);
  ng_io_warnings_free(&w);
}

static void test_dyr_separators_comments_and_line_endings(void **state) {
  (void)state;
  ng_dyr d;
  ng_io_warnings w;
  ng_error err;
  /* CRLF line ends, tabs, commas, E notation, "..." quotes; text after '/' is a comment even
   * when it looks like a record; an empty record warns */
  const char *text = "@! header\r\n"
                     "\t7,\"GenCls\",\"A\",1.5E+01,,-2.5e-1 / 8 'GENCLS' 1 9 9 /\r\n"
                     "\r\n"
                     "/\r\n"
                     "9 GENCLS 10 2 0 /";
  assert_int_equal(read_text(text, &d, &w, &err), NG_OK);
  assert_int_equal(d.n_machines, 2);
  assert_int_equal(d.machines[0].bus, 7);
  assert_string_equal(d.machines[0].id, "A");
  assert_true(d.machines[0].h_s == 15.0 && d.machines[0].d_pu == -0.25);
  assert_int_equal(d.machines[0].line, 2);
  assert_int_equal(d.machines[1].bus, 9);
  assert_string_equal(d.machines[1].id, "10");
  assert_int_equal(d.machines[1].line, 5);
  assert_int_equal(w.n, 1);
  assert_int_equal(w.items[0].line, 4);
  ng_dyr_free(&d);
  ng_io_warnings_free(&w);

  /* nothing to read: no machine, one warning for the file as a whole */
  assert_int_equal(read_text("@! only a comment\n\n", &d, &w, &err), NG_OK);
  assert_int_equal(d.n_machines, 0);
  assert_int_equal(w.n, 1);
  assert_int_equal(w.items[0].line, 0);
  ng_dyr_free(&d);
  ng_io_warnings_free(&w);

  /* warnings are optional */
  ng_error_init(&err);
  assert_int_equal(ng_dyr_read("1 TGOV1 1 0.05 /", 16, &d, NULL, &err), NG_OK);
  assert_int_equal(d.n_machines, 0);
  ng_dyr_free(&d);
}

static void test_dyr_refuses_wrong_constant_counts_and_non_numbers(void **state) {
  (void)state;
  assert_refused("1 'GENCLS' 1 3.0 0.0 0.0 /", 1, "GENCLS record has 2 constants");
  assert_refused("\n1 'GENROU' 1 1 2 3 4 5 6 7 8 9 10 11 12 13 /", 2, "this one 13");
  assert_refused("1 'GENSAL' 1\n 1 2 3 4 5 6 7 8 9 10 11 12 13 /", 1, "GENSAL record has 12");
  assert_refused("1 'GENCLS' 1 3.0\n x /", 2, "'x', is not a number");
  assert_refused("1 'GENCLS' 1 3.0 'x' /", 1, "constant 2");
  assert_refused("1 'GENCLS' 1 3.0 1.0D-2 /", 1, "not a number");
  assert_refused("1 'GENCLS' 1 1e999 0 /", 1, "not a number");
  assert_refused("1 'GENCLS' 1 nan 0 /", 1, "not a number");
  const char nul[] = "1 'GENCLS' 1 3\0 0 /";
  ng_dyr d;
  ng_error err;
  ng_error_init(&err);
  assert_int_equal(ng_dyr_read(nul, sizeof nul - 1, &d, NULL, &err), NG_EINVAL);
  assert_non_null(strstr(err.message, "'3?'"));
}

static void test_dyr_refuses_negative_inertia_and_second_records_of_a_machine(void **state) {
  (void)state;
  assert_refused("5 GENCLS 1 0 0 /\n6 GENCLS 1 -0.5 0 /", 2, "H = -0.5 s");
  assert_refused("1 GENSAL 1 5 0.05 0.08 -4.2 1.5 1.6 0.9 0.3 0.22 0.14 0.1 0.35 /", 1, "negative");
  /* ' 1' and 1 name the same machine; 'g1' and 'G1' too; the same id on another bus does not */
  assert_refused("1 GENCLS 1 3 0 /\n2 GENCLS 1 3 0 /\n1 GENCLS ' 1' 4 0 /", 3,
                 "second machine record for bus 1, id '1' (the first is on line 1)");
  assert_refused("1 GENCLS g1 3 0 /\n1 GENROU 'G1' 1 2 3 4 5 6 7 8 9 10 11 12 13 14 /", 2,
                 "id 'G1'");
}

static void test_dyr_refuses_broken_records(void **state) {
  (void)state;
  assert_refused("1 'GENCLS' 1 3.0 0.0\n2 'GENCLS' 1 3.0 0.0 /", 2, "'GENCLS', is not a number");
  assert_refused("1 'GENCLS' 1 3.0 0.0", 1, "no '/'");
  assert_refused("1 'ESST1A' 1 3.0 0.0\n\n", 1, "no '/'");
  assert_refused("3 'GENCLS'", 1, "no '/'");
  assert_refused("3 'GENCLS' /", 1, "before its machine id");
  assert_refused("\n3 /", 2, "before its model name");
  assert_refused("GENCLS 1 3 0 /", 1, "starts with its bus number, not 'GENCLS'");
  assert_refused("1.5 GENCLS 1 3 0 /", 1, "bus number");
  assert_refused("0 GENCLS 1 3 0 /", 1, "not positive");
  assert_refused("1 GENCLS '' 3 0 /", 1, "machine id ''");
  assert_refused("1 GENCLS '123' 3 0 /", 1, "1 to 2 characters");
  assert_refused("1 GENCLS '\x01' 3 0 /", 1, "not printable");
  assert_refused("1 GENCLS '1 3 0 /\n", 1, "not closed");
}

static void test_dyr_bounds_tokens_and_records(void **state) {
  (void)state;
  /* a 65-character number */
  char text[4 * NG_DYR_RECORD_FIELDS_MAX + 64];
  int o = snprintf(text, sizeof text, "1 GENCLS 1 ");
  memset(text + o, '1', 65);
  snprintf(text + o + 65, sizeof text - (size_t)o - 65, " 0 /");
  assert_refused(text, 1, "65 characters");
  /* 64 characters are accepted as a token (and then refused as a number: too long to parse) */
  text[o + 64] = ' ';
  assert_refused(text, 1, "not a number");

  /* a skipped record of NG_DYR_RECORD_FIELDS_MAX fields passes, one more does not */
  o = snprintf(text, sizeof text, "1 XX");
  for (int i = 0; i < NG_DYR_RECORD_FIELDS_MAX; i++)
    o += snprintf(text + o, sizeof text - (size_t)o, " 1");
  snprintf(text + o, sizeof text - (size_t)o, " /");
  ng_dyr d;
  ng_io_warnings w;
  ng_error err;
  assert_int_equal(read_text(text, &d, &w, &err), NG_OK);
  ng_dyr_free(&d);
  ng_io_warnings_free(&w);
  snprintf(text + o, sizeof text - (size_t)o, " 1 /");
  assert_refused(text, 1, "more than 1024 fields");
  /* the same for a machine record (its id counts as a field) */
  o = snprintf(text, sizeof text, "1 GENCLS 1");
  for (int i = 0; i < NG_DYR_RECORD_FIELDS_MAX; i++)
    o += snprintf(text + o, sizeof text - (size_t)o, " 1");
  snprintf(text + o, sizeof text - (size_t)o, " /");
  assert_refused(text, 1, "more than 1024 fields");
}

static void test_dyr_finds_a_duplicate_among_many_machines(void **state) {
  (void)state;
  enum { N = 20000 };
  size_t cap = (size_t)N * 32 + 64, o = 0;
  char *text = malloc(cap);
  assert_non_null(text);
  for (int i = 0; i < N; i++)
    o += (size_t)snprintf(text + o, cap - o, "%d GENCLS %d %d.5 0 /\n", 1 + i / 3, i % 3, i);
  ng_dyr d;
  ng_io_warnings w;
  ng_error err;
  assert_int_equal(read_text(text, &d, &w, &err), NG_OK);
  assert_int_equal(d.n_machines, N);
  assert_int_equal(d.machines[N - 1].bus, 1 + (N - 1) / 3);
  assert_true(d.machines[N - 1].h_s == (N - 1) + 0.5);
  assert_int_equal(d.machines[N - 1].line, N);
  ng_dyr_free(&d);
  ng_io_warnings_free(&w);
  /* the machine of line 4 (bus 2, id 0) again at the end */
  snprintf(text + o, cap - o, "2 GENCLS 0 1 0 /\n");
  assert_refused(text, N + 1, "(the first is on line 4)");
  free(text);
}

static void test_dyr_names_and_constant_counts_of_the_models(void **state) {
  (void)state;
  assert_string_equal(ng_dyr_model_name(NG_DYR_GENCLS), "GENCLS");
  assert_string_equal(ng_dyr_model_name(NG_DYR_GENROU), "GENROU");
  assert_string_equal(ng_dyr_model_name(NG_DYR_GENSAL), "GENSAL");
  assert_string_equal(ng_dyr_model_name((ng_dyr_model)7), "?");
  assert_int_equal(ng_dyr_model_n_cons(NG_DYR_GENCLS), 2);
  assert_int_equal(ng_dyr_model_n_cons(NG_DYR_GENROU), 14);
  assert_int_equal(ng_dyr_model_n_cons(NG_DYR_GENSAL), 12);
  assert_int_equal(ng_dyr_model_n_cons((ng_dyr_model)7), 0);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_dyr_reads_case9_genrou_inertias_and_transient_reactances),
      cmocka_unit_test(test_dyr_reads_gencls_gensal_and_a_genrou_over_three_lines),
      cmocka_unit_test(test_dyr_skips_other_models_naming_each_and_its_line),
      cmocka_unit_test(test_dyr_separators_comments_and_line_endings),
      cmocka_unit_test(test_dyr_refuses_wrong_constant_counts_and_non_numbers),
      cmocka_unit_test(test_dyr_refuses_negative_inertia_and_second_records_of_a_machine),
      cmocka_unit_test(test_dyr_refuses_broken_records),
      cmocka_unit_test(test_dyr_bounds_tokens_and_records),
      cmocka_unit_test(test_dyr_finds_a_duplicate_among_many_machines),
      cmocka_unit_test(test_dyr_names_and_constant_counts_of_the_models),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
