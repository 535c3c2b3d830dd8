/* test_epanet.c: the EPANET 2.2 reader on Net1/Net3 (values read off the files by hand, and the
 * EPANET toolkit's own state at time 0), unit conversions of every flow unit, [STATUS],
 * patterns at time 0 and hostile inputs. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>

#include <cmocka.h>

#include <jansson.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "io/epanet.h"

#ifndef NG_WATER_DATA
#error "NG_WATER_DATA (tests/data/networks/water) must be defined"
#endif

#define REL 1e-12

static void assert_close_at(double got, double want, double rel, const char *what, int line) {
  double tol = rel * fabs(want);
  if (!(fabs(got - want) <= tol)) {
    print_error("%s: got %.17g, want %.17g (rel %g)\n", what, got, want, rel);
    _fail(__FILE__, line);
  }
}
#define assert_close(got, want) assert_close_at((got), (want), REL, #got, __LINE__)

static char *slurp(const char *path, size_t *len) {
  FILE *f = fopen(path, "rb");
  assert_non_null(f);
  assert_int_equal(fseek(f, 0, SEEK_END), 0);
  long n = ftell(f);
  assert_true(n > 0);
  rewind(f);
  char *buf = malloc((size_t)n);
  assert_non_null(buf);
  assert_int_equal(fread(buf, 1, (size_t)n, f), (size_t)n);
  fclose(f);
  *len = (size_t)n;
  return buf;
}

static void read_file(const char *name, ng_epanet_network *net) {
  char path[512];
  snprintf(path, sizeof path, "%s/%s", NG_WATER_DATA, name);
  size_t len;
  char *text = slurp(path, &len);
  ng_error err;
  ng_error_init(&err);
  int rc = ng_epanet_read(net, text, len, NULL, &err);
  free(text);
  if (rc != NG_OK)
    print_error("%s: line %ld: %s\n", name, err.line, err.message);
  assert_int_equal(rc, NG_OK);
}

/* Reads inline text; returns the code, with err and warnings filled. */
static int read_text(const char *text, ng_epanet_network *net, ng_io_warnings *w, ng_error *err) {
  ng_error_init(err);
  return ng_epanet_read(net, text, strlen(text), w, err);
}

static void read_ok(const char *text, ng_epanet_network *net) {
  ng_error err;
  int rc = read_text(text, net, NULL, &err);
  if (rc != NG_OK)
    print_error("line %ld: %s\n", err.line, err.message);
  assert_int_equal(rc, NG_OK);
}

/* Reads text that must fail with NG_EINVAL at line; returns nothing, checks the message holds
 * needle. */
static void read_fails_at(const char *text, long line, const char *needle) {
  ng_epanet_network net;
  ng_error err;
  int rc = read_text(text, &net, NULL, &err);
  if (rc != NG_EINVAL || err.line != line || !strstr(err.message, needle))
    print_error("rc %d, line %ld: %s (want line %ld with '%s')\n", rc, err.line, err.message, line,
                needle);
  assert_int_equal(rc, NG_EINVAL);
  assert_int_equal(err.line, line);
  assert_non_null(strstr(err.message, needle));
  assert_string_equal(err.pointer, "");
  assert_int_equal(net.n_junctions, 0); /* freed on failure */
  ng_epanet_free(&net);
}

static size_t junction(const ng_epanet_network *net, const char *id) {
  ng_epanet_node_ref ref;
  assert_true(ng_epanet_find_node(net, id, &ref));
  assert_int_equal(ref.kind, NG_EPANET_JUNCTION);
  return ref.index;
}

static size_t link_of(const ng_epanet_network *net, const char *id, ng_epanet_link_kind kind) {
  ng_epanet_link_kind k;
  size_t i;
  assert_true(ng_epanet_find_link(net, id, &k, &i));
  assert_int_equal(k, kind);
  return i;
}

/* ---------------------------------------------------------------------------------------------
 * Net1 and Net3 */

