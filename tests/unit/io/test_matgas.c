/* test_matgas.c: the Matgas reader on the shared GasModels and GasPowerModels files, values read
 * off them by hand, and on hostile edits that must be blamed at the right line. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>

#include <cmocka.h>

#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "base/clock.h"
#include "datafile.h"
#include "io/matgas.h"

typedef struct loaded {
  ng_matgas_case c;
  ng_io_warnings w;
  ng_error err;
} loaded;

static int parse_text(const char *text, size_t len, loaded *l) {
  memset(&l->w, 0, sizeof l->w);
  ng_error_init(&l->err);
  return ng_matgas_parse(text, len, &l->c, &l->w, &l->err);
}

static void load(const char *relpath, loaded *l) {
  size_t len;
  char *text = ng_test_read_data(relpath, &len);
  assert_non_null(text);
  if (parse_text(text, len, l) != NG_OK)
    fail_msg("%s:%ld: %s", relpath, l->err.line, l->err.message);
  free(text);
}

static void unload(loaded *l) {
  ng_matgas_free(&l->c);
  ng_io_warnings_free(&l->w);
}

static const ng_matgas_table *table(const loaded *l, ng_matgas_kind k) {
  return &l->c.table[k];
}

/* Row count of every kind, SIZE_MAX for a table the file does not have. */
static void assert_rows(const loaded *l, const size_t rows[NG_MATGAS_KINDS]) {
  for (int k = 0; k < NG_MATGAS_KINDS; k++) {
    const ng_matgas_table *t = table(l, (ng_matgas_kind)k);
    if (rows[k] == SIZE_MAX) {
      assert_false(t->present);
      assert_int_equal(t->rows, 0);
    } else {
      if (!t->present || t->rows != rows[k])
        fail_msg("mgc.%s: %zu rows, expected %zu", ng_matgas_kind_name((ng_matgas_kind)k), t->rows,
                 rows[k]);
    }
  }
}

#define ABSENT SIZE_MAX

