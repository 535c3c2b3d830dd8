/* test_matpower.c: the MATPOWER reader on the shared case files, values read off them by hand,
 * and on hostile edits of case9 that must be blamed at the right line. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>

#include <cmocka.h>

#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "base/clock.h"
#include "datafile.h"
#include "io/matpower.h"

typedef struct loaded {
  ng_matpower_case c;
  ng_io_warnings w;
  ng_error err;
} loaded;

static int parse_text(const char *text, size_t len, loaded *l) {
  memset(&l->w, 0, sizeof l->w);
  ng_error_init(&l->err);
  return ng_matpower_parse(text, len, &l->c, &l->w, &l->err);
}

/* Reads a file of tests/data/networks that must parse. */
static void load(const char *relpath, loaded *l) {
  size_t len;
  char *text = ng_test_read_data(relpath, &len);
  assert_non_null(text);
  int rc = parse_text(text, len, l);
  if (rc != NG_OK)
    fail_msg("%s:%ld: %s", relpath, l->err.line, l->err.message);
  free(text);
}

static void unload(loaded *l) {
  ng_matpower_free(&l->c);
  ng_io_warnings_free(&l->w);
}

static void test_matpower_reads_case9_counts_and_branch_reactances(void **state) {
  (void)state;
  loaded l;
  load("power/case9.m", &l);
  const ng_matpower_case *c = &l.c;
  assert_string_equal(c->name, "case9");
  assert_true(c->base_mva == 100.0);
  assert_int_equal(c->n_bus, 9);
  assert_int_equal(c->n_gen, 3);
  assert_int_equal(c->gen_cols, 21);
  assert_int_equal(c->n_branch, 9);
  assert_int_equal(c->n_gencost, 3);
  assert_int_equal(l.w.n, 0);
  /* case9.m lines 51-59, column BR_X */
  const double x[9] = {0.0576, 0.092, 0.17, 0.0586, 0.1008, 0.072, 0.0625, 0.161, 0.085};
  for (size_t i = 0; i < 9; i++) {
    assert_true(c->branch[i].x == x[i]);
    assert_int_equal(c->branch[i].line, 51 + (long)i);
  }
  /* line 53: 5 6 0.039 0.17 0.358 150 150 150 0 0 1 -360 360 */
  assert_int_equal(c->branch[2].f_bus, 5);
  assert_int_equal(c->branch[2].t_bus, 6);
  assert_true(c->branch[2].r == 0.039 && c->branch[2].b == 0.358);
  assert_true(c->branch[2].rate_a == 150.0 && c->branch[2].status == 1.0);
  assert_true(c->branch[2].angmin == -360.0 && c->branch[2].angmax == 360.0);
  /* line 29: bus 1 is the reference; line 33: bus 5 with Pd 90, Qd 30 */
  assert_int_equal(c->ref_bus, 0);
  assert_int_equal(c->bus[0].type, NG_MATPOWER_REF);
  assert_int_equal(c->bus[4].id, 5);
  assert_true(c->bus[4].pd == 90.0 && c->bus[4].qd == 30.0);
  assert_true(c->bus[4].base_kv == 345.0 && c->bus[4].vmax == 1.1 && c->bus[4].vmin == 0.9);
  assert_int_equal(c->bus[4].line, 33);
  assert_null(c->bus[4].name);
  /* line 44: 2 163 6.54 300 -300 1.025 100 1 300 10 */
  const ng_matpower_gen *g = &c->gen[1];
  assert_int_equal(g->bus, 2);
  assert_true(g->pg == 163.0 && g->qg == 6.54 && g->qmax == 300.0 && g->qmin == -300.0);
  assert_true(g->vg == 1.025 && g->mbase == 100.0 && g->status == 1.0);
  assert_true(g->pmax == 300.0 && g->pmin == 10.0);
  assert_int_equal(g->line, 44);
  /* line 67: 2 1500 0 3 0.11 5 150 */
  const ng_matpower_gencost *gc = &c->gencost[0];
  assert_int_equal(gc->model, NG_MATPOWER_POLYNOMIAL);
  assert_true(gc->startup == 1500.0 && gc->shutdown == 0.0);
  assert_int_equal(gc->ncost, 3);
  assert_true(gc->coef[0] == 0.11 && gc->coef[1] == 5.0 && gc->coef[2] == 150.0);
  assert_int_equal(gc->line, 67);
  assert_int_equal(ng_matpower_bus_index(c, 7), 6);
  assert_int_equal(ng_matpower_bus_index(c, 10), SIZE_MAX);
  unload(&l);
}