static void test_epanet_reads_net1_counts_and_values(void **state) {
  (void)state;
  ng_epanet_network net;
  read_file("Net1.inp", &net);
  assert_int_equal(net.n_junctions, 9); /* lines 8-16 */
  assert_int_equal(net.n_reservoirs, 1);
  assert_int_equal(net.n_tanks, 1);
  assert_int_equal(net.n_pipes, 12); /* lines 28-39 */
  assert_int_equal(net.n_pumps, 1);
  assert_int_equal(net.n_valves, 0);
  assert_int_equal(net.n_patterns, 1);
  assert_int_equal(net.n_curves, 1);
  assert_int_equal(net.n_coordinates, 11);
  assert_int_equal(net.n_controls, 2);
  assert_int_equal(net.n_title, 3);
  assert_string_equal(net.title[0], "EPANET Example Network 1"); /* line 2 */

  /* [OPTIONS] lines 132-143 */
  assert_int_equal(net.flow_units, NG_EPANET_GPM);
  assert_false(net.si);
  assert_int_equal(net.headloss, NG_EPANET_HW);
  assert_int_equal(net.pressure_units, NG_EPANET_PSI);
  assert_int_equal(net.trials, 40);
  assert_close(net.accuracy, 0.001);
  assert_close(net.specific_gravity, 1.0);
  assert_close(net.demand_multiplier, 1.0);
  assert_string_equal(net.default_pattern_id, "1");
  assert_int_equal(net.default_pattern, 0);
  /* viscosity 1.0 (line 135) is a multiple of 1.1e-5 ft^2/s: x 0.3048^2 = 1.02193344e-6 m^2/s */
  assert_close(net.viscosity_m2s, 1.02193344e-6);

  /* [TIMES]: duration 24:00, pattern timestep 2:00, pattern start 0:00, start 12 am */
  assert_int_equal(net.duration_s, 86400);
  assert_int_equal(net.pattern_step_s, 7200);
  assert_int_equal(net.pattern_start_s, 0);
  assert_int_equal(net.start_clock_s, 0);

  /* line 9: junction 11, elevation 710 ft, demand 150 gpm, no pattern */
  const ng_epanet_junction *j11 = &net.junctions[junction(&net, "11")];
  assert_close(j11->elevation_m, 216.408); /* 710 x 0.3048 */
  assert_int_equal(j11->n_demands, 1);
  const ng_epanet_demand *d11 = &net.demands[j11->first_demand];
  assert_close(d11->base_m3s, 0.009463584288963997); /* 150 / 448.831 x 0.028317 */
  assert_int_equal(d11->pattern, -1);
  assert_int_equal(d11->line, 9);

  /* line 20: reservoir 9, head 800 ft; line 24: tank 2 850 120 100 150 50.5 0 */
  assert_close(net.reservoirs[0].head_m, 243.84);
  assert_int_equal(net.reservoirs[0].pattern, -1);
  const ng_epanet_tank *t2 = &net.tanks[0];
  assert_string_equal(t2->id, "2");
  assert_close(t2->elevation_m, 259.08);
  assert_close(t2->init_level_m, 36.576);
  assert_close(t2->min_level_m, 30.48);
  assert_close(t2->max_level_m, 45.72);
  assert_close(t2->diameter_m, 15.3924); /* 50.5 ft */
  assert_true(t2->min_volume_m3 == 0.0);
  assert_int_equal(t2->volume_curve, -1);

  /* line 28: pipe 10 from 10 to 11, 10530 ft, 18 in, C 100, minor loss 0, open */
  const ng_epanet_pipe *p10 = &net.pipes[link_of(&net, "10", NG_EPANET_PIPE)];
  assert_int_equal(p10->node1.kind, NG_EPANET_JUNCTION);
  assert_string_equal(net.junctions[p10->node1.index].id, "10");
  assert_string_equal(net.junctions[p10->node2.index].id, "11");
  assert_close(p10->length_m, 3209.544); /* 10530 x 0.3048 */
  assert_close(p10->diameter_m, 0.4572); /* 18 / 12 x 0.3048 */
  assert_close(p10->length, 10530.0);
  assert_close(p10->diameter, 18.0);
  assert_close(p10->roughness, 100.0);
  assert_true(p10->minor_loss == 0.0);
  assert_int_equal(p10->status, NG_EPANET_OPEN);
  assert_int_equal(p10->line, 28);
  /* line 34: pipe 110 starts at the tank */
  const ng_epanet_pipe *p110 = &net.pipes[link_of(&net, "110", NG_EPANET_PIPE)];
  assert_int_equal(p110->node1.kind, NG_EPANET_TANK);

  /* line 43: pump 9 from reservoir 9 to junction 10, HEAD 1; line 65: curve 1 is 1500 gpm, 250
   * ft */
  const ng_epanet_pump *pu = &net.pumps[0];
  assert_int_equal(pu->node1.kind, NG_EPANET_RESERVOIR);
  assert_int_equal(pu->node2.kind, NG_EPANET_JUNCTION);
  assert_int_equal(pu->head_curve, 0);
  assert_true(pu->power_w == 0.0);
  assert_close(pu->speed, 1.0);
  assert_int_equal(pu->pattern, -1);
  assert_int_equal(pu->status, NG_EPANET_OPEN);
  const ng_epanet_curve *c1 = &net.curves[0];
  assert_string_equal(c1->id, "1");
  assert_int_equal(c1->n, 1);
  assert_int_equal(c1->use, NG_EPANET_CURVE_PUMP);
  assert_close(c1->x[0], 1500.0);
  assert_close(c1->x_si[0], 0.09463584288963997); /* 1500 / 448.831 x 0.028317 */
  assert_close(c1->y_si[0], 76.2);                /* 250 x 0.3048 */

  /* lines 59-60: pattern 1, twelve multipliers over two lines */
  const ng_epanet_pattern *pat = &net.patterns[0];
  assert_int_equal(pat->n, 12);
  assert_close(pat->multipliers[3], 1.6);
  assert_close(pat->multipliers[6], 1.0); /* first of line 60 */
  assert_close(pat->multipliers[11], 0.8);

  /* lines 68-69 */
  assert_int_equal(net.controls[0].line, 68);
  assert_string_equal(net.controls[0].text, "LINK 9 OPEN IF NODE 2 BELOW 110");
  assert_string_equal(net.controls[1].text, "LINK 9 CLOSED IF NODE 2 ABOVE 140");

  /* [COORDINATES]: junction 10 at 20.00 70.00 */
  assert_true(net.junctions[0].has_xy);
  assert_close(net.junctions[0].x, 20.0);
  assert_close(net.junctions[0].y, 70.0);
  ng_epanet_free(&net);
}

static void test_epanet_reads_net3_counts_status_and_patterns(void **state) {
  (void)state;
  ng_epanet_network net;
  read_file("Net3.inp", &net);
  assert_int_equal(net.n_junctions, 92);
  assert_int_equal(net.n_reservoirs, 2); /* lines 103-104: River, Lake */
  assert_int_equal(net.n_tanks, 3);      /* lines 108-110 */
  assert_int_equal(net.n_pipes, 117);
  assert_int_equal(net.n_pumps, 2); /* lines 234-235 */
  assert_int_equal(net.n_valves, 0);
  assert_int_equal(net.n_patterns, 5);
  assert_int_equal(net.n_curves, 2);
  assert_int_equal(net.n_coordinates, 97);
  assert_int_equal(net.n_controls, 6);
  assert_int_equal(net.pattern_step_s, 3600); /* line 337: 1:00 */

  /* line 247: [STATUS] 10 Closed closes the Lake pump (speed 0, as EPANET's changestatus) */
  const ng_epanet_pump *p10 = &net.pumps[link_of(&net, "10", NG_EPANET_PUMP)];
  assert_int_equal(p10->status, NG_EPANET_CLOSED);
  assert_true(p10->speed == 0.0);
  assert_int_equal(p10->node1.kind, NG_EPANET_RESERVOIR);
  assert_string_equal(net.reservoirs[p10->node1.index].id, "Lake");
  /* line 235: pump 335 HEAD 2; lines 284-286: curve 2 (0, 200) (8000, 138) (14000, 86) */
  const ng_epanet_pump *p335 = &net.pumps[link_of(&net, "335", NG_EPANET_PUMP)];
  assert_int_equal(p335->status, NG_EPANET_OPEN);
  const ng_epanet_curve *c2 = &net.curves[p335->head_curve];
  assert_string_equal(c2->id, "2");
  assert_int_equal(c2->n, 3);
  assert_close(c2->x_si[2], 0.883267866969973); /* 14000 gpm */
  assert_close(c2->y_si[1], 42.0624);           /* 138 ft */
  /* line 229: pipe 330 60 601 1 30 140 0 Closed */
  const ng_epanet_pipe *p330 = &net.pipes[link_of(&net, "330", NG_EPANET_PIPE)];
  assert_int_equal(p330->status, NG_EPANET_CLOSED);
  assert_close(p330->diameter_m, 0.762); /* 30 in */

  /* line 9: junction 15, 32 ft, demand 1 with pattern 3 (lines 262-265, first 620) */
  const ng_epanet_junction *j15 = &net.junctions[junction(&net, "15")];
  assert_close(j15->elevation_m, 9.7536);
  const ng_epanet_demand *d15 = &net.demands[j15->first_demand];
  assert_string_equal(net.patterns[d15->pattern].id, "3");
  assert_int_equal(net.patterns[d15->pattern].n, 24);
  assert_close(net.patterns[d15->pattern].multipliers[0], 620.0);
  assert_close(net.patterns[d15->pattern].multipliers[7], 0.0); /* line 263, second value */

  /* line 108: tank 1 131.9 13.1 .1 32.1 85 */
  const ng_epanet_tank *t1 = &net.tanks[0];
  assert_close(t1->elevation_m, 40.20312);
  assert_close(t1->min_level_m, 0.03048);
  assert_close(t1->diameter_m, 25.908);
  assert_string_equal(net.controls[2].text, "Link 335 OPEN IF Node 1 BELOW 17.1");
  assert_int_equal(net.controls[2].line, 295);
  ng_epanet_free(&net);
}

