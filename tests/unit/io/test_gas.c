/* test_gas.c: the Matgas translator against hand computations on small inline files (Weymouth
 * coefficient, line pack, isentropic compressor, per-unit and 'usc' conversion, joins, the
 * operating point) and on the shared GasModels and GasPowerModels files, each assembled. */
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
#include "io/gas.h"
#include "io/matgas.h"
#include "model/network.h"

static const double pi = 3.14159265358979323846;

typedef struct translated {
  ng_matgas_case mg;
  ng_io_warnings w;
  ng_import im;
  ng_error err;
  int rc;
  double ms; /* time of ng_import_gas */
} translated;

/* Parses text and translates it with parameters p (NULL: the defaults); rc and err say how it
 * went. */
static void translate_with(const char *text, size_t len, const ng_import_params *p, translated *t) {
  memset(t, 0, sizeof *t);
  ng_error_init(&t->err);
  ng_import_init(&t->im);
  if (ng_matgas_parse(text, len, &t->mg, &t->w, &t->err) != NG_OK)
    fail_msg("parse: line %ld: %s", t->err.line, t->err.message);
  ng_import_params dflt;
  ng_import_params_init(&dflt);
  double t0 = ng_clock_s();
  t->rc = ng_import_gas(&t->im, &t->mg, p ? p : &dflt, &t->err);
  t->ms = (ng_clock_s() - t0) * 1e3;
}

static void translate_text(const char *text, size_t len, translated *t) {
  translate_with(text, len, NULL, t);
}

static void translate_ok(const char *text, translated *t) {
  translate_text(text, strlen(text), t);
  if (t->rc != NG_OK)
    fail_msg("%s (line %ld): %s", t->err.pointer, t->err.line, t->err.message);
}

static void translate_file(const char *relpath, translated *t) {
  size_t len;
  char *text = ng_test_read_data(relpath, &len);
  assert_non_null(text);
  translate_text(text, len, t);
  free(text);
  if (t->rc != NG_OK)
    fail_msg("%s: %s (line %ld): %s", relpath, t->err.pointer, t->err.line, t->err.message);
}

static void release(translated *t) {
  ng_import_free(&t->im);
  ng_matgas_free(&t->mg);
  ng_io_warnings_free(&t->w);
}

static const ng_net_node *node(const translated *t, const char *id) {
  long k = ng_network_node_index(t->im.net.gas_nodes, t->im.net.n_gas_nodes, id);
  if (k < 0)
    fail_msg("no gas node %s", id);
  return &t->im.net.gas_nodes[k];
}

static double pressure(const translated *t, const char *junction) {
  for (size_t i = 0; i < t->im.n_gas_pressures; i++)
    if (strcmp(t->im.gas_pressures[i].id, junction) == 0)
      return t->im.gas_pressures[i].value;
  fail_msg("no pressure of junction %s", junction);
  return NAN;
}

static const ng_import_derived *derived(const translated *t, const char *path) {
  for (size_t i = 0; i < t->im.n_derived; i++)
    if (strcmp(t->im.derived[i].path, path) == 0)
      return &t->im.derived[i];
  fail_msg("nothing derived at %s", path);
  return NULL;
}

static bool warned(const translated *t, long line, const char *what) {
  for (size_t i = 0; i < t->im.n_warnings; i++)
    if (t->im.warnings[i].line == line && strstr(t->im.warnings[i].message, what) &&
        strcmp(t->im.warnings[i].file, "gas") == 0)
      return true;
  return false;
}

/* The component a source (table, id) names, NULL when there is none. */
static const char *source_of(const translated *t, const char *table, const char *id) {
  for (size_t i = 0; i < t->im.n_sources; i++)
    if (strcmp(t->im.sources[i].table, table) == 0 && strcmp(t->im.sources[i].id, id) == 0)
      return t->im.sources[i].component;
  return NULL;
}

static void assert_close(double got, double want, double rel) {
  if (!(fabs(got - want) <= rel * fabs(want)))
    fail_msg("got %.17g, want %.17g (relative %.3g)", got, want, fabs(got - want) / fabs(want));
}

/* ---- three junctions by hand ---------------------------------------------------------------- */

/* Receipt of 50 kg/s at 1, a pipe 1 -> 2 (D 0.5 m, L 50 km, lambda 0.01), a compressor 2 -> 3
 * (c_ratio in [1, 1.5]), a delivery of 50 kg/s at 3; c = 400 m/s, Z 0.9, R 8.314, T 288 K,
 * M 0.018 kg/mol, kappa 1.4. Junction 1's p_nominal equals its p_min, so the reference is its
 * p_max, 6 MPa. */