static void test_matgas_reads_gaslib40_constants_tables_and_coordinates(void **state) {
  (void)state;
  loaded l;
  load("gas/gaslib-40-E.m", &l);
  const ng_matgas_case *c = &l.c;
  assert_string_equal(c->name, "gaslib-40");
  assert_string_equal(c->units, "si");
  assert_int_equal(c->is_per_unit, 0);
  /* lines 4-17 */
  assert_true(c->gas_specific_gravity == 0.6 && c->specific_heat_capacity_ratio == 1.4);
  assert_true(c->temperature == 273.15 && c->compressibility_factor == 0.8);
  assert_true(c->gas_molar_mass == 0.01857 && c->R == 8.314);
  assert_true(c->base_pressure == 8101325.0 && c->base_length == 5000.0);
  assert_true(c->base_flow == 604.0 && c->sound_speed == 312.806);
  assert_true(isnan(c->standard_density) && isnan(c->base_mass));
  const size_t rows[NG_MATGAS_KINDS] = {
      [NG_MATGAS_JUNCTION] = 40,      [NG_MATGAS_PIPE] = 39,
      [NG_MATGAS_COMPRESSOR] = 6,     [NG_MATGAS_SHORT_PIPE] = ABSENT,
      [NG_MATGAS_RESISTOR] = ABSENT,  [NG_MATGAS_LOSS_RESISTOR] = ABSENT,
      [NG_MATGAS_REGULATOR] = ABSENT, [NG_MATGAS_VALVE] = ABSENT,
      [NG_MATGAS_RECEIPT] = 3,        [NG_MATGAS_DELIVERY] = 29,
      [NG_MATGAS_TRANSFER] = ABSENT,  [NG_MATGAS_STORAGE] = ABSENT};
  assert_rows(&l, rows);
  assert_int_equal(l.w.n, 0);
  /* line 22: 0 101325 8101325 101325 0 1 'gaslib-40' 0 48.9636 6.8376 */
  const ng_matgas_table *j = table(&l, NG_MATGAS_JUNCTION);
  assert_int_equal(j->ncols, 10);
  assert_int_equal(j->id[0], 0);
  assert_int_equal(j->lines[0], 22);
  assert_true(ng_matgas_number(j, 0, "p_min") == 101325.0);
  assert_true(ng_matgas_number(j, 0, "p_max") == 8101325.0);
  assert_true(ng_matgas_number(j, 0, "lat") == 48.9636);
  assert_true(ng_matgas_number(j, 0, "lon") == 6.8376);
  const ng_matgas_column *pn = ng_matgas_column_find(j, "pipeline_name");
  assert_non_null(pn->text);
  assert_string_equal(pn->text[0], "gaslib-40");
  assert_true(isnan(pn->number[0]));
  /* line 61: 39 101325 7101325 101325 0 1 'gaslib-40' 39 48.8570 6.9910 */
  assert_int_equal(j->id[39], 39);
  assert_true(ng_matgas_number(j, 39, "lat") == 48.857 && ng_matgas_number(j, 39, "lon") == 6.991);
  assert_true(isnan(ng_matgas_number(j, 0, "no_such_column")));
  assert_true(isnan(ng_matgas_number(j, 40, "lat")));
  /* line 67: 0 0 5 1.0 13071.0852 0.0071 101325 8101325 1 */
  const ng_matgas_table *p = table(&l, NG_MATGAS_PIPE);
  assert_int_equal(p->ncols, 9);
  assert_int_equal(p->fr_junction[0], 0);
  assert_int_equal(p->to_junction[0], 5);
  assert_null(p->junction);
  assert_true(ng_matgas_number(p, 0, "length") == 13071.0852);
  assert_true(ng_matgas_number(p, 0, "friction_factor") == 0.0071);
  /* line 105: 38 12 34 0.8 65532.2127 ... */
  assert_int_equal(p->id[38], 38);
  assert_int_equal(p->fr_junction[38], 12);
  assert_int_equal(p->to_junction[38], 34);
  assert_int_equal(p->lines[38], 105);
  assert_true(ng_matgas_number(p, 38, "diameter") == 0.8);
  /* line 111: 39 37 27 1.0 5.0 1e100 -1500 1500 ... 1 10.0 0 */
  const ng_matgas_table *k = table(&l, NG_MATGAS_COMPRESSOR);
  assert_int_equal(k->id[0], 39);
  assert_int_equal(k->fr_junction[0], 37);
  assert_true(ng_matgas_number(k, 0, "c_ratio_max") == 5.0);
  assert_true(ng_matgas_number(k, 0, "power_max") == 1e100);
  assert_true(ng_matgas_number(k, 0, "flow_min") == -1500.0);
  assert_true(ng_matgas_number(k, 0, "directionality") == 0.0);
  /* line 122: 0 0 0 202 201.3886 1 1 */
  const ng_matgas_table *r = table(&l, NG_MATGAS_RECEIPT);
  assert_int_equal(r->junction[0], 0);
  assert_null(r->fr_junction);
  assert_true(ng_matgas_number(r, 0, "injection_max") == 202.0);
  assert_true(ng_matgas_number(r, 0, "injection_nominal") == 201.3886);
  /* line 158: 31 31 0 20.8333 20.8333 0 1 */
  const ng_matgas_table *d = table(&l, NG_MATGAS_DELIVERY);
  assert_int_equal(d->id[28], 31);
  assert_int_equal(d->lines[28], 158);
  assert_true(ng_matgas_number(d, 28, "withdrawal_max") == 20.8333);
  assert_int_equal(ng_matgas_junction_index(c, 31), 31);
  assert_int_equal(ng_matgas_junction_index(c, 40), SIZE_MAX);
  unload(&l);
}

