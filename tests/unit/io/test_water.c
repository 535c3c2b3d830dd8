/* test_water.c: the EPANET translator against hand computations from the files' numbers and
 * against EPANET's own hydraulics at time 0 (the toolkit's fixtures). */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>

#include <jansson.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "io/epanet.h"
#include "io/water.h"
#include "model/network.h"

#include "datafile.h"

/* Reads NG_TEST_DATA_DIR/water/<name> into *en. */
static void read_net(const char *name, ng_epanet_network *en) {
  char rel[128];
  snprintf(rel, sizeof rel, "water/%s", name);
  size_t len;
  char *text = ng_test_read_data(rel, &len);
  assert_non_null(text);
  ng_error err;
  ng_error_init(&err);
  int rc = ng_epanet_read(en, text, len, NULL, &err);
  free(text);
  if (rc != NG_OK)
    fail_msg("%s: line %ld: %s", name, err.line, err.message);
}

static void import_ok(const ng_epanet_network *en, ng_import *im) {
  ng_import_params p;
  ng_import_params_init(&p);
  ng_import_init(im);
  ng_error err;
  ng_error_init(&err);
  int rc = ng_import_water(im, en, &p, &err);
  if (rc != NG_OK)
    fail_msg("import: %s (%s, line %ld)", err.message, err.pointer, err.line);
}

/* Reads and imports NG_TEST_DATA_DIR/water/<name> with the default parameters. */
static void load(const char *name, ng_epanet_network *en, ng_import *im) {
  read_net(name, en);
  import_ok(en, im);
}

/* Imports inline EPANET text; returns the code with err filled (im freed unless NG_OK). */
static int import_text(const char *text, const ng_import_params *p, ng_import *im, ng_error *err) {
  ng_epanet_network en;
  ng_error_init(err);
  int rc = ng_epanet_read(&en, text, strlen(text), NULL, err);
  if (rc != NG_OK)
    fail_msg("reading: line %ld: %s", err->line, err->message);
  ng_import_params def;
  ng_import_params_init(&def);
  ng_import_init(im);
  rc = ng_import_water(im, &en, p ? p : &def, err);
  ng_epanet_free(&en);
  if (rc != NG_OK)
    ng_import_free(im);
  return rc;
}

static const ng_import_node_value *value_of(const ng_import_node_value *v, size_t n,
                                            const char *id) {
  for (size_t i = 0; i < n; i++)
    if (strcmp(v[i].id, id) == 0)
      return &v[i];
  return NULL;
}

/* The component pointer ("/water/pipes/3") of the EPANET component table/id, or NULL. */
static const char *component_of(const ng_import *im, const char *table, const char *id) {
  for (size_t i = 0; i < im->n_sources; i++)
    if (strcmp(im->sources[i].file, "water") == 0 && strcmp(im->sources[i].table, table) == 0 &&
        strcmp(im->sources[i].id, id) == 0)
      return im->sources[i].component;
  return NULL;
}

/* The index k of a component pointer "<list>/k". */
static size_t index_in(const char *component, const char *list) {
  size_t n = strlen(list);
  assert_non_null(component);
  assert_memory_equal(component, list, n);
  return (size_t)strtoul(component + n + 1, NULL, 10);
}

static const ng_import_derived *derived_at(const ng_import *im, const char *path) {
  for (size_t i = 0; i < im->n_derived; i++)
    if (strcmp(im->derived[i].path, path) == 0)
      return &im->derived[i];
  fail_msg("no derived value at %s", path);
  return NULL;
}

/* A derived value at "<component>/<member>" equal to value, with a rule stating its unit. */
static void assert_derived(const ng_import *im, const char *component, const char *member,
                           double value, const char *unit) {
  char path[NG_POINTER_MAX];
  snprintf(path, sizeof path, "%s/%s", component, member);
  const ng_import_derived *d = derived_at(im, path);
  assert_true(d->value == value);
  if (!strstr(d->rule, unit))
    fail_msg("%s: rule '%s' lacks its unit '%s'", path, d->rule, unit);
}