static void test_matpower_reads_case14_bus_names_and_generators(void **state) {
  (void)state;
  loaded l;
  load("power/case14.m", &l);
  const ng_matpower_case *c = &l.c;
  assert_int_equal(c->n_bus, 14);
  assert_int_equal(c->n_gen, 5);
  assert_int_equal(c->n_branch, 20);
  /* line 99: 'Bus 10    LV' */
  assert_string_equal(c->bus[9].name, "Bus 10    LV");
  assert_string_equal(c->bus[0].name, "Bus 1     HV");
  /* line 48: 8 0 17.4 24 -6 1.09 100 1 100 0 */
  assert_int_equal(c->gen[4].bus, 8);
  assert_true(c->gen[4].qg == 17.4 && c->gen[4].qmax == 24.0 && c->gen[4].qmin == -6.0);
  assert_int_equal(c->gen[4].line, 48);
  assert_null(c->gen[4].fuel);
  /* line 54: 1 2 0.01938 0.05917 0.0528 0 0 0 0 0 1 -360 360 */
  assert_true(c->branch[0].r == 0.01938 && c->branch[0].x == 0.05917 && c->branch[0].b == 0.0528);
  /* line 81: 2 0 0 3 0.0430292599 20 0 */
  assert_true(c->gencost[0].coef[0] == 0.0430292599 && c->gencost[0].coef[1] == 20.0);
  unload(&l);
}

static void test_matpower_reads_case118_reference_bus_and_names(void **state) {
  (void)state;
  loaded l;
  load("power/case118.m", &l);
  const ng_matpower_case *c = &l.c;
  assert_int_equal(c->n_bus, 118);
  assert_int_equal(c->n_gen, 54);
  assert_int_equal(c->n_branch, 186);
  assert_int_equal(c->n_gencost, 54);
  /* line 98: 69 3 0 0 0 0 1 1.035 30 138 1 1.06 0.94 */
  assert_int_equal(c->bus[c->ref_bus].id, 69);
  assert_int_equal(c->bus[c->ref_bus].line, 98);
  assert_true(c->bus[c->ref_bus].vm == 1.035 && c->bus[c->ref_bus].va == 30.0);
  /* lines 463 and 580 of mpc.bus_name */
  assert_string_equal(c->bus[0].name, "Riversde  V2");
  assert_string_equal(c->bus[117].name, "WHuntngd  V2");
  /* line 153: 1 0 0 15 -5 0.955 100 1 100 0 */
  assert_true(c->gen[0].qmax == 15.0 && c->gen[0].qmin == -5.0 && c->gen[0].vg == 0.955);
  /* line 409: 2 0 0 3 0.0222222222 20 0 */
  assert_true(c->gencost[4].coef[0] == 0.0222222222);
  /* line 397: 76 118 0.0164 0.0544 0.01356 ... */
  const ng_matpower_branch *last = &c->branch[185];
  assert_int_equal(last->f_bus, 76);
  assert_int_equal(last->t_bus, 118);
  assert_true(last->x == 0.0544);
  assert_int_equal(last->line, 397);
  unload(&l);
}