static void test_matgas_reads_gaslib582_with_its_regulator_extension_in_bounded_time(void **state) {
  (void)state;
  size_t len;
  char *text = ng_test_read_data("gas/gaslib-582-G.m", &len);
  assert_non_null(text);
  loaded l;
  double t0 = ng_clock_s();
  assert_int_equal(parse_text(text, len, &l), NG_OK);
  double elapsed_ms = (ng_clock_s() - t0) * 1e3;
  print_message("gaslib-582-G.m (%zu bytes) read in %.2f ms\n", len, elapsed_ms);
  assert_true(elapsed_ms < 5000.0); /* a few ms; generous for ASan on a loaded machine */
  free(text);
  assert_string_equal(l.c.name, "gaslib_582");
  assert_true(l.c.base_flow == 1882.5843611111 && l.c.base_pressure == 12101325.0);
  const size_t rows[NG_MATGAS_KINDS] = {
      [NG_MATGAS_JUNCTION] = 605,    [NG_MATGAS_PIPE] = 278,
      [NG_MATGAS_COMPRESSOR] = 5,    [NG_MATGAS_SHORT_PIPE] = 269,
      [NG_MATGAS_RESISTOR] = 8,      [NG_MATGAS_LOSS_RESISTOR] = ABSENT,
      [NG_MATGAS_REGULATOR] = 46,    [NG_MATGAS_VALVE] = 26,
      [NG_MATGAS_RECEIPT] = 11,      [NG_MATGAS_DELIVERY] = 50,
      [NG_MATGAS_TRANSFER] = ABSENT, [NG_MATGAS_STORAGE] = ABSENT};
  assert_rows(&l, rows);
  assert_int_equal(l.w.n, 0);
  /* line 22: 0 101325 12101325 101325 0 1 'gaslib-582' 0 48.4487 10.0667 */
  const ng_matgas_table *j = table(&l, NG_MATGAS_JUNCTION);
  assert_true(ng_matgas_number(j, 0, "p_max") == 12101325.0);
  assert_true(ng_matgas_number(j, 0, "lon") == 10.0667);
  /* line 632: 0 32 174 1.3 39747.481 0.0063 201325 8501325 1 */
  const ng_matgas_table *p = table(&l, NG_MATGAS_PIPE);
  assert_int_equal(p->fr_junction[0], 32);
  assert_int_equal(p->to_junction[0], 174);
  assert_true(ng_matgas_number(p, 0, "length") == 39747.481);
  /* line 925: 278 148 0 1 1 */
  const ng_matgas_table *sp = table(&l, NG_MATGAS_SHORT_PIPE);
  assert_int_equal(sp->id[0], 278);
  assert_int_equal(sp->to_junction[0], 0);
  assert_int_equal(sp->lines[0], 925);
  /* line 1199: 601 189 188 7377164597 1 1 1 */
  const ng_matgas_table *rs = table(&l, NG_MATGAS_RESISTOR);
  assert_int_equal(rs->id[0], 601);
  assert_true(ng_matgas_number(rs, 0, "drag") == 7377164597.0);
  assert_true(ng_matgas_number(rs, 0, "is_bidirectional") == 1.0);
  /* line 1212: 578 167 2300167 0 1 -8000 8000 1, and mgc.regulator_data (line 1364) adds
   * is_bidirectional = 1 (line 1365) */
  const ng_matgas_table *rg = table(&l, NG_MATGAS_REGULATOR);
  assert_int_equal(rg->ncols, 9);
  assert_int_equal(rg->to_junction[0], 2300167);
  assert_true(ng_matgas_number(rg, 0, "reduction_factor_max") == 1.0);
  assert_true(ng_matgas_number(rg, 0, "flow_min") == -8000.0);
  assert_true(ng_matgas_number(rg, 0, "is_bidirectional") == 1.0);
  assert_string_equal(rg->cols[8].name, "is_bidirectional");
  /* line 1263: 552 169 173 1 */
  const ng_matgas_table *v = table(&l, NG_MATGAS_VALVE);
  assert_int_equal(v->id[0], 552);
  assert_int_equal(v->fr_junction[0], 169);
  assert_true(ng_matgas_number(v, 0, "status") == 1.0);
  /* line 1294: 3 3 0 131.2878 131.2878 1 1; line 1310: 31 31 0 333.7417 333.7417 0 1 */
  assert_true(ng_matgas_number(table(&l, NG_MATGAS_RECEIPT), 0, "injection_max") == 131.2878);
  assert_true(ng_matgas_number(table(&l, NG_MATGAS_DELIVERY), 0, "withdrawal_max") == 333.7417);
  unload(&l);
}