static const char three_si[] = "function mgc = three\n"
                               "mgc.gas_specific_gravity = 0.6;\n"
                               "mgc.specific_heat_capacity_ratio = 1.4;\n"
                               "mgc.temperature = 288;\n"
                               "mgc.R = 8.314;\n"
                               "mgc.compressibility_factor = 0.9;\n"
                               "mgc.gas_molar_mass = 0.018;\n"
                               "mgc.sound_speed = 400;\n"
                               "mgc.units = 'si';\n"
                               "mgc.is_per_unit = 0;\n"
                               "mgc.junction = [\n"
                               "1 3000000 6000000 3000000 0 1\n"
                               "2 3000000 6000000 3000000 0 1\n"
                               "3 3000000 9000000 3000000 0 1\n"
                               "];\n"
                               "mgc.pipe = [\n"
                               "1 1 2 0.5 50000 0.01 3000000 6000000 1\n"
                               "];\n"
                               "mgc.compressor = [\n"
                               "2 2 3 1 1.5 1e9 0 1000 0 100000000 0 100000000 1 10 1\n"
                               "];\n"
                               "mgc.receipt = [\n"
                               "7 1 0 100 50 1 1\n"
                               "];\n"
                               "mgc.delivery = [\n"
                               "8 3 0 100 50 1 1\n"
                               "];\n";

/* The hand values (python, double precision):
 *   C = (pi D^2 / 4) / c sqrt(D / (lambda L)) = 1.5522794165306408e-05 (kg/s)/Pa
 *   p2 = sqrt(p1^2 - (q / C)^2) = 5062085.617117179 Pa, p1 = 6e6, q = 50
 *   r = geometric midpoint of [1, min(1.5, p_max(3) / p_min(2) = 3)] = sqrt(1.5);
 *   p3 = r p2 = 6199763.398109391 Pa
 *   alpha = 0.4 / 1.4, c_s = Z R T / (M alpha) = 419025.6 J/kg,
 *   P = q c_s (r^alpha - 1) = 1249409.1064236788 W
 *   capacity 2 = (V_pipe + V_station) / (2 c^2) = 0.031293208072867076 kg/Pa,
 *   capacity 3 = V_station / (2 c^2) = 0.0006135923151542565 kg/Pa, V_station = pi/4 x 250 m^3 */
static const double three_c = 1.5522794165306408e-05, three_p2 = 5062085.617117179,
                    three_p3 = 6199763.398109391, three_cs = 419025.6,
                    three_power = 1249409.1064236788, three_cap2 = 0.031293208072867076,
                    three_cap3 = 0.0006135923151542565;

/* Everything the hand computation fixes, for the SI file and its per-unit and usc twins. */
static void assert_three_by_hand(const translated *t, double rel) {
  const ng_network *net = &t->im.net;
  assert_int_equal(net->n_gas_nodes, 3);
  assert_int_equal(net->n_gas_pipes, 1);
  assert_int_equal(net->n_compressors, 1);
  const ng_net_node *n1 = node(t, "gas-1"), *n2 = node(t, "gas-2"), *n3 = node(t, "gas-3");
  assert_int_equal(n1->kind, NG_NODE_SOURCE);
  assert_int_equal(n2->kind, NG_NODE_STORAGE);
  assert_int_equal(n3->kind, NG_NODE_STORAGE);
  assert_close(n1->head, 6e6, rel);
  assert_close(n2->head, three_p2, rel);
  assert_close(n3->head, three_p3, rel);
  assert_close(pressure(t, "2"), three_p2, rel);
  assert_close(n2->capacity, three_cap2, rel);
  assert_close(n3->capacity, three_cap3, rel);
  assert_true(fabs(n2->demand) <= 1e-12);
  assert_close(n3->demand, 50, rel);
  assert_close(n1->demand, -50, rel);
  assert_close(net->gas_pipes[0].coefficient, three_c, rel);
  assert_string_equal(net->gas_pipes[0].from, "gas-1");
  const ng_net_compressor *cp = &net->compressors[0];
  assert_string_equal(cp->from, "gas-2");
  assert_string_equal(cp->to, "gas-3");
  assert_string_equal(cp->bus, "");
  assert_close(cp->k1, -three_cs, rel);
  assert_close(cp->k2, -three_cs, rel);
  assert_close(cp->alpha, 0.4 / 1.4, 1e-15);
  assert_close(cp->power, three_power, rel);
  /* the law of the network gives back the operating flow */
  assert_close(
      ng_compressor_flow(cp->power, cp->k1, cp->k2, cp->alpha, n2->head, n3->head, NULL, NULL), 50,
      rel);
  assert_true(t->im.gas_max_residual <= 1e-9 * 50);
}

static void test_gas_three_junctions_match_the_hand_computation(void **state) {
  (void)state;
  translated t;
  translate_ok(three_si, &t);
  assert_three_by_hand(&t, 1e-12);
  assert_true(t.im.has_gas);
  /* every value derived, with its rule */
  assert_close(derived(&t, "/gas/pipes/0/coefficient")->value, three_c, 1e-12);
  assert_non_null(strstr(derived(&t, "/gas/pipes/0/coefficient")->rule, "Weymouth"));
  assert_close(derived(&t, "/gas/nodes/1/capacity")->value, three_cap2, 1e-12);
  assert_close(derived(&t, "/gas/compressors/0/power")->value, three_power, 1e-12);
  assert_non_null(strstr(derived(&t, "/gas/nodes/0/head")->rule, "p_max"));
  derived(&t, "/gas/compressors/0/k1");
  derived(&t, "/gas/compressors/0/alpha");
  derived(&t, "/gas/nodes/2/demand");
  /* sources: the junctions, the receipt and the delivery name their nodes */
  assert_string_equal(source_of(&t, "junction", "3"), "/gas/nodes/2");
  assert_string_equal(source_of(&t, "delivery", "8"), "/gas/nodes/2");
  assert_string_equal(source_of(&t, "receipt", "7"), "/gas/nodes/0");
  assert_string_equal(source_of(&t, "pipe", "1"), "/gas/pipes/0");
  assert_string_equal(source_of(&t, "compressor", "2"), "/gas/compressors/0");
  assert_int_equal(t.im.n_gas_pressures, 3);
  assert_close(pressure(&t, "3"), three_p3, 1e-12);
  /* junction 3 at 6.2 MPa stays under its 9 MPa; nothing is out of bounds */
  for (size_t i = 0; i < t.im.n_warnings; i++)
    assert_null(strstr(t.im.warnings[i].message, "p_max"));
  release(&t);
}

