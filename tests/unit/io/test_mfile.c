/* test_mfile.c: the scanner of the MATLAB subset of MATPOWER and Matgas files, on small texts. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>

#include <cmocka.h>

#include <math.h>
#include <stdint.h>
#include <string.h>

#include "io/mfile.h"

static int parse(const char *text, ng_mfile *m, ng_io_warnings *w, ng_error *err) {
  ng_error_init(err);
  return ng_mfile_parse(text, strlen(text), m, w, err);
}

/* Parses text that must fail; returns the line blamed. */
static long error_line(const char *text) {
  ng_mfile m;
  ng_error err;
  int rc = parse(text, &m, NULL, &err);
  assert_int_equal(rc, NG_EINVAL);
  assert_int_equal(err.code, NG_EINVAL);
  assert_string_equal(err.pointer, "");
  assert_int_equal(m.n, 0);
  ng_mfile_free(&m);
  return err.line;
}

static double number_at(const ng_mfile_value *v, size_t row, size_t col) {
  const ng_mfile_entry *e = ng_mfile_at(v, row, col);
  assert_non_null(e);
  assert_null(e->text);
  return e->number;
}

static void test_mfile_reads_header_numbers_and_strings_with_their_lines(void **state) {
  (void)state;
  ng_mfile m;
  ng_error err;
  assert_int_equal(parse("function mpc = case9\n"
                         "%% MATPOWER Case Format : Version 2\n"
                         "mpc.version = '2';\n"
                         "mpc.baseMVA = 100;\n"
                         "mgc.sound_speed = 312.8060\n"
                         "mgc.units                        = 'si';  % unit system\n",
                         &m, NULL, &err),
                   NG_OK);
  assert_string_equal(m.output, "mpc");
  assert_string_equal(m.function_name, "case9");
  assert_int_equal(m.function_line, 1);
  assert_int_equal(m.n, 4);
  const ng_mfile_value *v = ng_mfile_find(&m, "mpc.version");
  assert_int_equal(v->kind, NG_MFILE_STRING);
  assert_string_equal(v->text, "2");
  assert_int_equal(v->line, 3);
  v = ng_mfile_find(&m, "mpc.baseMVA");
  assert_int_equal(v->kind, NG_MFILE_NUMBER);
  assert_true(v->number == 100.0);
  assert_int_equal(v->line, 4);
  v = ng_mfile_find(&m, "mgc.sound_speed"); /* no semicolon: the newline ends it */
  assert_true(v->number == 312.806);
  assert_int_equal(v->line, 5);
  assert_string_equal(ng_mfile_find(&m, "mgc.units")->text, "si");
  assert_null(ng_mfile_find(&m, "mpc.bus"));
  ng_mfile_free(&m);
  assert_int_equal(m.n, 0);
}

static void
test_mfile_rows_end_at_semicolons_and_newlines_entries_split_by_blanks_and_commas(void **state) {
  (void)state;
  ng_mfile m;
  ng_error err;
  assert_int_equal(parse("m.a = [1 2\t3;4,5,6\n"
                         "  7 , 8\t 9 ;\n"
                         "\n"
                         "-1.5e2 .25 +3.\n"
                         "];\n",
                         &m, NULL, &err),
                   NG_OK);
  const ng_mfile_value *v = ng_mfile_find(&m, "m.a");
  assert_int_equal(v->kind, NG_MFILE_MATRIX);
  assert_int_equal(v->rows, 4);
  assert_int_equal(v->cols, 3);
  const long lines[] = {1, 1, 2, 4};
  for (size_t i = 0; i < 4; i++) {
    assert_int_equal(v->row_lines[i], lines[i]);
    for (size_t j = 0; j < 3 && i < 3; j++)
      assert_true(number_at(v, i, j) == (double)(3 * i + j + 1));
  }
  assert_true(number_at(v, 3, 0) == -150.0);
  assert_true(number_at(v, 3, 1) == 0.25);
  assert_true(number_at(v, 3, 2) == 3.0);
  assert_null(ng_mfile_at(v, 4, 0));
  assert_null(ng_mfile_at(v, 0, 3));
  ng_mfile_free(&m);
}