static void test_matgas_reads_case6_storage_transfers_and_header_columns(void **state) {
  (void)state;
  loaded l;
  load("gas/case-6-storage.m", &l);
  const ng_matgas_case *c = &l.c;
  assert_string_equal(c->name, "model6_new_format");
  assert_true(c->economic_weighting == 0.95 && c->sound_speed == 371.6643);
  assert_true(c->compressibility_factor == 1.0 && c->base_flow == 8071.8);
  const size_t rows[NG_MATGAS_KINDS] = {
      [NG_MATGAS_JUNCTION] = 6,       [NG_MATGAS_PIPE] = 4,
      [NG_MATGAS_COMPRESSOR] = 2,     [NG_MATGAS_SHORT_PIPE] = ABSENT,
      [NG_MATGAS_RESISTOR] = ABSENT,  [NG_MATGAS_LOSS_RESISTOR] = ABSENT,
      [NG_MATGAS_REGULATOR] = ABSENT, [NG_MATGAS_VALVE] = ABSENT,
      [NG_MATGAS_RECEIPT] = 1,        [NG_MATGAS_DELIVERY] = 5,
      [NG_MATGAS_TRANSFER] = 5,       [NG_MATGAS_STORAGE] = 1};
  assert_rows(&l, rows);
  /* line 19: 1 3000000 6000000 4000000 1 1 'synthetic6' '1' -0.6550 0 (edi_id is text) */
  const ng_matgas_table *j = table(&l, NG_MATGAS_JUNCTION);
  assert_true(ng_matgas_number(j, 0, "junction_type") == 1.0);
  assert_string_equal(ng_matgas_column_find(j, "edi_id")->text[0], "1");
  assert_true(ng_matgas_number(j, 0, "lat") == -0.655);
  /* line 30: 12 columns, the last num_spatial_discretization_points = 1 */
  assert_true(ng_matgas_number(table(&l, NG_MATGAS_PIPE), 0, "num_spatial_discretization_points") ==
              1.0);
  /* line 39: 15 of the 27 default compressor columns; directionality 2 */
  const ng_matgas_table *k = table(&l, NG_MATGAS_COMPRESSOR);
  assert_int_equal(k->ncols, 15);
  assert_true(ng_matgas_number(k, 0, "directionality") == 2.0);
  assert_true(ng_matgas_number(k, 0, "power_max") == 3000000.0);
  /* line 46: 1 2 0 30.0 0 1 1 3.0 2.0 'LDC_A' */
  const ng_matgas_table *t = table(&l, NG_MATGAS_TRANSFER);
  assert_int_equal(t->junction[0], 2);
  assert_true(ng_matgas_number(t, 0, "withdrawal_max") == 30.0);
  assert_true(ng_matgas_number(t, 0, "offer_price") == 2.0);
  assert_string_equal(ng_matgas_column_find(t, "exchange_point_name")->text[3], "PP_A");
  /* line 56: 1 1 0 500 500 1 1 1.25 */
  assert_true(ng_matgas_number(table(&l, NG_MATGAS_RECEIPT), 0, "offer_price") == 1.25);
  /* line 71 names the 16 storage columns; line 73 holds the row */
  const ng_matgas_table *s = table(&l, NG_MATGAS_STORAGE);
  assert_int_equal(s->ncols, 16);
  assert_int_equal(s->junction[0], 3);
  assert_int_equal(s->lines[0], 73);
  assert_true(ng_matgas_number(s, 0, "well_depth") == 3962.4);
  assert_true(ng_matgas_number(s, 0, "total_field_capacity") == 620000000.0);
  assert_true(ng_matgas_number(s, 0, "flow_withdrawal_rate_max") == 1000.0);
  unload(&l);
}