/* The same network in per unit on base_pressure 6 MPa, base_length 5 km, base_flow 50 kg/s
 * (diameters unscaled, as GasModels' base_diameter is 1). */
static void test_gas_per_unit_file_gives_the_si_result(void **state) {
  (void)state;
  static const char pu[] = "function mgc = three_pu\n"
                           "mgc.gas_specific_gravity = 0.6;\n"
                           "mgc.specific_heat_capacity_ratio = 1.4;\n"
                           "mgc.temperature = 288;\n"
                           "mgc.R = 8.314;\n"
                           "mgc.compressibility_factor = 0.9;\n"
                           "mgc.gas_molar_mass = 0.018;\n"
                           "mgc.sound_speed = 400;\n"
                           "mgc.units = 'si';\n"
                           "mgc.is_per_unit = 1;\n"
                           "mgc.base_pressure = 6000000;\n"
                           "mgc.base_length = 5000;\n"
                           "mgc.base_flow = 50;\n"
                           "mgc.junction = [\n"
                           "1 0.5 1 0.5 0 1\n"
                           "2 0.5 1 0.5 0 1\n"
                           "3 0.5 1.5 0.5 0 1\n"
                           "];\n"
                           "mgc.pipe = [\n"
                           "1 1 2 0.5 10 0.01 0.5 1 1\n"
                           "];\n"
                           "mgc.compressor = [\n"
                           "2 2 3 1 1.5 1e9 0 20 0 100 0 100 1 10 1\n"
                           "];\n"
                           "mgc.receipt = [\n"
                           "7 1 0 2 1 1 1\n"
                           "];\n"
                           "mgc.delivery = [\n"
                           "8 3 0 2 1 1 1\n"
                           "];\n";
  translated t;
  translate_ok(pu, &t);
  assert_three_by_hand(&t, 1e-12);
  release(&t);
}

/* The same network in GasModels' 'usc' units: psi (6894.75729 Pa), miles (1609.64 m), inches
 * (0.0254 m), MMSCFD (1000 x 0.02832 / 86400 x 101.325e6 / (R T) x G x 0.02896 kg/s =
 * 0.24101463729185046 kg/s at R 8.314, T 288, G 0.6), written to 17 digits. */
static void test_gas_usc_file_gives_the_si_result(void **state) {
  (void)state;
  const double psi = 6894.75729, mile = 1609.64, inch = 0.0254, mmscfd = 0.24101463729185046;
  char text[4096];
  snprintf(text, sizeof text,
           "function mgc = three_usc\n"
           "mgc.gas_specific_gravity = 0.6;\n"
           "mgc.specific_heat_capacity_ratio = 1.4;\n"
           "mgc.temperature = 288;\n"
           "mgc.R = 8.314;\n"
           "mgc.compressibility_factor = 0.9;\n"
           "mgc.gas_molar_mass = 0.018;\n"
           "mgc.sound_speed = 400;\n"
           "mgc.units = 'usc';\n"
           "mgc.is_per_unit = 0;\n"
           "mgc.junction = [\n"
           "1 %.17g %.17g %.17g 0 1\n"
           "2 %.17g %.17g %.17g 0 1\n"
           "3 %.17g %.17g %.17g 0 1\n"
           "];\n"
           "mgc.pipe = [\n"
           "1 1 2 %.17g %.17g 0.01 0 0 1\n"
           "];\n"
           "mgc.compressor = [\n"
           "2 2 3 1 1.5 1e9 0 1000 0 1e9 0 1e9 1 10 1\n"
           "];\n"
           "mgc.receipt = [\n"
           "7 1 0 1000 %.17g 1 1\n"
           "];\n"
           "mgc.delivery = [\n"
           "8 3 0 1000 %.17g 1 1\n"
           "];\n",
           3e6 / psi, 6e6 / psi, 3e6 / psi, 3e6 / psi, 6e6 / psi, 3e6 / psi, 3e6 / psi, 9e6 / psi,
           3e6 / psi, 0.5 / inch, 50000 / mile, 50 / mmscfd, 50 / mmscfd);
  translated t;
  translate_ok(text, &t);
  assert_three_by_hand(&t, 1e-12);
  release(&t);
}

/* ---- joins, status, references, regulators -------------------------------------------------- */

/* The small files below: sound speed 400 m/s, SI units, the junction table opening on line 4. */
#define SMALL_HEAD                                                                                 \
  "function mgc = small\nmgc.sound_speed = 400;\nmgc.units = 'si';\nmgc.junction = [\n"