static bool warned(const ng_import *im, long line, const char *what) {
  for (size_t i = 0; i < im->n_warnings; i++)
    if (im->warnings[i].line == line && strstr(im->warnings[i].message, what))
      return true;
  return false;
}

#define REL(got, want, rel)                                                                        \
  do {                                                                                             \
    double g_ = (got), w_ = (want);                                                                \
    if (!(fabs(g_ - w_) <= (rel)*fabs(w_)))                                                        \
      fail_msg("%s = %.17g, want %.17g (rel %g)", #got, g_, w_, (double)(rel));                    \
  } while (0)

/* ---- agreement with EPANET ---------------------------------------------------------------- */

/* EPANET stops iterating when the flows change by less than ACCURACY = 0.001 of their sum: its
 * own heads and flows disagree at that level (on Net3 the flows its heads imply differ from the
 * flows it reports by up to 10% in links that carry 1e-4 m^3/s). The tolerances: heads within
 * 1e-4 m; every flow within ACCURACY x the mean |flow| of the links; flows of links that carry at
 * least 1% of the largest flow within 1e-3 relative. */
typedef struct agreement {
  double head_m, flow_abs, flow_rel_big; /* worst differences */
  double mean_flow, max_flow;
  size_t closed_links;
} agreement;

static agreement compare_with_fixture(const ng_import *im, const char *fixture) {
  char path[512];
  snprintf(path, sizeof path, "%s/water/%s", NG_TEST_DATA_DIR, fixture);
  json_error_t jerr;
  json_t *root = json_load_file(path, 0, &jerr);
  if (!root)
    fail_msg("%s: %s", path, jerr.text);
  agreement a;
  memset(&a, 0, sizeof a);
  size_t i;
  json_t *it, *links = json_object_get(root, "links");
  assert_int_equal(json_array_size(json_object_get(root, "nodes")), im->n_water_heads);
  assert_int_equal(json_array_size(links), im->n_water_flows);
  json_array_foreach(json_object_get(root, "nodes"), i, it) {
    const ng_import_node_value *v =
        value_of(im->water_heads, im->n_water_heads, json_string_value(json_object_get(it, "id")));
    assert_non_null(v);
    a.head_m = fmax(a.head_m, fabs(v->value - json_number_value(json_object_get(it, "head_m"))));
  }
  json_array_foreach(links, i, it) {
    double q = fabs(json_number_value(json_object_get(it, "flow_m3s")));
    a.mean_flow += q / (double)json_array_size(links);
    a.max_flow = fmax(a.max_flow, q);
  }
  json_array_foreach(links, i, it) {
    const char *id = json_string_value(json_object_get(it, "id"));
    const ng_import_node_value *v = value_of(im->water_flows, im->n_water_flows, id);
    assert_non_null(v);
    double want = json_number_value(json_object_get(it, "flow_m3s")), d = fabs(v->value - want);
    a.flow_abs = fmax(a.flow_abs, d);
    if (fabs(want) >= 0.01 * a.max_flow)
      a.flow_rel_big = fmax(a.flow_rel_big, d / fabs(want));
    if (strcmp(json_string_value(json_object_get(it, "status")), "CLOSED") == 0) {
      if (v->value != 0.0)
        fail_msg("%s: link %s is closed in EPANET but carries %g", fixture, id, v->value);
      a.closed_links++;
    }
  }
  json_decref(root);
  print_message("%s: heads within %.2g m, flows within %.2g m^3/s (%.2g of the mean flow), "
                "%.2g relative above 1%% of the largest; junction imbalance %.2g m^3/s\n",
                fixture, a.head_m, a.flow_abs, a.flow_abs / a.mean_flow, a.flow_rel_big,
                im->water_max_residual);
  assert_true(a.head_m <= 1e-4);
  assert_true(a.flow_abs <= 1e-3 * a.mean_flow);
  assert_true(a.flow_rel_big <= 1e-3);
  assert_true(im->water_max_residual <= 1e-8);
  return a;
}

static void test_net1_matches_epanet_hydraulics_at_time_0(void **state) {
  (void)state;
  ng_epanet_network en;
  ng_import im;
  load("Net1.inp", &en, &im);
  agreement a = compare_with_fixture(&im, "Net1.hydraulics.json");
  assert_int_equal(a.closed_links, 0);
  /* Net1 at time 0 has no status to decide: EPANET converges tightly */
  assert_true(a.head_m <= 1e-6);
  ng_import_free(&im);
  ng_epanet_free(&en);
}

/* Net3: pump 10 closed by [STATUS] (its controls act at 1 h and 15 h), pipe 330 closed, pump
 * 335 open by the level control on tank 1 (13.1 ft below 17.1); junctions 10 and 601 are dead
 * ends behind the closed links. */
static void test_net3_matches_epanet_hydraulics_at_time_0(void **state) {
  (void)state;
  ng_epanet_network en;
  ng_import im;
  load("Net3.inp", &en, &im);
  agreement a = compare_with_fixture(&im, "Net3.hydraulics.json");
  assert_int_equal(a.closed_links, 2);
  assert_true(warned(&im, 290, "acts at 3600 s, not at time 0: ignored"));
  assert_true(warned(&im, 291, "acts at 54000 s"));
  assert_true(warned(&im, 229, "pipe '330' is closed at time 0"));
  assert_true(warned(&im, 234, "pump '10' is closed at time 0"));
  assert_true(warned(&im, 8, "junction '10' has no demand"));
  assert_true(warned(&im, 15, "junction '601' has no demand"));
  /* the dead ends take their neighbours' heads */
  assert_true(value_of(im.water_heads, im.n_water_heads, "10")->value ==
              value_of(im.water_heads, im.n_water_heads, "101")->value);
  assert_true(value_of(im.water_heads, im.n_water_heads, "601")->value ==
              value_of(im.water_heads, im.n_water_heads, "61")->value);
  assert_null(component_of(&im, "JUNCTIONS", "10"));
  assert_null(component_of(&im, "PUMPS", "10"));
  ng_import_free(&im);
  ng_epanet_free(&en);
}

/* dw-si.inp: Darcy-Weisbach with minor losses (fitted at the operating flow), a laminar pipe
 * (P8, Re about 500), a check valve closed against its flow (P6) and one open (P7), a TCV, a
 * multi-point pump curve at speed 0.9 and a pipe into a full tank (P9, closed). hw-controls.inp:
 * Hazen-Williams with minor losses, a three-point pump at speed 1.1 set by a control at time 0,
 * pumps closed by a level control, by their speed pattern and for want of head, a pipe closed
 * at the start clock time, demand patterns. Both were written for these tests; EPANET's
 * solutions are their fixtures. */
static void test_small_networks_match_epanet_hydraulics_at_time_0(void **state) {
  (void)state;
  const char *nets[][2] = {{"dw-si.inp", "dw-si.hydraulics.json"},
                           {"hw-controls.inp", "hw-controls.hydraulics.json"}};
  const size_t closed[] = {2, 4};
  for (int k = 0; k < 2; k++) {
    ng_epanet_network en;
    ng_import im;
    load(nets[k][0], &en, &im);
    agreement a = compare_with_fixture(&im, nets[k][1]);
    assert_int_equal(a.closed_links, closed[k]);
    ng_import_free(&im);
    ng_epanet_free(&en);
  }
}

/* ---- hand computations from the files' numbers --------------------------------------------- */

/* Net1 pipe 10 (10530 ft, 18 in, C 100), pump 9 (one point: 1500 gpm at 250 ft), tank 2
 * (850 ft + 120 ft, 50.5 ft across), reservoir 9 (800 ft), junction 11 (150 gpm, pattern 1 at
 * 1.0). */
static void test_net1_coefficients_match_hand_computations(void **state) {
  (void)state;
  ng_epanet_network en;
  ng_import im;
  load("Net1.inp", &en, &im);
  const double ft = 0.3048, cfs = 0.028317, gpm = 448.831;
  /* Hazen-Williams in SI with EPANET's constant: h = K L C^-1.852 d^-4.871 Q^1.852 */
  double K = 4.727 * pow(ft, 4.871) / pow(cfs, 1.852);
  REL(K, 10.67, 1e-3); /* the manual's 10.667, as EPANET's US constant converts */
  double r = K * 10530 * ft * pow(100, -1.852) * pow(18 * ft / 12, -4.871);
  const char *pipe = component_of(&im, "PIPES", "10");
  const ng_net_pipe *p = &im.net.water_pipes[index_in(pipe, "/water/pipes")];
  REL(p->coefficient, pow(r, -1 / 1.852), 1e-12);
  assert_true(p->exponent == 1 / 1.852);
  assert_string_equal(p->from, "water-10");
  assert_string_equal(p->to, "water-11");
  assert_derived(&im, pipe, "coefficient", p->coefficient, "(m^3/s)/m^0.54");
  assert_derived(&im, pipe, "exponent", p->exponent, "1.852");
  /* the single-point curve as EPANET fits it: 1.33334 h1 at zero flow, zero head at 2 q1 */
  double h1 = 250 * ft, q1 = 1500 / gpm * cfs;
  double c = log(1.33334 / 0.33334) / log(2.0);
  const char *pump = component_of(&im, "PUMPS", "9");
  const ng_net_pump *u = &im.net.pumps[index_in(pump, "/water/pumps")];
  assert_string_equal(u->id, "water-9");
  assert_string_equal(u->from, "water-9");
  assert_string_equal(u->to, "water-10");
  REL(u->shutoff_head, 1.33334 * h1, 1e-12);
  REL(u->exponent, c, 1e-12);
  REL(u->coefficient, 0.33334 * h1 / pow(q1, c), 1e-12);
  /* the manual's 4/3 h0 - (h0/3)(q/q0)^2 to EPANET's rounding of 4/3 */
  REL(u->shutoff_head, 4.0 / 3.0 * h1, 1e-5);
  REL(u->exponent, 2.0, 2e-5);
  assert_false(u->has_bus);
  assert_derived(&im, pump, "shutoff_head", u->shutoff_head, "; m");
  /* the tank: head at elevation + initial level, capacity its cross-section */
  const char *tank = component_of(&im, "TANKS", "2");
  const ng_net_node *t = &im.net.water_nodes[index_in(tank, "/water/nodes")];
  assert_string_equal(t->id, "water-2");
  assert_int_equal(t->kind, NG_NODE_STORAGE);
  REL(t->head, (850 + 120) * ft, 1e-14);
  REL(t->capacity, 3.14159265358979323846 / 4 * pow(50.5 * ft, 2), 1e-14);
  assert_derived(&im, tank, "capacity", t->capacity, "m^2");
  const ng_net_node *res =
      &im.net.water_nodes[index_in(component_of(&im, "RESERVOIRS", "9"), "/water/nodes")];
  assert_int_equal(res->kind, NG_NODE_SOURCE);
  REL(res->head, 800 * ft, 1e-14);
  const char *j11 = component_of(&im, "JUNCTIONS", "11");
  const ng_net_node *j = &im.net.water_nodes[index_in(j11, "/water/nodes")];
  REL(j->demand, 150 / gpm * cfs, 1e-12);
  assert_true(j->has_head && j->kind == NG_NODE_JUNCTION);
  assert_derived(&im, j11, "demand", j->demand, "m^3/s");
  assert_derived(&im, j11, "head", j->head, "; m");
  /* every node and pipe has its source line */
  assert_int_equal(im.net.n_water_nodes, 11);
  assert_int_equal(im.net.n_water_pipes, 12);
  assert_int_equal(im.net.n_pumps, 1);
  assert_int_equal(im.n_sources, 11 + 12 + 1);
  for (size_t i = 0; i < im.n_sources; i++)
    assert_true(im.sources[i].line > 0);
  assert_int_equal(im.sources[index_in(pipe, "/water/pipes") + 11].line, 28);
  ng_import_free(&im);
  ng_epanet_free(&en);
}

/* A three-point curve (0, 150 ft), (500, 130), (1000, 90) at speed 1.1: a = 150 ft,
 * c = ln(60 / 20) / ln 2, b = 20 / 500^c, scaled s^2 a and b s^(2 - c). */
static void test_three_point_pump_follows_the_affinity_laws(void **state) {
  (void)state;
  ng_epanet_network en;
  ng_import im;
  load("hw-controls.inp", &en, &im);
  const double ft = 0.3048, q = 0.028317 / 448.831, s = 1.1;
  double c = log(3.0) / log(2.0), b = 20 * ft / pow(500 * q, c);
  const ng_net_pump *u = &im.net.pumps[index_in(component_of(&im, "PUMPS", "PX"), "/water/pumps")];
  REL(u->exponent, c, 1e-12);
  REL(u->shutoff_head, s * s * 150 * ft, 1e-12);
  REL(u->coefficient, b * pow(s, 2 - c), 1e-10);
  /* only PX runs: PY closed by the level control, PZ by its pattern, PW for want of head */
  assert_int_equal(im.net.n_pumps, 1);
  assert_true(warned(&im, 36, "cannot lift the head"));
  ng_import_free(&im);
  ng_epanet_free(&en);
}

/* ---- the translated network assembles at its operating point ------------------------------- */

static void assemble_at_operating_point(const char *inp, const char *fixture, size_t states,
                                        size_t tanks) {
  ng_epanet_network en;
  ng_import im;
  load(inp, &en, &im);
  ng_descriptor d;
  ng_network_diag diag;
  ng_error err;
  ng_error_init(&err);
  if (ng_network_assemble(&im.net, &d, &diag, &err) != NG_OK)
    fail_msg("%s: %s at %s", inp, err.message, err.pointer);
  size_t attackable = 0;
  for (size_t i = 0; i < d.n; i++)
    attackable += d.states[i].attackable;
  assert_int_equal(d.n, states);
  assert_int_equal(attackable, tanks);
  assert_int_equal(diag.solved_heads, 0);
  assert_true(diag.max_junction_imbalance <= 1e-8);
  /* a tank's drift R h' is its net inflow, EPANET's tank "demand" */
  char path[512];
  snprintf(path, sizeof path, "%s/water/%s", NG_TEST_DATA_DIR, fixture);
  json_error_t jerr;
  json_t *root = json_load_file(path, 0, &jerr);
  assert_non_null(root);
  size_t i, seen = 0;
  json_t *it;
  json_array_foreach(json_object_get(root, "nodes"), i, it) {
    if (strcmp(json_string_value(json_object_get(it, "type")), "tank") != 0)
      continue;
    char id[NG_NAME_MAX];
    snprintf(id, sizeof id, "water-%s", json_string_value(json_object_get(it, "id")));
    for (size_t k = 0; k < diag.n_imbalances; k++)
      if (strcmp(diag.imbalances[k].node, id) == 0) {
        double want = json_number_value(json_object_get(it, "demand_m3s"));
        assert_true(fabs(diag.imbalances[k].residual - want) <= 1e-4 * fmax(fabs(want), 1e-2));
        seen++;
      }
  }
  assert_int_equal(seen, tanks);
  print_message("%s: %zu states (%zu tanks), junction imbalance %.2g m^3/s\n", inp, d.n, tanks,
                diag.max_junction_imbalance);
  json_decref(root);
  ng_network_diag_free(&diag);
  ng_descriptor_free(&d);
  ng_import_free(&im);
  ng_epanet_free(&en);
}

/* Net1: 9 junctions and tank 2 (the reservoir has no state); Net3: 92 junctions less the dead
 * ends 10 and 601, and tanks 1, 2, 3. */
static void test_net1_and_net3_assemble_with_balanced_junctions(void **state) {
  (void)state;
  assemble_at_operating_point("Net1.inp", "Net1.hydraulics.json", 10, 1);
  assemble_at_operating_point("Net3.inp", "Net3.hydraulics.json", 93, 3);
}

/* ---- rules on small texts ------------------------------------------------------------------ */

#define TWO_NODES "[JUNCTIONS]\nJ 0 1\n[RESERVOIRS]\nR 50\n"

static void test_pumps_rated_by_power_are_refused_with_their_line(void **state) {
  (void)state;
  ng_import im;
  ng_error err;
  assert_int_equal(import_text(TWO_NODES "[PUMPS]\nPU R J POWER 10\n", NULL, &im, &err),
                   NG_EUNSUPPORTED);
  assert_int_equal(err.line, 6);
  assert_string_equal(err.pointer, "/water");
  assert_non_null(strstr(err.message, "pump 'PU' is rated by POWER"));
}

static void test_controlled_valves_are_refused_and_fixed_ones_translated(void **state) {
  (void)state;
  ng_import im;
  ng_error err;
  const char *pbv = TWO_NODES "[VALVES]\nV R J 100 PBV 30 0\n";
  assert_int_equal(import_text(pbv, NULL, &im, &err), NG_EUNSUPPORTED);
  assert_int_equal(err.line, 6);
  assert_string_equal(err.pointer, "/water");
  assert_non_null(strstr(err.message, "PBV 'V' is active"));
  const char *gpv = TWO_NODES "[VALVES]\nV R J 100 GPV C 0\n[CURVES]\nC 0 0\nC 10 5\n";
  assert_int_equal(import_text(gpv, NULL, &im, &err), NG_EUNSUPPORTED);
  assert_non_null(strstr(err.message, "GPV 'V' is not closed"));
  /* a PBV fixed open by [STATUS] is a pipe of its minor loss K: h = 0.02517 K Q^2 / d^4 in ft
   * and cfs, d = 12 in = 1 ft; J draws 1 cfs */
  const char *open =
      "[OPTIONS]\nUNITS CFS\n" TWO_NODES "[VALVES]\nV R J 12 PBV 30 2.5\n[STATUS]\nV OPEN\n";
  assert_int_equal(import_text(open, NULL, &im, &err), NG_OK);
  assert_int_equal(im.net.n_water_pipes, 1);
  double km = 0.02517 * 2.5 / 1.0 * 0.3048 / (0.028317 * 0.028317); /* d = 1 ft; m per (m^3/s)^2 */
  REL(im.net.water_pipes[0].coefficient, 1 / sqrt(km), 1e-12);
  assert_true(im.net.water_pipes[0].exponent == 0.5);
  assert_string_equal(im.sources[2].table, "VALVES");
  /* the solve: 1 cfs through it, a head loss of km (0.028317)^2 */
  double h = value_of(im.water_heads, im.n_water_heads, "J")->value;
  REL(50 * 0.3048 - h, km * 0.028317 * 0.028317, 1e-9);
  REL(value_of(im.water_flows, im.n_water_flows, "V")->value, 0.028317, 1e-9);
  ng_import_free(&im);
  /* closed, it is left out: J's demand then has no supply */
  const char *closed = TWO_NODES "[VALVES]\nV R J 100 PBV 30 0\n[STATUS]\nV CLOSED\n";
  assert_int_equal(import_text(closed, NULL, &im, &err), NG_EINVAL);
  assert_int_equal(err.line, 2);
  assert_non_null(strstr(err.message, "junction 'J' has a demand"));
}

static void test_bad_pump_curves_and_controls_fail_at_their_line(void **state) {
  (void)state;
  ng_import im;
  ng_error err;
  /* heads that rise with flow: EPANET's error 227 */
  const char *rising = TWO_NODES "[PUMPS]\nPU R J HEAD C\n[CURVES]\nC 0 10\nC 5 12\n";
  assert_int_equal(import_text(rising, NULL, &im, &err), NG_EINVAL);
  assert_int_equal(err.line, 8);
  assert_non_null(strstr(err.message, "error 227"));
  const char *control = TWO_NODES "[PIPES]\nP R J 100 12 100\n[CONTROLS]\nLINK P SHUT AT TIME 0\n";
  assert_int_equal(import_text(control, NULL, &im, &err), NG_EINVAL);
  assert_int_equal(err.line, 8);
  assert_string_equal(err.pointer, "/water");
}

/* A control at time 0 closes one of two parallel pipes; the other one carries the demand. */
static void test_control_at_time_0_closes_a_pipe(void **state) {
  (void)state;
  ng_import im;
  ng_error err;
  const char *text =
      "[OPTIONS]\nUNITS CFS\n" TWO_NODES "[PIPES]\nA R J 1000 12 100\nB R J 1000 12 100\n"
      "[CONTROLS]\nLINK B CLOSED AT TIME 0:00\n";
  assert_int_equal(import_text(text, NULL, &im, &err), NG_OK);
  assert_int_equal(im.net.n_water_pipes, 1);
  assert_true(value_of(im.water_flows, im.n_water_flows, "B")->value == 0);
  REL(value_of(im.water_flows, im.n_water_flows, "A")->value, 0.028317, 1e-9);
  assert_true(warned(&im, 9, "pipe 'B' is closed at time 0"));
  ng_import_free(&im);
}

static void test_water_subsystems_by_parts_or_one(void **state) {
  (void)state;
  ng_epanet_network en;
  read_net("Net3.inp", &en);
  ng_import_params p;
  ng_import_params_init(&p);
  ng_import im;
  ng_import_init(&im);
  ng_error err;
  ng_error_init(&err);
  p.water.by = NG_SUBSYSTEMS_PARTS;
  p.water.parts = 3;
  assert_int_equal(ng_import_water(&im, &en, &p, &err), NG_OK);
  size_t count[3] = {0, 0, 0};
  for (size_t i = 0; i < im.net.n_water_nodes; i++) {
    int k = 0;
    assert_int_equal(sscanf(im.net.water_nodes[i].subsystem, "water-part-%d", &k), 1);
    assert_true(k >= 1 && k <= 3);
    count[k - 1]++;
  }
  assert_true(count[0] > 0 && count[1] > 0 && count[2] > 0);
  ng_import_free(&im);
  ng_import_init(&im);
  ng_error_init(&err);
  p.water.by = NG_SUBSYSTEMS_AREA;
  assert_int_equal(ng_import_water(&im, &en, &p, &err), NG_EINVAL);
  assert_non_null(strstr(err.message, "area or zone"));
  ng_import_free(&im);
  ng_epanet_free(&en);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_net1_matches_epanet_hydraulics_at_time_0),
      cmocka_unit_test(test_net3_matches_epanet_hydraulics_at_time_0),
      cmocka_unit_test(test_small_networks_match_epanet_hydraulics_at_time_0),
      cmocka_unit_test(test_net1_coefficients_match_hand_computations),
      cmocka_unit_test(test_three_point_pump_follows_the_affinity_laws),
      cmocka_unit_test(test_net1_and_net3_assemble_with_balanced_junctions),
      cmocka_unit_test(test_pumps_rated_by_power_are_refused_with_their_line),
      cmocka_unit_test(test_controlled_valves_are_refused_and_fixed_ones_translated),
      cmocka_unit_test(test_bad_pump_curves_and_controls_fail_at_their_line),
      cmocka_unit_test(test_control_at_time_0_closes_a_pipe),
      cmocka_unit_test(test_water_subsystems_by_parts_or_one),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