/* The reader's state at time 0 against EPANET's own (the committed fixture of the toolkit). */
static void check_against_toolkit(const char *inp, const char *fixture) {
  ng_epanet_network net;
  read_file(inp, &net);
  char path[512];
  snprintf(path, sizeof path, "%s/%s", NG_WATER_DATA, fixture);
  json_error_t jerr;
  json_t *root = json_load_file(path, 0, &jerr);
  assert_non_null(root);
  assert_string_equal(json_string_value(json_object_get(root, "flow_units")),
                      ng_epanet_flow_units_name(net.flow_units));
  double *demand = calloc(net.n_junctions + 1, sizeof *demand);
  double *head = calloc(net.n_reservoirs + 1, sizeof *head);
  assert_non_null(demand);
  assert_non_null(head);
  assert_int_equal(ng_epanet_state_at_zero(&net, demand, head, NULL), NG_OK);
  json_t *nodes = json_object_get(root, "nodes");
  assert_int_equal(json_array_size(nodes), net.n_junctions + net.n_reservoirs + net.n_tanks);
  size_t seen_j = 0, seen_r = 0, seen_t = 0, i;
  json_t *node;
  json_array_foreach(nodes, i, node) {
    const char *id = json_string_value(json_object_get(node, "id"));
    const char *type = json_string_value(json_object_get(node, "type"));
    double elevation = json_number_value(json_object_get(node, "elevation_m"));
    ng_epanet_node_ref ref;
    assert_true(ng_epanet_find_node(&net, id, &ref));
    if (strcmp(type, "junction") == 0) {
      assert_int_equal(ref.kind, NG_EPANET_JUNCTION);
      assert_close(net.junctions[ref.index].elevation_m, elevation);
      double want = json_number_value(json_object_get(node, "demand_m3s"));
      if (want == 0.0)
        assert_true(demand[ref.index] == 0.0);
      else
        assert_close(demand[ref.index], want);
      seen_j++;
    } else if (strcmp(type, "reservoir") == 0) {
      assert_int_equal(ref.kind, NG_EPANET_RESERVOIR);
      assert_close(head[ref.index], json_number_value(json_object_get(node, "head_m")));
      seen_r++;
    } else {
      assert_string_equal(type, "tank");
      assert_int_equal(ref.kind, NG_EPANET_TANK);
      assert_close(net.tanks[ref.index].elevation_m, elevation);
      seen_t++;
    }
  }
  assert_int_equal(seen_j, net.n_junctions);
  assert_int_equal(seen_r, net.n_reservoirs);
  assert_int_equal(seen_t, net.n_tanks);
  json_t *links = json_object_get(root, "links");
  assert_int_equal(json_array_size(links), net.n_pipes + net.n_pumps + net.n_valves);
  json_decref(root);
  free(demand);
  free(head);
  ng_epanet_free(&net);
}

static void test_epanet_state_at_zero_matches_the_toolkit_on_net1(void **state) {
  (void)state;
  check_against_toolkit("Net1.inp", "Net1.hydraulics.json");
}

static void test_epanet_state_at_zero_matches_the_toolkit_on_net3(void **state) {
  (void)state;
  check_against_toolkit("Net3.inp", "Net3.hydraulics.json");
  /* and by hand: Net3 junction 15 is 1 gpm x 620 (pattern 3 at period 0) = 620 gpm */
  ng_epanet_network net;
  read_file("Net3.inp", &net);
  double *demand = calloc(net.n_junctions, sizeof *demand);
  assert_non_null(demand);
  assert_int_equal(ng_epanet_state_at_zero(&net, demand, NULL, NULL), NG_OK);
  assert_close(demand[junction(&net, "15")], 0.03911614839438452); /* 620 / 448.831 x 0.028317 */
  free(demand);
  ng_epanet_free(&net);
}

/* ---------------------------------------------------------------------------------------------
 * Units and formulas on small inline files */

/* A two-junction network in the given flow units and head loss formula: J1 at elevation 100
 * with demand 10, pipes of 1000 length units and diameter 12 (in or mm), roughness 0.5. */
static void small_network(char *buf, size_t n, const char *units, const char *headloss) {
  snprintf(buf, n,
           "[JUNCTIONS]\n"
           "J1 100 10\n"
           "J2 100 0\n"
           "[RESERVOIRS]\n"
           "R1 150\n"
           "[PIPES]\n"
           "P1 R1 J1 1000 12 0.5\n"
           "P2 J1 J2 1000 12 0.5 2.5 CV\n"
           "[OPTIONS]\n"
           "UNITS %s\n"
           "HEADLOSS %s\n"
           "[END]\n",
           units, headloss);
}