/* A junction in service, bounds [1, 6] MPa, p_nominal at p_min (no slack). */
#define JUNCTION(id) #id " 1000000 6000000 1000000 0 1\n"
/* A pipe of D 0.5 m, L 20 km, lambda 0.01 in service: its C is small_c(). */
#define PIPE(id, from, to) #id " " #from " " #to " 0.5 20000 0.01 0 0 1\n"

static double small_c(void) {
  return pi * 0.25 / 4 / 400 * sqrt(0.5 / (0.01 * 20000));
}

/* A chain 1 -pipe- 5 -short pipe- 3 -open valve- 4 -pipe- 2 with a closed valve 5 - 2 and an
 * out-of-service pipe 1 - 2: junctions 5, 3 and 4 are one node named after the smallest id, 3.
 * Junction 9 (out of service) is on line 10, pipe 3 on line 15, valve 6 on line 22. */
/* clang-format off */
static const char joins[] = SMALL_HEAD
    JUNCTION(1) JUNCTION(5) JUNCTION(3) JUNCTION(4) JUNCTION(2)
    "9 1000000 6000000 1000000 0 0\n"
    "];\nmgc.pipe = [\n"
    PIPE(1, 1, 5) PIPE(2, 4, 2)
    "3 1 2 0.5 20000 0.01 0 0 0\n"
    "];\nmgc.short_pipe = [\n4 5 3 1\n];\n"
    "mgc.valve = [\n5 3 4 1\n6 5 2 0\n];\n"
    "mgc.receipt = [\n1 1 0 100 30 1 1\n];\n"
    "mgc.delivery = [\n2 5 0 100 10 1 1\n3 4 0 100 5 1 1\n4 2 0 100 15 1 1\n];\n";
/* clang-format on */

static void test_gas_short_pipes_and_open_valves_join_junctions_under_the_smallest_id(void **st) {
  (void)st;
  translated t;
  translate_ok(joins, &t);
  assert_int_equal(t.im.net.n_gas_nodes, 3);
  assert_int_equal(t.im.net.n_gas_pipes, 2);
  const ng_net_node *joined = node(&t, "gas-3");
  assert_int_equal(joined->kind, NG_NODE_STORAGE);
  /* deliveries 2 (10 kg/s at 5) and 3 (5 kg/s at 4) withdraw from the joined node */
  assert_close(joined->demand, 15, 1e-15);
  long k = ng_network_node_index(t.im.net.gas_nodes, t.im.net.n_gas_nodes, "gas-3");
  char ptr[64];
  snprintf(ptr, sizeof ptr, "/gas/nodes/%ld", k);
  assert_string_equal(source_of(&t, "junction", "5"), ptr);
  assert_string_equal(source_of(&t, "junction", "3"), ptr);
  assert_string_equal(source_of(&t, "junction", "4"), ptr);
  assert_string_equal(source_of(&t, "delivery", "3"), ptr);
  assert_null(source_of(&t, "junction", "9"));
  assert_string_equal(t.im.net.gas_pipes[0].to, "gas-3");
  assert_string_equal(t.im.net.gas_pipes[1].from, "gas-3");
  /* one pressure for the joined junctions, none for junction 9 (out of service) */
  assert_true(pressure(&t, "5") == pressure(&t, "4"));
  assert_int_equal(t.im.n_gas_pressures, 5);
  /* the pipes in series carry 30 and 15 kg/s: p5^2 = p1^2 - (30/C)^2, p2^2 = p5^2 - (15/C)^2 */
  double c = small_c();
  double p5 = sqrt(36e12 - pow(30 / c, 2)), p2 = sqrt(p5 * p5 - pow(15 / c, 2));
  assert_close(pressure(&t, "5"), p5, 1e-12);
  assert_close(pressure(&t, "2"), p2, 1e-12);
  assert_true(warned(&t, 10, "junction 9 is out of service"));
  assert_true(warned(&t, 15, "pipe 3 is out of service"));
  assert_true(warned(&t, 22, "valve 6 is closed"));
  release(&t);
}

/* A slack junction (junction_type 1) is the reference at its p_nominal, even when a larger
 * receipt is elsewhere; the receipt there then injects its nominal flow. */
static void test_gas_slack_junction_is_the_reference_at_p_nominal(void **state) {
  (void)state;
  static const char text[] = SMALL_HEAD "1 1000000 6000000 5000000 1 1\n" JUNCTION(
      2) "];\nmgc.pipe = [\n" PIPE(1, 1, 2) "];\nmgc.receipt = [\n1 2 0 100 20 1 1\n];\n"
                                            "mgc.delivery = [\n2 1 0 100 5 1 1\n];\n";
  translated t;
  translate_ok(text, &t);
  assert_int_equal(node(&t, "gas-1")->kind, NG_NODE_SOURCE);
  assert_close(node(&t, "gas-1")->head, 5e6, 1e-15);
  /* the receipt at 2 sends its 20 kg/s to the slack: p2^2 = p1^2 + (20/C)^2 */
  double c = small_c();
  assert_close(node(&t, "gas-2")->head, sqrt(25e12 + pow(20 / c, 2)), 1e-12);
  assert_non_null(strstr(derived(&t, "/gas/nodes/0/head")->rule, "slack junction 1"));
  release(&t);
}