static void test_matpower_reads_activsg2000_with_fuels_in_bounded_time(void **state) {
  (void)state;
  size_t len;
  char *text = ng_test_read_data("power/case_ACTIVSg2000.m", &len);
  assert_non_null(text);
  loaded l;
  double t0 = ng_clock_s();
  assert_int_equal(parse_text(text, len, &l), NG_OK);
  double elapsed_ms = (ng_clock_s() - t0) * 1e3;
  print_message("case_ACTIVSg2000.m (%zu bytes) read in %.2f ms\n", len, elapsed_ms);
  /* generous: well under 100 ms on this machine, far less than a second even under ASan */
  assert_true(elapsed_ms < 5000.0);
  free(text);
  const ng_matpower_case *c = &l.c;
  assert_int_equal(c->n_bus, 2000);
  assert_int_equal(c->n_gen, 544);
  assert_int_equal(c->n_branch, 3206);
  assert_int_equal(c->gen_cols, 25); /* the results columns mu_Pmax ... are kept out */
  /* line 1554: 7098 3 0 0 0 0 7 1 0 13.8 1 1.1 0.9 ... */
  assert_int_equal(c->bus[c->ref_bus].id, 7098);
  assert_int_equal(c->bus[c->ref_bus].line, 1554);
  assert_true(c->bus[c->ref_bus].base_kv == 13.8);
  /* line 2054: 1004 158.25 -30.38 44.94 -30.38 1.01 253.2 1 158.25 158.25 ... */
  assert_int_equal(c->gen[0].bus, 1004);
  assert_true(c->gen[0].pg == 158.25 && c->gen[0].mbase == 253.2);
  /* line 2597: 8158 0 0 49.98 -10.9 1 117.84 0 98.2 29.46 ... (out of service) */
  assert_int_equal(c->gen[543].bus, 8158);
  assert_true(c->gen[543].status == 0.0 && c->gen[543].pmin == 29.46);
  assert_int_equal(c->gen[543].line, 2597);
  /* line 5808: 8160 8159 0.0008 0.05008 0 377 0 0 1 0 1 0 0 ... */
  assert_int_equal(c->branch[3205].f_bus, 8160);
  assert_true(c->branch[3205].x == 0.05008 && c->branch[3205].tap == 1.0);
  assert_int_equal(c->branch[3205].line, 5808);
  /* line 5828 (gen 13): 2 0 0 3 0.001 18.641 1087.8; line 6359 (gen 544) */
  assert_true(c->gencost[12].coef[1] == 18.641 && c->gencost[12].coef[2] == 1087.8);
  assert_true(c->gencost[543].coef[0] == 0.002 && c->gencost[543].coef[2] == 747.3);
  /* mpc.genfuel, lines 6912-7455: counted with sort | uniq -c */
  const char *fuels[] = {"coal", "hydro", "ng", "nuclear", "solar", "wind"};
  const size_t counts[] = {39, 25, 367, 4, 22, 87};
  for (size_t f = 0; f < 6; f++) {
    size_t n = 0;
    for (size_t i = 0; i < c->n_gen; i++)
      n += strcmp(c->gen[i].fuel, fuels[f]) == 0;
    assert_int_equal(n, counts[f]);
  }
  assert_string_equal(c->gen[0].fuel, "wind");
  assert_string_equal(c->bus[1999].name, "BRYAN 1 2"); /* line 9459 */
  assert_int_equal(ng_matpower_bus_index(c, 8160), 1999);
  assert_true(ng_test_warned(&l.w, 6363, "mpc.gentype ignored"));
  assert_int_equal(l.w.n, 1);
  unload(&l);
}

static void test_matpower_reads_northeast_ep36_and_warns_of_its_extra_tables(void **state) {
  (void)state;
  loaded l;
  load("coupled/northeast/EP36.m", &l);
  const ng_matpower_case *c = &l.c;
  assert_null(c->name); /* EP36.m has no function header */
  assert_int_equal(c->n_bus, 36);
  assert_int_equal(c->n_gen, 91);
  assert_int_equal(c->n_branch, 121);
  assert_int_equal(c->n_gencost, 91);
  /* line 14: 1 3 50881.65 -1871.47 ... */
  assert_int_equal(c->ref_bus, 0);
  assert_true(c->bus[0].pd == 50881.65 && c->bus[0].qd == -1871.47);
  /* mpc.bus_name is a one-column string matrix here (line 470) */
  assert_string_equal(c->bus[0].name, "Alburtis");
  /* line 145: 81615 0.0 0.0 -374.4 -2477.5 0 100 1 3515.0 0.0 ... */
  assert_int_equal(c->gen[90].bus, 81615);
  assert_true(c->gen[90].qmax == -374.4 && c->gen[90].pmax == 3515.0);
  /* line 151: 76663 1 0.03 0.29827 0 0.0 0.0 0.0 1 0.0 1 -27.64 27.64 */
  assert_int_equal(c->branch[0].f_bus, 76663);
  assert_int_equal(c->branch[0].t_bus, 1);
  assert_true(c->branch[0].x == 0.29827 && c->branch[0].angmin == -27.64);
  /* line 369: 2 0 0 3 0.0 799.2 0.0 */
  assert_true(c->gencost[90].coef[1] == 799.2);
  const long lines[] = {8, 9, 374, 509, 604, 729, 769};
  const char *names[] = {"power_opf_weight", "gas_price_weight", "gen_gas",      "gen_name",
                         "branch_name",      "bus_geo",          "branch_length"};
  for (size_t i = 0; i < 7; i++)
    assert_true(ng_test_warned(&l.w, lines[i], names[i]));
  assert_int_equal(l.w.n, 7);
  unload(&l);
}