static void test_epanet_converts_every_flow_unit_to_si(void **state) {
  (void)state;
  /* 10 flow units in m^3/s: 10 / (units per cfs) x 0.028317, computed by hand */
  static const struct {
    const char *name;
    ng_epanet_flow_units u;
    double ten_m3s;
    bool si;
  } cases[] = {
      {"CFS", NG_EPANET_CFS, 0.28317, false},
      {"GPM", NG_EPANET_GPM, 0.0006309056192642665, false},
      {"MGD", NG_EPANET_MGD, 0.43812662458225027, false},
      {"IMGD", NG_EPANET_IMGD, 0.5261426978818283, false},
      {"AFD", NG_EPANET_AFD, 0.14274839945556284, false},
      {"LPS", NG_EPANET_LPS, 0.01, true},
      {"LPM", NG_EPANET_LPM, 0.00016666862860506177, true},
      {"MLD", NG_EPANET_MLD, 0.11574021090492928, true},
      {"CMH", NG_EPANET_CMH, 0.0027778104767510296, true},
      {"CMD", NG_EPANET_CMD, 0.00011574021090492928, true},
  };
  for (size_t k = 0; k < sizeof cases / sizeof *cases; k++) {
    char text[512];
    small_network(text, sizeof text, cases[k].name, "H-W");
    ng_epanet_network net;
    read_ok(text, &net);
    assert_int_equal(net.flow_units, cases[k].u);
    assert_int_equal(net.si, cases[k].si);
    assert_string_equal(ng_epanet_flow_units_name(net.flow_units), cases[k].name);
    assert_close(net.demands[0].base_m3s, cases[k].ten_m3s);
    assert_close(ng_epanet_flow_per_m3s(net.flow_units) * cases[k].ten_m3s, 10.0);
    if (cases[k].si) { /* m, mm */
      assert_close(net.junctions[0].elevation_m, 100.0);
      assert_close(net.reservoirs[0].head_m, 150.0);
      assert_close(net.pipes[0].length_m, 1000.0);
      assert_close(net.pipes[0].diameter_m, 0.012);
      assert_int_equal(net.pressure_units, NG_EPANET_METERS);
    } else { /* ft, in */
      assert_close(net.junctions[0].elevation_m, 30.48);
      assert_close(net.reservoirs[0].head_m, 45.72);
      assert_close(net.pipes[0].length_m, 304.8);
      assert_close(net.pipes[0].diameter_m, 0.3048);
      assert_int_equal(net.pressure_units, NG_EPANET_PSI);
    }
    ng_epanet_free(&net);
  }
}

static void test_epanet_keeps_each_head_loss_formula_and_roughness(void **state) {
  (void)state;
  static const struct {
    const char *name;
    ng_epanet_headloss h;
  } cases[] = {{"H-W", NG_EPANET_HW}, {"D-W", NG_EPANET_DW}, {"C-M", NG_EPANET_CM}};
  for (size_t k = 0; k < 3; k++) {
    char text[512];
    small_network(text, sizeof text, "LPS", cases[k].name);
    ng_epanet_network net;
    read_ok(text, &net);
    assert_int_equal(net.headloss, cases[k].h);
    assert_close(net.pipes[0].roughness, 0.5); /* as written, whatever the formula */
    assert_int_equal(net.pipes[0].status, NG_EPANET_OPEN);
    /* P2: minor loss 2.5 and a check valve */
    assert_close(net.pipes[1].minor_loss, 2.5);
    assert_int_equal(net.pipes[1].status, NG_EPANET_CV);
    ng_epanet_free(&net);
  }
}

static const char *valves_net = "[TITLE]\n"
                                "valves, a power pump and a tank on a volume curve\n"
                                "[JUNCTIONS]\n"
                                ";id elev demand\n"
                                " J1 0 0\n"
                                " J2 0 0\n"
                                " J3 0 0\n"
                                " J4 0 0\n"
                                " J5 0 0\n"
                                "[RESERVOIRS]\n"
                                " R 100\n"
                                "[TANKS]\n"
                                " T 10 2 1 4 10 0 VOL\n"
                                "[PIPES]\n"
                                " P1 R J1 100 12 100\n"
                                " P2 J2 J3 100 12 100\n"
                                " P3 J4 T 100 12 100\n"
                                "[VALVES]\n"
                                " V1 J1 J2 8 PRV 50 0.2\n"
                                " V2 J3 J4 6 FCV 300\n"
                                " V3 J4 J5 6 GPV LOSS\n"
                                " V4 J5 J1 6 TCV 3.5\n"
                                "[PUMPS]\n"
                                " PU J1 J5 POWER 10 SPEED 1.2\n"
                                "[CURVES]\n"
                                " VOL 0 0\n"
                                " VOL 5 100\n"
                                " LOSS 0 0\n"
                                " LOSS 100 10\n"
                                "[OPTIONS]\n"
                                " Specific Gravity 0.9\n";

static void test_epanet_converts_valve_settings_pump_power_and_curves(void **state) {
  (void)state;
  ng_epanet_network net;
  read_ok(valves_net, &net); /* GPM by default */
  const ng_epanet_valve *v1 = &net.valves[0], *v2 = &net.valves[1], *v3 = &net.valves[2],
                        *v4 = &net.valves[3];
  assert_int_equal(v1->type, NG_EPANET_PRV);
  assert_close(v1->diameter_m, 0.2032); /* 8 in */
  assert_close(v1->setting, 50.0);
  /* 50 psi / (0.4333 psi/ft x specific gravity 0.9) x 0.3048 m/ft: the setting [OPTIONS] gives
   * after [VALVES] still applies */
  assert_close(v1->setting_si, 39.079929225325024);
  assert_close(v1->minor_loss, 0.2);
  assert_int_equal(v1->status, NG_EPANET_ACTIVE);
  assert_int_equal(v2->type, NG_EPANET_FCV);
  assert_close(v2->setting_si, 300.0 / 448.831 * 0.028317);
  assert_int_equal(v3->type, NG_EPANET_GPV);
  assert_int_equal(v3->status, NG_EPANET_OPEN);
  assert_string_equal(net.curves[v3->curve].id, "LOSS");
  assert_int_equal(net.curves[v3->curve].use, NG_EPANET_CURVE_HEADLOSS);
  assert_close(net.curves[v3->curve].x_si[1], 100.0 / 448.831 * 0.028317);
  assert_close(net.curves[v3->curve].y_si[1], 3.048);
  assert_int_equal(v4->type, NG_EPANET_TCV);
  assert_close(v4->setting_si, 3.5);
  /* 10 hp x 0.7457 kW/hp */
  assert_close(net.pumps[0].power_w, 7457.0);
  assert_int_equal(net.pumps[0].head_curve, -1);
  assert_close(net.pumps[0].speed, 1.2);
  /* the tank's volume curve: level 5 ft -> 1.524 m, 100 ft^3 -> 100 x 0.3048^3 m^3 */
  const ng_epanet_tank *t = &net.tanks[0];
  assert_int_equal(net.curves[t->volume_curve].use, NG_EPANET_CURVE_VOLUME);
  assert_close(net.curves[t->volume_curve].x_si[1], 1.524);
  assert_close(net.curves[t->volume_curve].y_si[1], 2.8316846592);
  assert_string_equal(net.title[0], "valves, a power pump and a tank on a volume curve");
  ng_epanet_free(&net);
}