/* A regulator at reduction factor 0.8 holds p_to = 0.8 p_from and becomes a pipe whose C gives
 * its operating flow; one whose reduction_factor_max is 1 joins its junctions. */
static void test_gas_regulator_holds_its_factor_and_becomes_a_fitted_pipe(void **state) {
  (void)state;
  static const char text[] =
      SMALL_HEAD JUNCTION(1) JUNCTION(2) JUNCTION(3) JUNCTION(4) "];\nmgc.pipe = [\n" PIPE(
          1, 1, 2) "];\nmgc.regulator = [\n2 2 3 0.5 0.8 0 100 1\n"
                   "3 3 4 0 1 0 100 1\n];\nmgc.receipt = [\n1 1 0 100 12 1 1\n];\n"
                   "mgc.delivery = [\n2 4 0 100 12 1 1\n];\n";
  translated t;
  translate_ok(text, &t);
  assert_int_equal(t.im.net.n_gas_nodes, 3);
  assert_int_equal(t.im.net.n_gas_pipes, 2);
  double c = small_c();
  double p2 = sqrt(36e12 - pow(12 / c, 2)), p3 = 0.8 * p2;
  assert_close(node(&t, "gas-3")->head, p3, 1e-12);
  assert_true(pressure(&t, "4") == pressure(&t, "3"));
  const ng_net_pipe *reg = &t.im.net.gas_pipes[1];
  assert_string_equal(reg->from, "gas-2");
  assert_string_equal(reg->to, "gas-3");
  assert_close(reg->coefficient, 12 / sqrt(p2 * p2 - p3 * p3), 1e-12);
  assert_close(ng_gas_pipe_flow(reg->coefficient, p2, p3, NULL, NULL), 12, 1e-12);
  assert_string_equal(source_of(&t, "regulator", "2"), "/gas/pipes/1");
  release(&t);
}

/* A compressor pointing from the delivery towards the receipt would carry its flow backwards at
 * any ratio above 1: it becomes an open bypass, its junctions one node. */
static void test_gas_compressor_running_backwards_becomes_an_open_bypass(void **state) {
  (void)state;
  static const char text[] =
      SMALL_HEAD JUNCTION(1) JUNCTION(2) JUNCTION(3) "];\nmgc.pipe = [\n" PIPE(
          1, 1,
          2) "];\nmgc.compressor = [\n"
             "2 3 2 1 1.2 1e9 0 1000 0 1e9 0 1e9 1 10 1\n" /* line 13 */
             "];\nmgc.receipt = [\n1 1 0 100 10 1 1\n];\nmgc.delivery = [\n2 3 0 100 10 1 1\n];\n";
  translated t;
  translate_ok(text, &t);
  assert_int_equal(t.im.net.n_compressors, 0);
  assert_int_equal(t.im.net.n_gas_nodes, 2);
  assert_close(node(&t, "gas-2")->demand, 10, 1e-15);
  assert_true(warned(&t, 13, "backwards"));
  release(&t);
}

/* ---- the shared files, translated and assembled --------------------------------------------- */

/* Assembles the translation (every head given: no steady-state solve) and checks that the model
 * has `states` states, all heads of storages, and that every imbalance is within rel of the
 * throughput. */
static void assemble_balanced(const translated *t, size_t states, double throughput, double rel) {
  ng_descriptor d;
  ng_network_diag diag;
  ng_error err;
  ng_error_init(&err);
  if (ng_network_assemble(&t->im.net, &d, &diag, &err) != NG_OK)
    fail_msg("assemble: %s: %s", err.pointer, err.message);
  assert_int_equal(d.n, states);
  assert_int_equal(diag.solved_heads, 0);
  assert_int_equal(diag.n_imbalances, states);
  double worst = 0;
  for (size_t i = 0; i < diag.n_imbalances; i++) {
    assert_int_equal(diag.imbalances[i].kind, NG_NODE_STORAGE);
    worst = fmax(worst, fabs(diag.imbalances[i].residual));
  }
  for (size_t i = 0; i < d.n; i++)
    assert_true(d.states[i].attackable && d.E[i] > 0);
  if (!(worst <= rel * throughput))
    fail_msg("largest imbalance %.3g kg/s, throughput %.3g kg/s", worst, throughput);
  assert_true(fabs(worst - t->im.gas_max_residual) <= 1e-12 * throughput);
  ng_network_diag_free(&diag);
  ng_descriptor_free(&d);
}

/* Newton steps out of the reference's rule ("... (N steps, ..."). */
static int newton_steps(const translated *t) {
  for (size_t i = 0; i < t->im.n_derived; i++) {
    const char *s = strstr(t->im.derived[i].rule, "damped Newton for the others (");
    int n;
    if (s && sscanf(s, "damped Newton for the others (%d steps", &n) == 1)
      return n;
  }
  return -1;
}

/* Translates a shared file, prints its figures and checks its node count. */
static void translate_case(const char *relpath, size_t nodes, translated *t) {
  translate_file(relpath, t);
  print_message("%s: %zu nodes, %d Newton steps, max residual %.3g kg/s, %.1f ms\n", relpath,
                t->im.net.n_gas_nodes, newton_steps(t), t->im.gas_max_residual, t->ms);
  assert_int_equal(t->im.net.n_gas_nodes, nodes);
}