static void test_matpower_reads_belgian_case14_and_ignores_ne_branch(void **state) {
  (void)state;
  loaded l;
  load("coupled/belgian-ieee14/case14.m", &l);
  assert_int_equal(l.c.n_bus, 14);
  assert_int_equal(l.c.n_gen, 5);
  assert_int_equal(l.c.n_branch, 20);
  /* line 49 (columns aligned with extra tabs): 8 0 17.4 24 -6 1.09 100 1 100 0 ... */
  assert_true(l.c.gen[4].qg == 17.4);
  assert_int_equal(l.c.gen[4].line, 49);
  assert_string_equal(l.c.bus[13].name, "Bus 14    LV");
  assert_true(ng_test_warned(&l.w, 109, "mpc.ne_branch ignored (20 x 14 matrix)"));
  assert_int_equal(l.w.n, 1);
  unload(&l);
}

/* Parses an edit of case9 that must fail at line expect_line with a message holding what. */
static void expect_case9_error(long line, const char *repl, long cut, long expect_line,
                               const char *what) {
  size_t len;
  char *text = ng_test_edit_data("power/case9.m", line, repl, cut, &len);
  assert_non_null(text);
  loaded l;
  int rc = parse_text(text, len, &l);
  free(text);
  if (rc != NG_EINVAL || l.err.line != expect_line || !strstr(l.err.message, what))
    fail_msg("edit of line %ld: rc %d, line %ld, message \"%s\"; expected line %ld, \"%s\"", line,
             rc, l.err.line, l.err.message, expect_line, what);
  assert_string_equal(l.err.pointer, "");
  assert_int_equal(l.c.n_bus, 0); /* left empty */
  assert_null(l.c.bus);
  unload(&l);
}