static void test_epanet_converts_si_pressure_settings_in_meters_and_kpa(void **state) {
  (void)state;
  const char *base = "[JUNCTIONS]\nJ1 0\nJ2 0\n[RESERVOIRS]\nR 50\n[PIPES]\nP R J1 10 100 1\n"
                     "[VALVES]\nV J1 J2 150 PSV 300\n[PUMPS]\nU J2 R POWER 10\n[OPTIONS]\n"
                     "UNITS CMH\n";
  char text[512];
  ng_epanet_network net;
  snprintf(text, sizeof text, "%sPRESSURE METERS\n", base);
  read_ok(text, &net);
  assert_close(net.valves[0].setting_si, 300.0); /* m stay m */
  assert_close(net.valves[0].diameter_m, 0.15);  /* 150 mm */
  assert_close(net.pumps[0].power_w, 10000.0);   /* 10 kW */
  ng_epanet_free(&net);
  snprintf(text, sizeof text, "%sPRESSURE KPA\n", base);
  read_ok(text, &net);
  assert_int_equal(net.pressure_units, NG_EPANET_KPA);
  /* 300 kPa / (6.895 kPa/psi x 0.4333 psi/ft) x 0.3048 m/ft */
  assert_close(net.valves[0].setting_si, 30.606471039413364);
  ng_epanet_free(&net);
}

/* ---------------------------------------------------------------------------------------------
 * [STATUS], demands and patterns at time 0 */

static const char *status_net = "[JUNCTIONS]\n"
                                "J1 0\nJ2 0\nJ3 0\nJ4 0\n"
                                "[RESERVOIRS]\nR 100\n"
                                "[PIPES]\n"
                                "P1 R J1 100 12 100 0 CLOSED\n"
                                "P2 J1 J2 100 12 100\n"
                                "[PUMPS]\n"
                                "U1 J2 J3 HEAD C SPEED 0.9\n"
                                "U2 J3 J4 HEAD C\n"
                                "[VALVES]\n"
                                "V1 J4 J1 8 PRV 20\n"
                                "V2 J4 J2 8 PBV 5\n"
                                "[CURVES]\nC 100 50\n"
                                "[STATUS]\n"
                                "P1 OPEN\n"
                                "P2 closed ; case-insensitive\n"
                                "U1 0.75\n"
                                "U2 CLOSED\n"
                                "V1 10\n"
                                "V2 OPEN\n";

static void test_epanet_status_lines_override_links(void **state) {
  (void)state;
  ng_epanet_network net;
  read_ok(status_net, &net);
  assert_int_equal(net.pipes[0].status, NG_EPANET_OPEN);   /* CLOSED in [PIPES] */
  assert_int_equal(net.pipes[1].status, NG_EPANET_CLOSED); /* OPEN by default */
  assert_close(net.pumps[0].speed, 0.75);                  /* SPEED 0.9 in [PUMPS] */
  assert_int_equal(net.pumps[0].status, NG_EPANET_OPEN);
  assert_true(net.pumps[1].speed == 0.0);
  assert_int_equal(net.pumps[1].status, NG_EPANET_CLOSED);
  assert_close(net.valves[0].setting, 10.0); /* 20 in [VALVES] */
  assert_int_equal(net.valves[0].status, NG_EPANET_ACTIVE);
  assert_close(net.valves[0].setting_si, 10.0 / 0.4333 * 0.3048);
  assert_int_equal(net.valves[1].status, NG_EPANET_OPEN);
  assert_close(net.valves[1].setting, 5.0);
  ng_epanet_free(&net);

  /* a check valve's status is fixed; a GPV takes no setting */
  read_fails_at("[JUNCTIONS]\nJ 0\n[RESERVOIRS]\nR 1\n[PIPES]\nP R J 1 1 1 0 CV\n"
                "[STATUS]\nP OPEN\n",
                8, "check valve");
  read_fails_at("[JUNCTIONS]\nJ 0\nK 0\n[RESERVOIRS]\nR 1\n[PIPES]\nP R J 1 1 1\n"
                "[VALVES]\nG J K 6 GPV L\n[CURVES]\nL 0 0\nL 1 1\n[STATUS]\n\nG 3\n",
                15, "GPV");
}

static const char *pattern_net = "[JUNCTIONS]\n"
                                 "A 0 10\n"    /* no pattern: the default, P2 */
                                 "B 0 10 P1\n" /* its own */
                                 "C 0 99 P1\n" /* replaced by [DEMANDS] */
                                 "[DEMANDS]\n"
                                 "C 4 P1 ; domestic\n"
                                 "C 6   ; industry\n"
                                 "[RESERVOIRS]\n"
                                 "R 100 PH\n"
                                 "[PIPES]\n"
                                 "1 R A 1 1 1\n2 A B 1 1 1\n3 B C 1 1 1\n"
                                 "[PATTERNS]\n"
                                 "P1 1 2 3\n"
                                 "P2 0.5 0.6 0.7 0.8\n"
                                 "P1 4\n" /* P1 continues: 1 2 3 4 */
                                 "PH 1.1 1.2 1.3 1.4 1.5\n"
                                 "[OPTIONS]\n"
                                 "UNITS LPS\n"
                                 "PATTERN P2\n"
                                 "DEMAND MULTIPLIER 1.5\n"
                                 "[TIMES]\n"
                                 "PATTERN TIMESTEP 0:30\n"
                                 "PATTERN START 1:30\n"; /* period 3 at t = 0 */

static void test_epanet_demand_at_zero_uses_patterns_and_the_default(void **state) {
  (void)state;
  ng_epanet_network net;
  read_ok(pattern_net, &net);
  assert_int_equal(net.pattern_step_s, 1800);
  assert_int_equal(net.pattern_start_s, 5400);
  assert_int_equal(net.n_patterns, 3);
  assert_string_equal(net.patterns[0].id, "P1"); /* numbered by first appearance */
  assert_int_equal(net.patterns[0].n, 4);
  assert_int_equal(net.default_pattern, 1);
  const ng_epanet_junction *c = &net.junctions[2];
  assert_int_equal(c->n_demands, 2);
  assert_string_equal(net.demands[c->first_demand].category, "domestic");
  assert_int_equal(net.demands[c->first_demand + 1].pattern, -1);
  assert_int_equal(net.demands[c->first_demand + 1].line, 7);
  assert_int_equal(ng_epanet_pattern_period(&net, 0, 4), 3);
  assert_int_equal(ng_epanet_pattern_period(&net, 1800, 4), 0);
  assert_int_equal(ng_epanet_pattern_period(&net, 0, 5), 3);

  double d[3], h[1];
  assert_int_equal(ng_epanet_state_at_zero(&net, d, h, NULL), NG_OK);
  /* by hand, period (0 + 5400) / 1800 = 3; LPS: x 0.001 m^3/s per L/s; multiplier 1.5:
   * A: 10 x P2[3] 0.8 x 1.5 = 12 L/s; B: 10 x P1[3] 4 x 1.5 = 60 L/s;
   * C: (4 x P1[3] 4 + 6 x P2[3] 0.8) x 1.5 = 31.2 L/s; R: 100 m x PH[3 mod 5] 1.4 = 140 m */
  assert_close(d[0], 0.012);
  assert_close(d[1], 0.060);
  assert_close(d[2], 0.0312);
  assert_close(h[0], 140.0);
  ng_epanet_free(&net);
}