static void test_matgas_reads_northeast_ng146_per_unit(void **state) {
  (void)state;
  loaded l;
  load("coupled/northeast/NG146.m", &l);
  const ng_matgas_case *c = &l.c;
  assert_string_equal(c->name, "TC_PennToNortheast_wValves.json");
  assert_int_equal(c->is_per_unit, 1);
  assert_true(c->standard_density == 0.717 && c->energy_factor == 5.8811473e-10);
  assert_true(c->base_length == 1.0 && c->base_pressure == 8273712.0);
  /* counted with awk between each `mgc.<table> = [` and its `];` */
  const size_t rows[NG_MATGAS_KINDS] = {
      [NG_MATGAS_JUNCTION] = 146,    [NG_MATGAS_PIPE] = 93,
      [NG_MATGAS_COMPRESSOR] = 29,   [NG_MATGAS_SHORT_PIPE] = ABSENT,
      [NG_MATGAS_RESISTOR] = ABSENT, [NG_MATGAS_LOSS_RESISTOR] = ABSENT,
      [NG_MATGAS_REGULATOR] = 42,    [NG_MATGAS_VALVE] = 0,
      [NG_MATGAS_RECEIPT] = 24,      [NG_MATGAS_DELIVERY] = 60,
      [NG_MATGAS_TRANSFER] = ABSENT, [NG_MATGAS_STORAGE] = ABSENT};
  assert_rows(&l, rows);
  /* line 24: 1 0.4167 1 0.4167 0 1 'northeast' 1 40.14051 -80.478524 */
  const ng_matgas_table *j = table(&l, NG_MATGAS_JUNCTION);
  assert_true(ng_matgas_number(j, 0, "lat") == 40.14051);
  assert_true(ng_matgas_number(j, 0, "lon") == -80.478524);
  /* line 273: 3 3 103 1 1.05 1e+30 -634.6914 634.6914 ... */
  const ng_matgas_table *k = table(&l, NG_MATGAS_COMPRESSOR);
  assert_int_equal(k->to_junction[0], 103);
  assert_true(ng_matgas_number(k, 0, "power_max") == 1e30);
  /* line 307: 1008 8 4200008 0 1 -634.6914 634.6914 1 */
  const ng_matgas_table *rg = table(&l, NG_MATGAS_REGULATOR);
  assert_int_equal(rg->id[0], 1008);
  assert_int_equal(rg->to_junction[0], 4200008);
  assert_int_equal(rg->lines[0], 307);
  assert_true(ng_matgas_junction_index(c, 4200008) != SIZE_MAX);
  /* line 388: 7 7 0.0411 0.0411 0.0411 0 1 */
  assert_true(ng_matgas_number(table(&l, NG_MATGAS_DELIVERY), 0, "withdrawal_max") == 0.0411);
  assert_int_equal(l.w.n, 0);
  unload(&l);
}

static void test_matgas_reads_belgian_and_warns_of_network_expansion(void **state) {
  (void)state;
  loaded l;
  load("coupled/belgian-ieee14/belgian.m", &l);
  assert_string_equal(l.c.name, "belgian-ne");
  assert_true(l.c.standard_density == 1.0 && l.c.energy_factor == 2.61590529e-08);
  const size_t rows[NG_MATGAS_KINDS] = {
      [NG_MATGAS_JUNCTION] = 22,      [NG_MATGAS_PIPE] = 24,
      [NG_MATGAS_COMPRESSOR] = 3,     [NG_MATGAS_SHORT_PIPE] = 0,
      [NG_MATGAS_RESISTOR] = 0,       [NG_MATGAS_LOSS_RESISTOR] = ABSENT,
      [NG_MATGAS_REGULATOR] = ABSENT, [NG_MATGAS_VALVE] = 0,
      [NG_MATGAS_RECEIPT] = 12,       [NG_MATGAS_DELIVERY] = 11,
      [NG_MATGAS_TRANSFER] = ABSENT,  [NG_MATGAS_STORAGE] = ABSENT};
  assert_rows(&l, rows);
  /* line 44: 81 0 6620000 0 0 1 'belgian' 81 50.400676 5.855991 */
  const ng_matgas_table *j = table(&l, NG_MATGAS_JUNCTION);
  assert_int_equal(j->id[20], 81);
  assert_true(ng_matgas_number(j, 20, "lat") == 50.400676);
  /* mgc.junction_data (line 175) adds price_zone: 1 for the first junction, -1 after */
  assert_int_equal(j->ncols, 11);
  assert_true(ng_matgas_number(j, 0, "price_zone") == 1.0);
  assert_true(ng_matgas_number(j, 21, "price_zone") == -1.0);
  /* line 73: 111 81 9 0.3955 5000 0.0082 0 6620000 1 */
  const ng_matgas_table *p = table(&l, NG_MATGAS_PIPE);
  assert_int_equal(p->id[22], 111);
  assert_int_equal(p->fr_junction[22], 81);
  assert_true(ng_matgas_number(p, 22, "diameter") == 0.3955);
  assert_true(ng_test_warned(&l.w, 135, "mgc.ne_pipe ignored: network expansion"));
  assert_true(ng_test_warned(&l.w, 164, "mgc.ne_compressor ignored"));
  assert_true(ng_test_warned(&l.w, 169, "mgc.price_zone ignored (1 x 10 matrix)"));
  assert_int_equal(l.w.n, 3);
  unload(&l);
}