/* case-6-storage: 6 junctions, junction 1 the slack at 4 MPa; no nominal withdrawal, so the
 * deliveries and transfers withdraw the midpoints of their ranges: (1 + 2 + 1.5 + 2 + 1) / 2 +
 * (30 + 40 + 20 + 30 + 10) / 2 = 68.75 kg/s. The storage at 3 adds its reservoir,
 * 620e6 kg / 9.41135e6 Pa. */
static void test_gas_case6_storage_translates_to_a_balanced_model(void **state) {
  (void)state;
  translated t;
  translate_case("gas/case-6-storage.m", 6, &t);
  assert_close(node(&t, "gas-1")->head, 4e6, 1e-15);
  assert_close(-node(&t, "gas-1")->demand, 500 - 0, 1e-15); /* the receipt's nominal, unused */
  double demand = 0;
  for (size_t i = 1; i < 6; i++)
    demand += t.im.net.gas_nodes[i].demand;
  assert_close(demand, 68.75, 1e-14);
  assert_true(warned(&t, 0, "midpoints"));
  /* storage: the reservoir and the line pack of pipes 2 (80 km) and 4 (80 km, 0.3 m) */
  double c2 = 371.6643 * 371.6643;
  double lp = (pi * 0.36 / 4 * 80000 + pi * 0.09 / 4 * 80000) / (2 * c2);
  assert_close(node(&t, "gas-3")->capacity, 620e6 / 9411350 + lp, 1e-12);
  assert_string_equal(source_of(&t, "storage", "1"), "/gas/nodes/2");
  assert_string_equal(source_of(&t, "transfer", "4"), "/gas/nodes/2");
  assemble_balanced(&t, 5, 68.75, 1e-9);
  release(&t);
}

/* GasLib-40: 40 junctions, no slack; the largest receipt is a tie of 201.3886 kg/s at junctions 0
 * and 1, the first in the file (0) is the reference at its p_max 8101325 Pa. 29 deliveries of
 * 20.8333 kg/s. */
static void test_gas_gaslib40_translates_to_a_balanced_model(void **state) {
  (void)state;
  translated t;
  translate_case("gas/gaslib-40-E.m", 40, &t);
  assert_int_equal(t.im.net.n_gas_pipes, 39);
  assert_int_equal(t.im.net.n_compressors, 6);
  assert_int_equal(node(&t, "gas-0")->kind, NG_NODE_SOURCE);
  assert_close(node(&t, "gas-0")->head, 8101325, 1e-15);
  assert_int_equal(t.im.n_gas_pressures, 40);
  /* the pipe 0 -> 5: D 1 m, L 13071.0852 m, lambda 0.0071, c 312.806 m/s */
  assert_close(t.im.net.gas_pipes[0].coefficient,
               pi / 4 / 312.806 * sqrt(1.0 / (0.0071 * 13071.0852)), 1e-12);
  assemble_balanced(&t, 39, 29 * 20.8333, 1e-9);
  release(&t);
}

/* Belgian (GasPowerModels): 22 junctions, the largest receipt 255 kg/s at junction 8, whose
 * p_nominal equals its p_min: the reference at p_max 6.62 MPa; two parallel compressors 8 -> 81
 * share one flow. */
static void test_gas_belgian_translates_to_a_balanced_model(void **state) {
  (void)state;
  translated t;
  translate_case("coupled/belgian-ieee14/belgian.m", 22, &t);
  assert_int_equal(t.im.net.n_compressors, 3);
  assert_close(node(&t, "gas-8")->head, 6.62e6, 1e-15);
  assert_int_equal(node(&t, "gas-8")->kind, NG_NODE_SOURCE);
  assert_close(t.im.net.compressors[0].power, t.im.net.compressors[1].power, 1e-15);
  assert_string_equal(t.im.net.compressors[0].from, "gas-8");
  assemble_balanced(&t, 21, 538, 1e-9);
  release(&t);
}

/* NG146 (GasPowerModels, per unit: base_pressure 8273712 Pa, base_flow 44.4795 kg/s): 146
 * junctions; its 42 regulators may stay open (reduction_factor_max 1) and join them into 105
 * nodes; the 10 compressors that would run backwards at their ratio are bypasses: 95 nodes, the
 * reference (junction 39, receipt 10039, 2.26195853395 pu = 100.611 kg/s) at p_max = 1 pu. */
static void test_gas_ng146_translates_to_a_balanced_model(void **state) {
  (void)state;
  translated t;
  translate_case("coupled/northeast/NG146.m", 95, &t);
  size_t bypasses = 0;
  for (size_t i = 0; i < t.im.n_warnings; i++)
    bypasses += strstr(t.im.warnings[i].message, "backwards") != NULL;
  assert_int_equal(bypasses, 10);
  assert_close(node(&t, "gas-39")->head, 8273712, 1e-15);
  assert_int_equal(t.im.n_gas_pressures, 146);
  /* delivery 10 (1.3926 pu at junction 10) names the node of junction 10 */
  const char *c = source_of(&t, "delivery", "10");
  assert_non_null(c);
  const char *j = source_of(&t, "junction", "10");
  assert_string_equal(c, j);
  double throughput = 0;
  for (size_t i = 0; i < t.im.net.n_gas_nodes; i++)
    if (t.im.net.gas_nodes[i].demand > 0)
      throughput += t.im.net.gas_nodes[i].demand;
  assert_true(throughput > 200); /* kg/s, not per unit */
  assemble_balanced(&t, 94, throughput, 1e-9);
  release(&t);
}