static void test_matpower_hostile_edits_of_case9_are_blamed_at_their_line(void **state) {
  (void)state;
  expect_case9_error(57, "\t8\t99\t0\t0.0625\t0\t250\t250\t250\t0\t0\t1\t-360\t360;", 0, 57,
                     "mpc.branch row 7: T_BUS 99 is not a bus");
  expect_case9_error(44,
                     "\t20\t163\t6.54\t300\t-300\t1.025\t100\t1\t300\t10\t0\t0\t0\t0\t0\t0\t0"
                     "\t0\t0\t0\t0;",
                     0, 44, "mpc.gen row 2: GEN_BUS 20 is not a bus");
  expect_case9_error(31, "\t2\t2\t0\t0\t0\t0\t1\t1\t0\t345\t1\t1.1\t0.9;", 0, 31,
                     "bus number 2 appears twice (first at line 30)");
  expect_case9_error(30, "\t2\t3\t0\t0\t0\t0\t1\t1\t0\t345\t1\t1.1\t0.9;", 0, 30,
                     "second reference bus");
  expect_case9_error(29, "\t1\t1\t0\t0\t0\t0\t1\t1\t0\t345\t1\t1.1\t0.9;", 0, 28,
                     "no reference bus");
  expect_case9_error(32, "\t4\t5\t0\t0\t0\t0\t1\t1\t0\t345\t1\t1.1\t0.9;", 0, 32, "bus type 5");
  expect_case9_error(32, "\t-4\t1\t0\t0\t0\t0\t1\t1\t0\t345\t1\t1.1\t0.9;", 0, 32,
                     "bus number -4 is not positive");
  expect_case9_error(32, "\t4.5\t1\t0\t0\t0\t0\t1\t1\t0\t345\t1\t1.1\t0.9;", 0, 32,
                     "4.5 is not an integer");
  /* ragged row: one entry fewer than the rows above */
  expect_case9_error(53, "\t5\t6\t0.039\t0.17\t150\t150\t150\t0\t0\t1\t-360\t360;", 0, 53,
                     "ragged row");
  /* huge and non-finite numbers */
  expect_case9_error(33, "\t5\t1\t1e400\t30\t0\t0\t1\t1\t0\t345\t1\t1.1\t0.9;", 0, 33,
                     "'1e400' is malformed, out of range");
  expect_case9_error(33, "\t5\t1\tInf\t30\t0\t0\t1\t1\t0\t345\t1\t1.1\t0.9;", 0, 33,
                     "mpc.bus row 5, column 3 (PD): Inf is not a finite number");
  expect_case9_error(33, "\t5\t1\t'90'\t30\t0\t0\t1\t1\t0\t345\t1\t1.1\t0.9;", 0, 33,
                     "expected a number, found '90'");
  /* truncated in the middle of the branch table: the bracket of line 50 is never closed */
  expect_case9_error(0, NULL, 55, 50, "[ opened at line 50 is not closed");
  /* truncated in a string */
  expect_case9_error(20, "mpc.version = '2", 0, 20, "string is not closed");
  /* gencost: one row short, a row whose NCOST overruns it, a bad model, decreasing points */
  expect_case9_error(69, NULL, 0, 66, "mpc.gencost has 2 rows for 3 generators");
  expect_case9_error(67, "\t2\t1500\t0\t4\t0.11\t5\t150;", 0, 67, "NCOST 4");
  expect_case9_error(67, "\t3\t1500\t0\t3\t0.11\t5\t150;", 0, 67, "MODEL 3");
  expect_case9_error(67, "\t1\t1500\t0\t1\t0.11\t5\t150;", 0, 67, "at least 2 points");
  /* a first row wider than the others: the width is the first row's, line 68 is ragged */
  expect_case9_error(67, "\t1\t1500\t0\t2\t10\t5\t5\t6\t0;", 0, 68,
                     "ragged row: 7 entries where the rows above have 9");
  expect_case9_error(24, "mpc.baseMVA = -100;", 0, 24, "positive finite");
  expect_case9_error(20, "mpc.version = '3';", 0, 20, "must be '2'");
  expect_case9_error(20, "mpc.version = '1';", 0, 20, "version 1");
  expect_case9_error(20, "% no version", 0, 0, "no mpc.version");
  expect_case9_error(28, "mpc.bus = {", 0, 38, "unexpected ']'"); /* { closed by ] */
}

static const char mini[] = "function mpc = mini\n"
                           "mpc.version = '2';\n"
                           "mpc.baseMVA = 100;\n"
                           "mpc.bus = [\n"
                           "1 3 0 0 0 0 1 1 0 345 1 1.1 0.9;\n"
                           "2 1 90 30 0 0 1 1 0 345 1 1.1 0.9;\n"
                           "];\n"
                           "mpc.gen = [\n"
                           "1 72.3 27.03 300 -300 1.04 100 1 250 10;\n"
                           "];\n"
                           "mpc.branch = [\n"
                           "1 2 0 0.0576 0 250 250 250 0 0 1 -360 360;\n"
                           "];\n";

/* mini followed by extra; returns the parse code. */
static int parse_mini(const char *extra, loaded *l) {
  char text[4096];
  snprintf(text, sizeof text, "%s%s", mini, extra);
  return parse_text(text, strlen(text), l);
}