static void test_epanet_missing_default_pattern_means_constant_demand(void **state) {
  (void)state;
  const char *implicit = "[JUNCTIONS]\nA 0 10\n[RESERVOIRS]\nR 5\n[PIPES]\n1 R A 1 1 1\n"
                         "[PATTERNS]\nP 2 3\n";
  ng_epanet_network net;
  ng_io_warnings w = {0};
  ng_error err;
  assert_int_equal(read_text(implicit, &net, &w, &err), NG_OK);
  assert_int_equal(net.default_pattern, -1); /* no pattern "1" */
  assert_int_equal(w.n, 0);
  double d[1];
  assert_int_equal(ng_epanet_state_at_zero(&net, d, NULL, NULL), NG_OK);
  assert_close(d[0], 10.0 / 448.831 * 0.028317);
  ng_epanet_free(&net);

  /* naming an absent pattern is a warning at its line, and demands stay constant */
  char text[256];
  snprintf(text, sizeof text, "%s[OPTIONS]\nPATTERN Q\n", implicit);
  assert_int_equal(read_text(text, &net, &w, &err), NG_OK);
  assert_int_equal(net.default_pattern, -1);
  assert_int_equal(w.n, 1);
  assert_int_equal(w.items[0].line, 10);
  assert_non_null(strstr(w.items[0].message, "'Q'"));
  ng_epanet_free(&net);
  ng_io_warnings_free(&w);
}

/* ---------------------------------------------------------------------------------------------
 * Sections skipped, text forms */

static void test_epanet_warns_once_for_skipped_sections_that_change_hydraulics(void **state) {
  (void)state;
  const char *text = "[JUNCTIONS]\nA 0\n[RESERVOIRS]\nR 5\n[PIPES]\n1 R A 1 1 1\n"
                     "[RULES]\n"
                     "RULE 1\n"                     /* line 8: warned */
                     "IF TANK 1 LEVEL ABOVE 19.1\n" /* not again */
                     "[ENERGY]\nGLOBAL EFFICIENCY 75\n"
                     "[QUALITY]\nA 0.5\n[REACTIONS]\nGLOBAL BULK -.5\n"
                     "[EMITTERS]\nA 0.1\n" /* line 17 */
                     "[OPTIONS]\nDEMAND MODEL PDA\nCHECKFREQ 2\nFOO 3\n"
                     "[END]\n"
                     "anything at all after [END]\n";
  ng_epanet_network net;
  ng_io_warnings w = {0};
  ng_error err;
  assert_int_equal(read_text(text, &net, &w, &err), NG_OK);
  assert_int_equal(w.n, 4);
  assert_int_equal(w.items[0].line, 8);
  assert_non_null(strstr(w.items[0].message, "[RULES]"));
  assert_int_equal(w.items[1].line, 17);
  assert_non_null(strstr(w.items[1].message, "[EMITTERS]"));
  assert_int_equal(w.items[2].line, 19);
  assert_non_null(strstr(w.items[2].message, "PDA"));
  assert_int_equal(w.items[3].line, 21);
  assert_non_null(strstr(w.items[3].message, "'FOO'"));
  ng_epanet_free(&net);
  ng_io_warnings_free(&w);
}

static void test_epanet_reads_crlf_quotes_keyword_prefixes_and_no_final_newline(void **state) {
  (void)state;
  const char *text = "\xEF\xBB\xBF[junctions]\r\n"
                     "\"J 1\"\t0\t5\r\n"
                     "[Reservoirs]\r\nR 5\r\n"
                     "[PIPES]\r\n1 R \"J 1\" 1 1 1 open\r\n"
                     "[options]\r\nunits lps\r\nHeadloss d-w\r\n"
                     "[TIMES]\r\nPatt Time 90 min\r\nStart ClockTime 1:30 pm";
  ng_epanet_network net;
  read_ok(text, &net);
  assert_string_equal(net.junctions[0].id, "J 1");
  assert_int_equal(net.flow_units, NG_EPANET_LPS);
  assert_int_equal(net.headloss, NG_EPANET_DW);
  assert_int_equal(net.pattern_step_s, 5400);
  assert_int_equal(net.start_clock_s, 13 * 3600 + 1800);
  assert_close(net.demands[0].base_m3s, 0.005);
  ng_epanet_free(&net);
}

static void test_epanet_reads_sections_in_any_order(void **state) {
  (void)state;
  /* [STATUS] before the pipe it closes, [PIPES] before its nodes, [OPTIONS] first: references
   * resolve once the file is read, and the units apply to values read before them */
  const char *text = "[OPTIONS]\nUNITS CFS\n"
                     "[STATUS]\nP CLOSED\n"
                     "[PIPES]\nP R J 100 6 100\n"
                     "[JUNCTIONS]\nJ 10 2\n"
                     "[RESERVOIRS]\nR 50\n";
  ng_epanet_network net;
  read_ok(text, &net);
  assert_int_equal(net.pipes[0].status, NG_EPANET_CLOSED);
  assert_int_equal(net.pipes[0].node1.kind, NG_EPANET_RESERVOIR);
  assert_close(net.pipes[0].diameter_m, 0.1524);   /* 6 in */
  assert_close(net.demands[0].base_m3s, 0.056634); /* 2 cfs x 0.028317 */
  ng_epanet_free(&net);
}

/* ---------------------------------------------------------------------------------------------
 * Hostile inputs */