/* Subsystems: one "gas" by default; by parts, the METIS parts of the translated graph; areas and
 * zones are MATPOWER's and refused. */
static void test_gas_subsystems_are_one_or_parts_of_the_network(void **state) {
  (void)state;
  size_t len;
  char *text = ng_test_read_data("gas/gaslib-40-E.m", &len);
  assert_non_null(text);
  ng_import_params p;
  ng_import_params_init(&p);
  translated t;
  translate_with(text, len, &p, &t);
  assert_int_equal(t.rc, NG_OK);
  for (size_t i = 0; i < t.im.net.n_gas_nodes; i++)
    assert_string_equal(t.im.net.gas_nodes[i].subsystem, "gas");
  release(&t);
  p.gas.by = NG_SUBSYSTEMS_PARTS;
  p.gas.parts = 3;
  translate_with(text, len, &p, &t);
  assert_int_equal(t.rc, NG_OK);
  size_t in[3] = {0, 0, 0};
  for (size_t i = 0; i < t.im.net.n_gas_nodes; i++) {
    const char *sub = t.im.net.gas_nodes[i].subsystem;
    assert_true(strncmp(sub, "gas-part-", 9) == 0 && sub[9] >= '1' && sub[9] <= '3' && !sub[10]);
    in[sub[9] - '1']++;
  }
  assert_true(in[0] > 0 && in[1] > 0 && in[2] > 0 && in[0] + in[1] + in[2] == 40);
  release(&t);
  p.gas.by = NG_SUBSYSTEMS_AREA;
  translate_with(text, len, &p, &t);
  assert_int_equal(t.rc, NG_EINVAL);
  assert_non_null(strstr(t.err.message, "MATPOWER's"));
  release(&t);
  free(text);
}

/* ---- hostile and degenerate files -------------------------------------------------------------
 */

static void translate_fails(const char *text, int code, long line, const char *what) {
  translated t;
  translate_text(text, strlen(text), &t);
  if (t.rc != code)
    fail_msg("rc %d (%s), expected %d", t.rc, t.err.message, code);
  assert_string_equal(t.err.pointer, "/gas");
  assert_int_equal(t.err.line, line);
  if (!strstr(t.err.message, what))
    fail_msg("message \"%s\" lacks \"%s\"", t.err.message, what);
  release(&t);
}

static void test_gas_refuses_a_network_without_a_receipt(void **state) {
  (void)state;
  translate_fails(SMALL_HEAD JUNCTION(1) JUNCTION(2) "];\nmgc.pipe = [\n" PIPE(
                      1, 1, 2) "];\nmgc.delivery = [\n1 2 0 10 5 1 1\n];\n",
                  NG_EINVAL, 5, "no receipt and no slack junction");
}

static void test_gas_refuses_a_disconnected_group_without_a_receipt(void **state) {
  (void)state;
  translate_fails(SMALL_HEAD JUNCTION(1) JUNCTION(2) JUNCTION(3)
                      JUNCTION(4) "];\nmgc.pipe = [\n" PIPE(1, 1, 2)
                          PIPE(2, 3, 4) "];\nmgc.receipt = [\n1 1 0 10 5 1 1\n];\n"
                                        "mgc.delivery = [\n1 2 0 10 5 1 1\n2 4 0 10 1 1 1\n];\n",
                  NG_EINVAL, 7, "joined to junction 3 have no receipt");
}

static void test_gas_leaves_out_a_lone_idle_junction(void **state) {
  (void)state;
  static const char text[] = SMALL_HEAD JUNCTION(1) JUNCTION(2)
      JUNCTION(3) "];\nmgc.pipe = [\n" PIPE(1, 1, 2) "];\nmgc.receipt = [\n1 1 0 10 5 1 1\n];\n"
                                                     "mgc.delivery = [\n1 2 0 10 5 1 1\n];\n";
  translated t;
  translate_ok(text, &t);
  assert_int_equal(t.im.net.n_gas_nodes, 2);
  assert_true(warned(&t, 7, "junction 3 is connected to nothing"));
  release(&t);
}

static void test_gas_refuses_a_pipe_without_a_diameter(void **state) {
  (void)state;
  translate_fails(SMALL_HEAD JUNCTION(1) JUNCTION(2) "];\nmgc.pipe = [\n1 1 2 0 1000 0.01 0 0 1\n"
                                                     "];\nmgc.receipt = [\n1 1 0 10 5 1 1\n];\n",
                  NG_EINVAL, 9, "pipe 1 needs a positive diameter");
}