/* Parses an edit of relpath that must fail at expect_line with a message holding what. */
static void expect_error(const char *relpath, long line, const char *repl, long cut,
                         long expect_line, const char *what) {
  size_t len;
  char *text = ng_test_edit_data(relpath, line, repl, cut, &len);
  assert_non_null(text);
  loaded l;
  int rc = parse_text(text, len, &l);
  free(text);
  if (rc != NG_EINVAL || l.err.line != expect_line || !strstr(l.err.message, what))
    fail_msg("%s, edit of line %ld: rc %d, line %ld, \"%s\"; expected line %ld, \"%s\"", relpath,
             line, rc, l.err.line, l.err.message, expect_line, what);
  assert_string_equal(l.err.pointer, "");
  assert_false(l.c.table[NG_MATGAS_JUNCTION].present); /* left empty */
  unload(&l);
}

static void test_matgas_hostile_edits_are_blamed_at_their_line(void **state) {
  (void)state;
  const char *g40 = "gas/gaslib-40-E.m";
  expect_error(g40, 67, "0 0 99 1.0 13071.0852 0.0071 101325 8101325 1", 0, 67,
               "mgc.pipe row 1 (id 0): to_junction 99 is not a junction");
  expect_error(g40, 130, "3 77 0 20.8333 20.8333 0 1", 0, 130,
               "mgc.delivery row 1 (id 3): junction_id 77 is not a junction");
  expect_error(g40, 112, "40 13 32 1.0 5.0 1e100 -1500 1500 101325 8101325 101325 8101325 1 10", 0,
               112, "ragged row: 14 entries where the rows above have 15");
  expect_error(g40, 23, "0 3101325 8101325 3101325 0 1 'gaslib-40' 1 48.8195 6.0380", 0, 23,
               "mgc.junction: id 0 appears twice (first at line 22)");
  expect_error(g40, 68, "1 32 18 'x' 76893.5508 0.0074 101325 8101325 1", 0, 68,
               "mgc.pipe row 2, column 4 (diameter): expected a number, found 'x'");
  expect_error(g40, 68, "1.5 32 18 0.8 76893.5508 0.0074 101325 8101325 1", 0, 68,
               "(id): 1.5 is not an integer");
  expect_error(g40, 68, "1 32 18 0.8 1e999 0.0074 101325 8101325 1", 0, 68, "out of range");
  expect_error(g40, 68, "1 32 18 0.8 NaN 0.0074 101325 8101325 1", 0, 68,
               "(length): NaN is not a finite number");
  expect_error(g40, 8, "mgc.units = 'metric';", 0, 8, "'si' or 'usc'");
  expect_error(g40, 8, "% no units", 0, 0, "no mgc.units");
  expect_error(g40, 4, "mgc.gas_specific_gravity = 'light';", 0, 4, "must be a finite number");
  expect_error(g40, 21, "mgc.junction_table = [", 0, 0, "no mgc.junction");
  /* truncated inside the pipe table: its bracket (line 66) is never closed */
  expect_error(g40, 0, NULL, 80, 66, "[ opened at line 66 is not closed");
  /* gaslib-582: the regulator extension one row short */
  expect_error("gas/gaslib-582-G.m", 1365, NULL, 0, 1364,
               "mgc.regulator_data has 45 rows, mgc.regulator has 46");
  /* case-6: a storage header that names 15 columns for 16 */
  expect_error("gas/case-6-storage.m", 71,
               "%column_names% id junction_id well_diameter well_depth well_friction_factor "
               "reservoir_p_max base_gas_capacity total_field_capacity "
               "initial_field_capacity_percent reduction_factor_max c_ratio_max status "
               "flow_injection_rate_min flow_injection_rate_max flow_withdrawal_rate_min",
               0, 71, "15 column names for mgc.storage, a table of 16 columns");
}