static void test_epanet_hostile_inputs_fail_at_their_line(void **state) {
  (void)state;
  /* eight lines; each case appends from line 9 */
  const char *head =
      "[JUNCTIONS]\nA 0\nB 0\n[RESERVOIRS]\nR 5\n[PIPES]\n1 R A 1 1 1\n0 A B 1 1 1\n";
  char text[1024];
  /* an unknown node in a pipe */
  snprintf(text, sizeof text, "%s2 A Z 1 1 1\n", head);
  read_fails_at(text, 9, "'Z'");
  /* a bad number */
  snprintf(text, sizeof text, "%s2 A B 1 1x 1\n", head);
  read_fails_at(text, 9, "'1x' is not a number");
  /* a non-positive length */
  snprintf(text, sizeof text, "%s2 A B 0 1 1\n", head);
  read_fails_at(text, 9, "not positive");
  /* data before any section header */
  read_fails_at("A 0\n[JUNCTIONS]\n", 1, "before any section");
  read_fails_at("; a comment\n\n  B 0\n", 3, "before any section");
  /* an unterminated and an unknown section header */
  snprintf(text, sizeof text, "%s[PUMPS\n", head);
  read_fails_at(text, 9, "closing ']'");
  snprintf(text, sizeof text, "%s[FOO]\n", head);
  read_fails_at(text, 9, "no EPANET 2.2 section");
  /* a duplicate node id across kinds, blamed on the later line */
  read_fails_at(
      "[JUNCTIONS]\nA 0\n[TANKS]\nA 1 2 1 3 10\n[RESERVOIRS]\nR 5\n[PIPES]\n1 R A 1 1 1\n", 4,
      "already used at line 2");
  /* an unknown pump curve, pattern, and a pump with neither curve nor power */
  snprintf(text, sizeof text, "%s[PUMPS]\nU A B HEAD C9\n", head);
  read_fails_at(text, 10, "'C9'");
  snprintf(text, sizeof text, "%s[PUMPS]\nU A B SPEED 1\n", head);
  read_fails_at(text, 10, "neither a HEAD curve nor a POWER");
  read_fails_at("[JUNCTIONS]\nA 0 1 NOPAT\n[RESERVOIRS]\nR 5\n[PIPES]\n1 R A 1 1 1\n", 2,
                "'NOPAT'");
  /* the earliest of several reference errors */
  snprintf(text, sizeof text, "%s3 A Y 1 1 1\n2 A X 1 1 1\n[STATUS]\nQQ OPEN\n", head);
  read_fails_at(text, 9, "'Y'");
  /* a junction joined by nothing */
  read_fails_at("[JUNCTIONS]\nA 0\nB 0\n[RESERVOIRS]\nR 5\n[PIPES]\n1 R A 1 1 1\n", 3,
                "joined by no link");
  /* a PRV next to a reservoir; a link from a node to itself */
  snprintf(text, sizeof text, "%s[VALVES]\nV R B 6 PRV 10\n", head);
  read_fails_at(text, 10, "PRV, PSV or FCV");
  snprintf(text, sizeof text, "%s2 B B 1 1 1\n", head);
  read_fails_at(text, 9, "to itself");
  /* curve x values must increase */
  snprintf(text, sizeof text, "%s[PUMPS]\nU A B HEAD C\n[CURVES]\nC 1 10\nC 1 5\n", head);
  read_fails_at(text, 13, "does not exceed");
  /* tank levels outside [min, max] */
  read_fails_at("[JUNCTIONS]\nA 0\n[TANKS]\nT 1 5 1 3 10\n[PIPES]\n1 T A 1 1 1\n", 4,
                "initial level");
  /* an id of 32 characters */
  snprintf(text, sizeof text, "%s%s A B 1 1 1\n", head, "P234567890123456789012345678901X");
  read_fails_at(text, 9, "longer than 31");
  /* a NUL byte */
  {
    static const char nul[] = "[JUNCTIONS]\nA 0\nB\0 0\n";
    ng_epanet_network net;
    ng_error err;
    ng_error_init(&err);
    assert_int_equal(ng_epanet_read(&net, nul, sizeof nul - 1, NULL, &err), NG_EINVAL);
    assert_int_equal(err.line, 3);
    ng_epanet_free(&net);
  }
  /* no reservoir or tank at all: the file as a whole (line 0) */
  read_fails_at("[JUNCTIONS]\nA 0\nB 0\n[PIPES]\n1 A B 1 1 1\n", 0, "no reservoir or tank");
  /* more than 40 items on a short line */
  strcpy(text, "[PATTERNS]\nP");
  for (int i = 0; i < 41; i++)
    strcat(text, " 1");
  strcat(text, "\n");
  read_fails_at(text, 2, "more than 40 items");
}

static void test_epanet_a_million_tokens_on_one_line_fail_fast(void **state) {
  (void)state;
  const char *head = "[JUNCTIONS]\nA 0\n[RESERVOIRS]\nR 5\n[PIPES]\n1 R A 1 1 1\n[PATTERNS]\nP";
  size_t n = 1000000, hl = strlen(head);
  char *text = malloc(hl + 2 * n + 2);
  assert_non_null(text);
  memcpy(text, head, hl);
  for (size_t i = 0; i < n; i++)
    memcpy(text + hl + 2 * i, " 1", 2);
  memcpy(text + hl + 2 * n, "\n", 2);
  clock_t t0 = clock();
  ng_epanet_network net;
  ng_error err;
  ng_error_init(&err);
  assert_int_equal(ng_epanet_read(&net, text, strlen(text), NULL, &err), NG_EINVAL);
  double s = (double)(clock() - t0) / CLOCKS_PER_SEC;
  assert_int_equal(err.line, 8);
  assert_non_null(strstr(err.message, "2000001 characters"));
  assert_true(s < 1.0); /* one scan of the line; no token is kept */
  ng_epanet_free(&net);
  free(text);
}

static void test_epanet_many_ids_read_in_near_linear_time(void **state) {
  (void)state;
  /* 50000 junctions in a chain with ids that share a long prefix: sorted, never compared
   * pairwise */
  size_t n = 50000, cap = n * 160, at = 0;
  char *text = malloc(cap);
  assert_non_null(text);
  at += (size_t)snprintf(text + at, cap - at, "[RESERVOIRS]\nR 100\n[JUNCTIONS]\n");
  for (size_t i = 0; i < n; i++)
    at += (size_t)snprintf(text + at, cap - at, "node_with_a_long_prefix_%zu 0 0.1\n", i);
  at += (size_t)snprintf(text + at, cap - at, "[PIPES]\nL R node_with_a_long_prefix_0 1 1 1\n");
  for (size_t i = 1; i < n; i++)
    at += (size_t)snprintf(text + at, cap - at,
                           "L%zu node_with_a_long_prefix_%zu node_with_a_long_prefix_%zu 1 1 1\n",
                           i, i - 1, i);
  clock_t t0 = clock();
  ng_epanet_network net;
  ng_error err;
  ng_error_init(&err);
  int rc = ng_epanet_read(&net, text, at, NULL, &err);
  double s = (double)(clock() - t0) / CLOCKS_PER_SEC;
  if (rc)
    print_error("line %ld: %s\n", err.line, err.message);
  assert_int_equal(rc, NG_OK);
  assert_int_equal(net.n_junctions, n);
  assert_int_equal(net.n_pipes, n);
  assert_string_equal(net.junctions[net.pipes[n - 1].node2.index].id,
                      "node_with_a_long_prefix_49999");
  assert_true(s < 5.0); /* about 0.1 s; a pairwise search would take minutes */
  ng_epanet_free(&net);
  free(text);
}