static void test_matpower_optional_tables_and_their_checks(void **state) {
  (void)state;
  loaded l;
  assert_int_equal(parse_mini("", &l), NG_OK);
  assert_int_equal(l.c.n_gencost, 0);
  assert_null(l.c.gencost);
  assert_int_equal(l.c.gen_cols, 10);
  unload(&l);
  /* piecewise linear costs; a reactive block ignored with a warning at its first row */
  assert_int_equal(parse_mini("mpc.gencost = [\n1 0 0 3 0 0 100 2000 250 6000;\n"
                              "2 0 0 2 1 0 0 0 0 0;\n];\n"
                              "mpc.areas = [1 1];\n",
                              &l),
                   NG_OK);
  assert_int_equal(l.c.n_gencost, 1);
  assert_int_equal(l.c.gencost[0].model, NG_MATPOWER_PIECEWISE_LINEAR);
  assert_int_equal(l.c.gencost[0].ncost, 3);
  assert_true(l.c.gencost[0].coef[4] == 250.0 && l.c.gencost[0].coef[5] == 6000.0);
  assert_true(ng_test_warned(&l.w, 16, "reactive power costs"));
  assert_true(ng_test_warned(&l.w, 18, "mpc.areas ignored"));
  unload(&l);
  assert_int_equal(parse_mini("mpc.gencost = [\n1 0 0 2 100 0 50 10;\n];\n", &l), NG_EINVAL);
  assert_int_equal(l.err.line, 15);
  assert_non_null(strstr(l.err.message, "increasing p"));
  unload(&l);
  assert_int_equal(parse_mini("mpc.bus_name = {'a'};\n", &l), NG_EINVAL);
  assert_int_equal(l.err.line, 14);
  assert_non_null(strstr(l.err.message, "1 rows for 2"));
  unload(&l);
  assert_int_equal(parse_mini("mpc.bus_name = {'a'; 7};\n", &l), NG_EINVAL);
  assert_non_null(strstr(l.err.message, "mpc.bus_name row 2 is a number"));
  unload(&l);
  assert_int_equal(parse_mini("mpc.genfuel = {'coal'};\nbaseMVA = 3;\n", &l), NG_OK);
  assert_string_equal(l.c.gen[0].fuel, "coal");
  assert_true(ng_test_warned(&l.w, 15, "baseMVA ignored: not a field of mpc"));
  unload(&l);
}

static void test_matpower_refuses_version_1_and_short_tables(void **state) {
  (void)state;
  loaded l;
  const char v1[] = "function [baseMVA, bus, gen, branch, areas, gencost] = case9\n"
                    "baseMVA = 100;\n";
  assert_int_equal(parse_text(v1, strlen(v1), &l), NG_EINVAL);
  assert_int_equal(l.err.line, 1);
  assert_non_null(strstr(l.err.message, "version 1"));
  assert_non_null(strstr(l.err.message, "savecase"));
  unload(&l);
  const char v1_plain[] = "baseMVA = 100;\nbus = [1 3 0 0 0 0 1 1 0 345 1 1.1 0.9];\n";
  assert_int_equal(parse_text(v1_plain, strlen(v1_plain), &l), NG_EINVAL);
  assert_int_equal(l.err.line, 2);
  assert_non_null(strstr(l.err.message, "version 1"));
  unload(&l);
  const char short_bus[] = "mpc.version = '2';\nmpc.baseMVA = 100;\nmpc.bus = [\n"
                           "1 3 0 0 0 0 1 1 0 345 1 1.1;\n];\n";
  assert_int_equal(parse_text(short_bus, strlen(short_bus), &l), NG_EINVAL);
  assert_int_equal(l.err.line, 4);
  assert_non_null(strstr(l.err.message, "mpc.bus has 12 columns"));
  unload(&l);
  const char no_gen[] = "mpc.version = '2';\nmpc.baseMVA = 100;\nmpc.bus = [\n"
                        "1 3 0 0 0 0 1 1 0 345 1 1.1 0.9;\n];\n";
  assert_int_equal(parse_text(no_gen, strlen(no_gen), &l), NG_EINVAL);
  assert_non_null(strstr(l.err.message, "the case has no mpc.gen"));
  unload(&l);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_matpower_reads_case9_counts_and_branch_reactances),
      cmocka_unit_test(test_matpower_reads_case14_bus_names_and_generators),
      cmocka_unit_test(test_matpower_reads_case118_reference_bus_and_names),
      cmocka_unit_test(test_matpower_reads_activsg2000_with_fuels_in_bounded_time),
      cmocka_unit_test(test_matpower_reads_northeast_ep36_and_warns_of_its_extra_tables),
      cmocka_unit_test(test_matpower_reads_belgian_case14_and_ignores_ne_branch),
      cmocka_unit_test(test_matpower_hostile_edits_of_case9_are_blamed_at_their_line),
      cmocka_unit_test(test_matpower_optional_tables_and_their_checks),
      cmocka_unit_test(test_matpower_refuses_version_1_and_short_tables),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