static void test_mfile_continuations_join_lines_and_comments_are_skipped(void **state) {
  (void)state;
  ng_mfile m;
  ng_error err;
  assert_int_equal(parse("% a comment line; m.x = 1\n"
                         "m.a = [1 2 ... the rest is a comment\n"
                         "       3; 4 5 6];\n"
                         "m.b = ...\n"
                         "  7; % trailing\n"
                         "%{\n"
                         "m.hidden = [\n"
                         "  %{\n"
                         "  nested\n"
                         "  %}\n"
                         "%}\n"
                         "m.c = 'it''s'; m.d = \"say \"\"hi\"\"\", m.e = -Inf\n",
                         &m, NULL, &err),
                   NG_OK);
  assert_int_equal(m.n, 5);
  const ng_mfile_value *a = ng_mfile_find(&m, "m.a");
  assert_int_equal(a->rows, 2);
  assert_int_equal(a->cols, 3);
  assert_true(number_at(a, 0, 2) == 3.0);
  assert_int_equal(a->row_lines[0], 2);
  assert_int_equal(a->row_lines[1], 3);
  const ng_mfile_value *b = ng_mfile_find(&m, "m.b");
  assert_true(b->number == 7.0);
  assert_int_equal(b->line, 4);
  assert_null(ng_mfile_find(&m, "m.hidden"));
  assert_null(ng_mfile_find(&m, "m.x"));
  const ng_mfile_value *c = ng_mfile_find(&m, "m.c");
  assert_string_equal(c->text, "it's");
  assert_int_equal(c->line, 12);
  assert_string_equal(ng_mfile_find(&m, "m.d")->text, "say \"hi\"");
  assert_true(isinf(ng_mfile_find(&m, "m.e")->number) && ng_mfile_find(&m, "m.e")->number < 0);
  ng_mfile_free(&m);
}

static void test_mfile_reads_cell_arrays_of_strings(void **state) {
  (void)state;
  ng_mfile m;
  ng_error err;
  assert_int_equal(parse("mpc.genfuel = {\n"
                         "\t'wind';\n"
                         "\t'Bus 10    LV'\n"
                         "};\n"
                         "mpc.empty = {};\n",
                         &m, NULL, &err),
                   NG_OK);
  const ng_mfile_value *v = ng_mfile_find(&m, "mpc.genfuel");
  assert_int_equal(v->kind, NG_MFILE_CELL);
  assert_int_equal(v->rows, 2);
  assert_int_equal(v->cols, 1);
  assert_string_equal(ng_mfile_at(v, 0, 0)->text, "wind");
  assert_string_equal(ng_mfile_at(v, 1, 0)->text, "Bus 10    LV"); /* blanks inside kept */
  assert_int_equal(v->row_lines[1], 3);
  v = ng_mfile_find(&m, "mpc.empty");
  assert_int_equal(v->kind, NG_MFILE_CELL);
  assert_int_equal(v->rows, 0);
  assert_int_equal(v->cols, 0);
  ng_mfile_free(&m);
}

static void test_mfile_column_names_name_the_table_that_follows(void **state) {
  (void)state;
  ng_mfile m;
  ng_error err;
  ng_io_warnings w;
  memset(&w, 0, sizeof w);
  assert_int_equal(parse("%% delivery data\n"
                         "%column_names%  id  junction_id\tname\n"
                         "mgc.delivery = [\n"
                         "1  2  'LDC_A'\n"
                         "3  4  'PP_B'\n"
                         "];\n"
                         "%column_names% orphan\n"
                         "mgc.units = 'si';\n"
                         "mgc.valve = [\n"
                         "];\n",
                         &m, &w, &err),
                   NG_OK);
  const ng_mfile_value *v = ng_mfile_find(&m, "mgc.delivery");
  assert_int_equal(v->n_column_names, 3);
  assert_int_equal(v->column_names_line, 2);
  assert_string_equal(v->column_names[1], "junction_id");
  assert_int_equal(ng_mfile_column(v, "name"), 2);
  assert_int_equal(ng_mfile_column(v, "lat"), SIZE_MAX);
  assert_string_equal(ng_mfile_at(v, 1, 2)->text, "PP_B");
  assert_true(number_at(v, 1, 1) == 4.0);
  /* the orphan names precede a string: ignored with a warning at their line */
  assert_int_equal(ng_mfile_find(&m, "mgc.units")->n_column_names, 0);
  assert_int_equal(ng_mfile_find(&m, "mgc.valve")->n_column_names, 0);
  assert_int_equal(w.n, 1);
  assert_int_equal(w.items[0].line, 7);
  assert_non_null(strstr(w.items[0].message, "column names ignored"));
  ng_mfile_free(&m);
  ng_io_warnings_free(&w);
}