static void test_gas_refuses_a_per_unit_file_without_bases(void **state) {
  (void)state;
  translate_fails("function mgc = nobase\nmgc.units = 'si';\nmgc.is_per_unit = 1;\n"
                  "mgc.junction = [\n1 0.2 1 0.2 0 1\n2 0.2 1 0.2 0 1\n];\n"
                  "mgc.pipe = [\n1 1 2 0.5 1 0.01 0 0 1\n];\n"
                  "mgc.receipt = [\n1 1 0 10 5 1 1\n];\n",
                  NG_EINVAL, 0, "needs positive mgc.base_pressure and mgc.base_length");
}

/* 500 kg/s through a 0.1 m pipe of 100 km cannot be carried from 6 MPa: the pressure at the
 * delivery would have to be imaginary. */
static void test_gas_refuses_a_steady_state_that_fails_with_its_residual(void **state) {
  (void)state;
  translate_fails(SMALL_HEAD JUNCTION(1)
                      JUNCTION(2) "];\nmgc.pipe = [\n1 1 2 0.1 100000 0.01 0 0 1\n];\n"
                                  "mgc.receipt = [\n1 1 0 1000 500 1 1\n];\n"
                                  "mgc.delivery = [\n1 2 0 1000 500 1 1\n];\n",
                  NG_EINVAL, 0, "kg/s");
}

/* A file of n junctions: a chain of `chained` of them joined by pipes from a receipt at the
 * first to a delivery at the last, the others joined to nothing. The text is malloc'd. */
static char *chain_file(size_t n, size_t chained, size_t *len) {
  size_t cap = 200 + 48 * n + 48 * chained;
  char *text = malloc(cap);
  assert_non_null(text);
  size_t k =
      (size_t)snprintf(text, cap, "function mgc = chain\nmgc.units = 'si';\nmgc.junction = [\n");
  for (size_t i = 1; i <= n; i++)
    k += (size_t)snprintf(text + k, cap - k, "%zu 1e6 6e6 1e6 0 1\n", i);
  k += (size_t)snprintf(text + k, cap - k, "];\nmgc.pipe = [\n");
  for (size_t i = 1; i < chained; i++)
    k += (size_t)snprintf(text + k, cap - k, "%zu %zu %zu 1 1000 0.01 0 0 1\n", i, i, i + 1);
  k += (size_t)snprintf(text + k, cap - k,
                        "];\nmgc.receipt = [\n1 1 0 10 1 1 1\n];\nmgc.delivery = [\n1 %zu 0 10 1 1 "
                        "1\n];\n",
                        chained);
  *len = k;
  return text;
}

/* 50000 junctions of which 3 are joined: the lone ones are left out in linear time. */
static void test_gas_leaves_out_many_lone_junctions_quickly(void **state) {
  (void)state;
  size_t len;
  char *text = chain_file(50000, 3, &len);
  translated t;
  translate_text(text, len, &t);
  free(text);
  assert_int_equal(t.rc, NG_OK);
  assert_int_equal(t.im.net.n_gas_nodes, 3);
  assert_true(t.ms < 2000);
  release(&t);
}

/* A chain of 1002 junctions has 1001 pressures and 1001 pipe flows to solve for: more than the
 * 2000 unknowns of the dense Newton system. */
static void test_gas_refuses_a_steady_state_beyond_its_size_limit(void **state) {
  (void)state;
  size_t len;
  char *text = chain_file(1002, 1002, &len);
  translated t;
  translate_text(text, len, &t);
  free(text);
  assert_int_equal(t.rc, NG_ETOOBIG);
  assert_string_equal(t.err.pointer, "/gas");
  assert_non_null(strstr(t.err.message, "more than 2000"));
  release(&t);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_gas_three_junctions_match_the_hand_computation),
      cmocka_unit_test(test_gas_per_unit_file_gives_the_si_result),
      cmocka_unit_test(test_gas_usc_file_gives_the_si_result),
      cmocka_unit_test(test_gas_short_pipes_and_open_valves_join_junctions_under_the_smallest_id),
      cmocka_unit_test(test_gas_slack_junction_is_the_reference_at_p_nominal),
      cmocka_unit_test(test_gas_regulator_holds_its_factor_and_becomes_a_fitted_pipe),
      cmocka_unit_test(test_gas_compressor_running_backwards_becomes_an_open_bypass),
      cmocka_unit_test(test_gas_case6_storage_translates_to_a_balanced_model),
      cmocka_unit_test(test_gas_gaslib40_translates_to_a_balanced_model),
      cmocka_unit_test(test_gas_belgian_translates_to_a_balanced_model),
      cmocka_unit_test(test_gas_ng146_translates_to_a_balanced_model),
      cmocka_unit_test(test_gas_subsystems_are_one_or_parts_of_the_network),
      cmocka_unit_test(test_gas_refuses_a_network_without_a_receipt),
      cmocka_unit_test(test_gas_refuses_a_disconnected_group_without_a_receipt),
      cmocka_unit_test(test_gas_leaves_out_a_lone_idle_junction),
      cmocka_unit_test(test_gas_refuses_a_pipe_without_a_diameter),
      cmocka_unit_test(test_gas_refuses_a_per_unit_file_without_bases),
      cmocka_unit_test(test_gas_refuses_a_steady_state_that_fails_with_its_residual),
      cmocka_unit_test(test_gas_leaves_out_many_lone_junctions_quickly),
      cmocka_unit_test(test_gas_refuses_a_steady_state_beyond_its_size_limit),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