/* Net3's controls parsed as EPANET's controldata() parses them (values read off the file), and
 * the controls EPANET refuses. */
static void test_epanet_parses_net3_controls_and_refuses_bad_ones(void **state) {
  (void)state;
  ng_epanet_network net;
  read_file("Net3.inp", &net);
  assert_int_equal(net.n_controls, 6);
  ng_epanet_control_action a;
  ng_error err;
  ng_error_init(&err);
  /* Link 10 OPEN AT TIME 1: pump 10 (the first pump), speed 1, at 1 h */
  assert_int_equal(ng_epanet_parse_control(&net, &net.controls[0], &a, &err), NG_OK);
  assert_int_equal(a.kind, NG_EPANET_CONTROL_TIMER);
  assert_int_equal(a.link_kind, NG_EPANET_PUMP);
  assert_string_equal(net.pumps[a.link].id, "10");
  assert_int_equal(a.status, NG_EPANET_OPEN);
  assert_true(a.has_setting && a.setting == 1.0);
  assert_int_equal(a.time_s, 3600);
  /* Link 10 CLOSED AT TIME 15 */
  assert_int_equal(ng_epanet_parse_control(&net, &net.controls[1], &a, &err), NG_OK);
  assert_true(a.status == NG_EPANET_CLOSED && a.setting == 0.0 && a.time_s == 54000);
  /* Link 335 OPEN IF Node 1 BELOW 17.1: tank 1, 17.1 ft */
  assert_int_equal(ng_epanet_parse_control(&net, &net.controls[2], &a, &err), NG_OK);
  assert_int_equal(a.kind, NG_EPANET_CONTROL_LOW_LEVEL);
  assert_string_equal(net.pumps[a.link].id, "335");
  assert_int_equal(a.node.kind, NG_EPANET_TANK);
  assert_string_equal(net.tanks[a.node.index].id, "1");
  assert_true(a.level == 17.1);
  assert_close(a.level_m, 17.1 * 0.3048);
  /* Link 330 OPEN IF Node 1 ABOVE 19.1: a pipe, whose setting is its status only */
  assert_int_equal(ng_epanet_parse_control(&net, &net.controls[5], &a, &err), NG_OK);
  assert_int_equal(a.kind, NG_EPANET_CONTROL_HIGH_LEVEL);
  assert_int_equal(a.link_kind, NG_EPANET_PIPE);
  assert_true(a.status == NG_EPANET_OPEN && !a.has_setting);

  /* a speed at a clock time: 1:30 PM is 13.5 h after midnight */
  ng_epanet_control c = {"LINK 335 0.8 AT CLOCKTIME 1:30 PM", 7};
  assert_int_equal(ng_epanet_parse_control(&net, &c, &a, &err), NG_OK);
  assert_int_equal(a.kind, NG_EPANET_CONTROL_TIME_OF_DAY);
  assert_true(a.status == NG_EPANET_OPEN && a.setting == 0.8 && a.time_s == 48600);
  c.text = "LINK 335 0 AT TIME 90 MIN";
  assert_int_equal(ng_epanet_parse_control(&net, &c, &a, &err), NG_OK);
  assert_true(a.status == NG_EPANET_CLOSED && a.time_s == 5400);

  const char *bad[][2] = {{"LINK 335 OPEN AT TIME", "needs"},
                          {"LINK 999 OPEN AT TIME 1", "unknown link '999'"},
                          {"LINK 335 FAST AT TIME 1", "setting 'FAST'"},
                          {"LINK 335 -1 AT TIME 1", "negative"},
                          {"LINK 335 OPEN IF NODE 1 EQUALS 3", "neither BELOW nor ABOVE"},
                          {"LINK 335 OPEN IF NODE nowhere BELOW 3", "unknown node 'nowhere'"},
                          {"LINK 335 OPEN IF NODE 1 BELOW x", "level 'x'"},
                          {"LINK 335 OPEN AT TIME 1:xx", "no time"},
                          {"LINK 335 OPEN IF NODE 1", "needs IF NODE"}};
  for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
    c.text = (char *)bad[i][0];
    ng_error_init(&err);
    assert_int_equal(ng_epanet_parse_control(&net, &c, &a, &err), NG_EINVAL);
    assert_int_equal(err.line, 7);
    if (!strstr(err.message, bad[i][1]))
      fail_msg("'%s': message '%s' lacks '%s'", bad[i][0], err.message, bad[i][1]);
  }
  ng_epanet_free(&net);

  /* a check valve takes no control (EPANET's error 207) */
  read_ok("[JUNCTIONS]\nJ 0 1\n[RESERVOIRS]\nR 10\n[PIPES]\nP R J 100 12 100 0 CV\n"
          "[CONTROLS]\nLINK P CLOSED AT TIME 0\n",
          &net);
  ng_error_init(&err);
  assert_int_equal(ng_epanet_parse_control(&net, &net.controls[0], &a, &err), NG_EINVAL);
  assert_non_null(strstr(err.message, "check valve"));
  assert_int_equal(err.line, 8);
  ng_epanet_free(&net);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_epanet_reads_net1_counts_and_values),
      cmocka_unit_test(test_epanet_reads_net3_counts_status_and_patterns),
      cmocka_unit_test(test_epanet_state_at_zero_matches_the_toolkit_on_net1),
      cmocka_unit_test(test_epanet_state_at_zero_matches_the_toolkit_on_net3),
      cmocka_unit_test(test_epanet_converts_every_flow_unit_to_si),
      cmocka_unit_test(test_epanet_keeps_each_head_loss_formula_and_roughness),
      cmocka_unit_test(test_epanet_converts_valve_settings_pump_power_and_curves),
      cmocka_unit_test(test_epanet_converts_si_pressure_settings_in_meters_and_kpa),
      cmocka_unit_test(test_epanet_status_lines_override_links),
      cmocka_unit_test(test_epanet_demand_at_zero_uses_patterns_and_the_default),
      cmocka_unit_test(test_epanet_missing_default_pattern_means_constant_demand),
      cmocka_unit_test(test_epanet_warns_once_for_skipped_sections_that_change_hydraulics),
      cmocka_unit_test(test_epanet_reads_crlf_quotes_keyword_prefixes_and_no_final_newline),
      cmocka_unit_test(test_epanet_reads_sections_in_any_order),
      cmocka_unit_test(test_epanet_hostile_inputs_fail_at_their_line),
      cmocka_unit_test(test_epanet_a_million_tokens_on_one_line_fail_fast),
      cmocka_unit_test(test_epanet_many_ids_read_in_near_linear_time),
      cmocka_unit_test(test_epanet_parses_net3_controls_and_refuses_bad_ones),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