static void test_mfile_header_forms_of_the_shared_files(void **state) {
  (void)state;
  ng_mfile m;
  ng_error err;
  assert_int_equal(
      parse("function mgc = 'TC_PennToNortheast_wValves.json'\nmgc.a = 1;\nend\n", &m, NULL, &err),
      NG_OK);
  assert_string_equal(m.function_name, "TC_PennToNortheast_wValves.json");
  ng_mfile_free(&m);
  assert_int_equal(parse("function mgc = gaslib-40\n", &m, NULL, &err), NG_OK);
  assert_string_equal(m.function_name, "gaslib-40");
  ng_mfile_free(&m);
  /* version 1 MATPOWER: the outputs are kept for the reader to refuse */
  assert_int_equal(
      parse("function [baseMVA, bus, gen, branch] = case9\nbaseMVA = 100;\n", &m, NULL, &err),
      NG_OK);
  assert_string_equal(m.output, "[baseMVA, bus, gen, branch]");
  assert_true(ng_mfile_find(&m, "baseMVA")->number == 100.0);
  ng_mfile_free(&m);
  /* no header at all (EP36.m) */
  assert_int_equal(parse("mpc.version = '2';\r\nmpc.bus = [1 2\r\n3 4\r\n];\r\n", &m, NULL, &err),
                   NG_OK);
  assert_null(m.output);
  assert_null(m.function_name);
  assert_int_equal(ng_mfile_find(&m, "mpc.bus")->row_lines[1], 3);
  ng_mfile_free(&m);
}

static void test_mfile_text_need_not_be_nul_terminated(void **state) {
  (void)state;
  ng_mfile m;
  ng_error err;
  ng_error_init(&err);
  const char text[] = "m.a = 12345";
  assert_int_equal(ng_mfile_parse(text, 8, &m, NULL, &err), NG_OK);
  assert_true(ng_mfile_find(&m, "m.a")->number == 12.0);
  ng_mfile_free(&m);
  assert_int_equal(ng_mfile_parse(text, NG_MFILE_MAX_BYTES + 1, &m, NULL, &err), NG_ETOOBIG);
}

static void test_mfile_malformed_text_is_an_error_at_its_line(void **state) {
  (void)state;
  assert_int_equal(error_line("m.a = 1;\nm.b = 'abc;\n"), 2);            /* unterminated string */
  assert_int_equal(error_line("m.x = 0;\nm.a = [1 2;\n3 4;\n"), 2);      /* unclosed [ */
  assert_int_equal(error_line("m.a = {'a';\n'b'\n"), 1);                 /* unclosed { */
  assert_int_equal(error_line("m.a = [\n1 2 3;\n4 5;\n];"), 3);          /* ragged row */
  assert_int_equal(error_line("m.a = [\n1 2\n3 4 5\n];"), 3);            /* ragged row */
  assert_int_equal(error_line("m.a = [1 x2];"), 1);                      /* not a number */
  assert_int_equal(error_line("m.a = [\n1\n1e999\n];"), 3);              /* out of range */
  assert_int_equal(error_line("m.a = 1;\n\nm.a = 2;\n"), 3);             /* assigned twice */
  assert_int_equal(error_line("m.a = [1 [2]];"), 1);                     /* nested */
  assert_int_equal(error_line("m.a = [1,,2];"), 1);                      /* empty entry */
  assert_int_equal(error_line("m.a = [1 2}];"), 1);                      /* mismatched */
  assert_int_equal(error_line("\nm.a 5"), 2);                            /* no '=' */
  assert_int_equal(error_line("m.a(2) = 5"), 1);                         /* indexing */
  assert_int_equal(error_line("m.a = ;"), 1);                            /* no value */
  assert_int_equal(error_line("m.a = 1 2;"), 1);                         /* two values */
  assert_int_equal(error_line("m.a = 1;\nfunction m = x"), 2);           /* header too late */
  assert_int_equal(error_line("function m = x\nfunction m = y"), 2);     /* second header */
  assert_int_equal(error_line("m.a = 1;\n\n5 = 3;"), 3);                 /* no statement */
  assert_int_equal(error_line("m.a = 1;\n\x01"), 2);                     /* binary */
  assert_int_equal(error_line("%{\nm.a = 1;\n"), 1);                     /* open block comment */
  assert_int_equal(error_line("%column_names% a b\nm.t = [1 2 3];"), 1); /* 2 names, 3 cols */
  assert_int_equal(error_line("m.y = 1;\n%column_names% a a\nm.t = [1 2];"), 2); /* repeated */
  /* a number token longer than 63 characters */
  char longnum[128] = "m.a = 1.";
  memset(longnum + 8, '1', 80);
  longnum[88] = '\0';
  assert_int_equal(error_line(longnum), 1);
}