/* The smallest case: two junctions and a pipe, then extra. */
static int parse_small(const char *extra, loaded *l) {
  char text[4096];
  snprintf(text, sizeof text,
           "function mgc = small\n"
           "mgc.units = 'si';\n"
           "mgc.junction = [\n"
           "1 3e6 6e6 4e6 1 1\n"
           "2 3e6 6e6 3e6 0 1\n"
           "];\n"
           "mgc.pipe = [\n"
           "7 1 2 0.6 50000 0.01 3e6 6e6 1\n"
           "];\n"
           "%s",
           extra);
  return parse_text(text, strlen(text), l);
}

static void test_matgas_column_names_order_and_unknown_columns_are_honoured(void **state) {
  (void)state;
  loaded l;
  /* line 10-12: columns in a different order, one unknown text column kept by name */
  assert_int_equal(parse_small("%column_names% to_junction status id fr_junction colour\n"
                               "mgc.valve = [\n"
                               "1 1 9 2 'red'\n"
                               "];\n",
                               &l),
                   NG_OK);
  const ng_matgas_table *v = table(&l, NG_MATGAS_VALVE);
  assert_int_equal(v->id[0], 9);
  assert_int_equal(v->fr_junction[0], 2);
  assert_int_equal(v->to_junction[0], 1);
  assert_int_equal(v->lines[0], 12);
  assert_string_equal(ng_matgas_column_find(v, "colour")->text[0], "red");
  assert_int_equal(l.w.n, 0);
  unload(&l);
  /* a loss_resistor past its 5 default columns: the sixth is col_6, with a warning */
  assert_int_equal(parse_small("mgc.loss_resistor = [\n3 2 1 1e5 1 42\n];\nmgc.temp = 3;\n", &l),
                   NG_OK);
  const ng_matgas_table *lr = table(&l, NG_MATGAS_LOSS_RESISTOR);
  assert_true(ng_matgas_number(lr, 0, "p_loss") == 1e5);
  assert_true(ng_matgas_number(lr, 0, "col_6") == 42.0);
  assert_true(ng_test_warned(&l.w, 10, "more columns than GasModels' defaults"));
  assert_true(ng_test_warned(&l.w, 13, "mgc.temp ignored"));
  unload(&l);
  /* references checked in every table, missing reference columns refused */
  assert_int_equal(parse_small("mgc.storage = [\n1 5\n];\n", &l), NG_EINVAL);
  assert_int_equal(l.err.line, 11);
  assert_non_null(strstr(l.err.message, "junction_id 5 is not a junction"));
  unload(&l);
  assert_int_equal(parse_small("%column_names% id to_junction\nmgc.resistor = [\n1 2\n];\n", &l),
                   NG_EINVAL);
  assert_int_equal(l.err.line, 10);
  assert_non_null(strstr(l.err.message, "mgc.resistor has no column fr_junction"));
  unload(&l);
  /* an extension must not repeat a column, nor extend an absent table */
  assert_int_equal(parse_small("%column_names% status\nmgc.pipe_data = [\n1\n];\n", &l), NG_EINVAL);
  assert_int_equal(l.err.line, 10);
  assert_non_null(strstr(l.err.message, "adds column status, which mgc.pipe has already"));
  unload(&l);
  assert_int_equal(parse_small("%column_names% x\nmgc.valve_data = [\n1\n];\n", &l), NG_EINVAL);
  assert_non_null(strstr(l.err.message, "extends mgc.valve, which is absent"));
  unload(&l);
  /* a non-matrix table */
  assert_int_equal(parse_small("mgc.delivery = 3;\n", &l), NG_EINVAL);
  assert_int_equal(l.err.line, 10);
  unload(&l);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_matgas_reads_gaslib40_constants_tables_and_coordinates),
      cmocka_unit_test(test_matgas_reads_gaslib582_with_its_regulator_extension_in_bounded_time),
      cmocka_unit_test(test_matgas_reads_case6_storage_transfers_and_header_columns),
      cmocka_unit_test(test_matgas_reads_northeast_ng146_per_unit),
      cmocka_unit_test(test_matgas_reads_belgian_and_warns_of_network_expansion),
      cmocka_unit_test(test_matgas_hostile_edits_are_blamed_at_their_line),
      cmocka_unit_test(test_matgas_column_names_order_and_unknown_columns_are_honoured),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