static void test_mfile_error_messages_name_what_is_wrong(void **state) {
  (void)state;
  ng_mfile m;
  ng_error err;
  assert_int_equal(parse("m.a = [\n1 2 3;\n4 5;\n];", &m, NULL, &err), NG_EINVAL);
  assert_non_null(strstr(err.message, "ragged row: 2 entries where the rows above have 3"));
  assert_int_equal(parse("m.a = 1;\nm.a = 2;\n", &m, NULL, &err), NG_EINVAL);
  assert_non_null(strstr(err.message, "m.a is assigned twice (first at line 1)"));
  assert_int_equal(parse("m.a = [1 abc];", &m, NULL, &err), NG_EINVAL);
  assert_non_null(strstr(err.message, "'abc' is not a number"));
}

static void test_mfile_checked_numbers_blame_row_and_column(void **state) {
  (void)state;
  ng_mfile m;
  ng_error err;
  assert_int_equal(parse("mpc.bus = [\n1 2.5 NaN 'x'\n];", &m, NULL, &err), NG_OK);
  const ng_mfile_value *v = ng_mfile_find(&m, "mpc.bus");
  double x;
  long n;
  assert_int_equal(ng_mfile_number(v, 0, 1, "BUS_TYPE", &x, &err), NG_OK);
  assert_true(x == 2.5);
  ng_error_init(&err);
  assert_int_equal(ng_mfile_long(v, 0, 1, "BUS_TYPE", &n, &err), NG_EINVAL);
  assert_int_equal(err.line, 2);
  assert_non_null(strstr(err.message, "mpc.bus row 1, column 2 (BUS_TYPE): 2.5 is not an integer"));
  ng_error_init(&err);
  assert_int_equal(ng_mfile_number(v, 0, 2, "PD", &x, &err), NG_EINVAL);
  assert_non_null(strstr(err.message, "NaN is not a finite number"));
  ng_error_init(&err);
  assert_int_equal(ng_mfile_number(v, 0, 3, "QD", &x, &err), NG_EINVAL);
  assert_non_null(strstr(err.message, "expected a number, found 'x'"));
  ng_error_init(&err);
  assert_int_equal(ng_mfile_number(v, 0, 4, "GS", &x, &err), NG_EINVAL);
  assert_non_null(strstr(err.message, "has no column 5"));
  ng_mfile_free(&m);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_mfile_reads_header_numbers_and_strings_with_their_lines),
      cmocka_unit_test(
          test_mfile_rows_end_at_semicolons_and_newlines_entries_split_by_blanks_and_commas),
      cmocka_unit_test(test_mfile_continuations_join_lines_and_comments_are_skipped),
      cmocka_unit_test(test_mfile_reads_cell_arrays_of_strings),
      cmocka_unit_test(test_mfile_column_names_name_the_table_that_follows),
      cmocka_unit_test(test_mfile_header_forms_of_the_shared_files),
      cmocka_unit_test(test_mfile_text_need_not_be_nul_terminated),
      cmocka_unit_test(test_mfile_malformed_text_is_an_error_at_its_line),
      cmocka_unit_test(test_mfile_error_messages_name_what_is_wrong),
      cmocka_unit_test(test_mfile_checked_numbers_blame_row_and_column),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
