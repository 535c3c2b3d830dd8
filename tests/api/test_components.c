/* test_components.c: the components decoder and its inverse, the encoder: decode, encode (through
 * text), decode again gives equal structs, on the embedded city, a network with pumps and the
 * translated Net3. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cmocka.h>

#include "api/components.h"
#include "api/examples.h"
#include "api/import.h"
#include "io/epanet.h"
#include "io/water.h"

#ifndef NG_WATER_DATA
#error "NG_WATER_DATA (tests/data/networks/water) must be defined"
#endif

/* Each list of a and b holds the same bytes (both were filled from zeroed memory, so the bytes
 * after a string's end are zero in both). */
#define SAME_LIST(a, b, list, count)                                                               \
  do {                                                                                             \
    assert_int_equal((a)->count, (b)->count);                                                      \
    for (size_t i_ = 0; i_ < (a)->count; i_++)                                                     \
      if (memcmp(&(a)->list[i_], &(b)->list[i_], sizeof *(a)->list) != 0)                          \
        fail_msg("%s[%zu] differs after the round trip", #list, i_);                               \
  } while (0)

static void assert_same_network(const ng_network *a, const ng_network *b) {
  SAME_LIST(a, b, buses, n_buses);
  SAME_LIST(a, b, generators, n_generators);
  SAME_LIST(a, b, lines, n_lines);
  SAME_LIST(a, b, ties, n_ties);
  SAME_LIST(a, b, gas_nodes, n_gas_nodes);
  SAME_LIST(a, b, gas_pipes, n_gas_pipes);
  SAME_LIST(a, b, compressors, n_compressors);
  SAME_LIST(a, b, water_nodes, n_water_nodes);
  SAME_LIST(a, b, water_pipes, n_water_pipes);
  SAME_LIST(a, b, plants, n_plants);
  SAME_LIST(a, b, pumps, n_pumps);
  assert_true(a->nominal_cost == b->nominal_cost);
}

static void decode_ok(json_t *components, ng_network *net) {
  ng_problem p;
  ng_problem_init(&p);
  bool ok = ng_api_decode_network_components(&p, components, "/components", net);
  if (!ok)
    fail_msg("decoding failed: %s", p.detail);
  ng_problem_clear(&p);
}

/* Encodes net, prints and parses the text, decodes it into *back. */
static void round_trip(const ng_network *net, ng_network *back) {
  json_t *enc = ng_api_encode_components(net);
  assert_non_null(enc);
  char *text = json_dumps(enc, JSON_COMPACT);
  assert_non_null(text);
  json_decref(enc);
  json_error_t e;
  json_t *again = json_loads(text, JSON_REJECT_DUPLICATES, &e);
  free(text);
  assert_non_null(again);
  decode_ok(again, back);
  json_decref(again);
}

/* net survives the round trip unchanged. */
static void assert_round_trips(const ng_network *net) {
  ng_network back;
  round_trip(net, &back);
  assert_same_network(net, &back);
  ng_api_network_free(&back);
}

static void test_city_survives_encode_and_decode(void **state) {
  (void)state;
  json_t *city = ng_api_example_network("city");
  assert_non_null(city);
  ng_network net;
  decode_ok(json_object_get(city, "components"), &net);
  json_decref(city);
  /* the city has every kind of component but pumps: the round trip covers them */
  assert_true(net.n_generators == 4 && net.n_gas_nodes > 0 && net.n_compressors > 0 &&
              net.n_water_nodes > 0 && net.n_plants > 0);
  assert_round_trips(&net);
  ng_api_network_free(&net);
}

/* Pumps with and without a bus, a node without a head, a tank's capacity, nominal_cost, and
 * numbers that need all 17 digits. */
static void test_pumps_survive_encode_and_decode(void **state) {
  (void)state;
  const char *text =
      "{\"power\": {\"buses\": [{\"id\": \"b\", \"subsystem\": \"E\"}], \"generators\": [], "
      "\"grid_ties\": [{\"bus\": \"b\", \"susceptance\": 2}]}, \"water\": {\"nodes\": [{\"id\": "
      "\"r\", \"kind\": \"reservoir\", \"head\": 10, \"subsystem\": \"W\"}, {\"id\": \"j\", "
      "\"kind\": \"junction\", \"subsystem\": \"W\", \"demand\": 0.1}, {\"id\": \"t\", \"kind\": "
      "\"tank\", \"head\": 30.000000000000004, \"capacity\": 0.7853981633974483, \"subsystem\": "
      "\"W\"}], \"pipes\": [{\"from\": \"j\", \"to\": \"t\", \"coefficient\": 0.3}], \"pumps\": "
      "[{\"id\": \"P1\", \"from\": \"r\", \"to\": \"j\", \"shutoff_head\": 50, \"coefficient\": "
      "5, \"exponent\": 1.9999567, \"bus\": \"b\", \"power_per_flow\": 0.7}, {\"id\": \"P2\", "
      "\"from\": \"r\", \"to\": \"j\", \"shutoff_head\": 40, \"coefficient\": 1e-3, \"exponent\": "
      "1}]}, \"nominal_cost\": 1234.5}";
  json_error_t e;
  json_t *v = json_loads(text, 0, &e);
  assert_non_null(v);
  ng_network net;
  decode_ok(v, &net);
  json_decref(v);
  assert_int_equal(net.n_pumps, 2);
  assert_true(net.pumps[0].has_bus && !net.pumps[1].has_bus);
  assert_true(net.pumps[0].exponent == 1.9999567 && net.pumps[0].power_per_flow == 0.7);
  assert_true(!net.water_nodes[1].has_head && net.water_nodes[2].has_capacity);
  assert_true(net.water_pipes[0].exponent == NG_WATER_EXPONENT_DEFAULT);
  assert_round_trips(&net);
  ng_api_network_free(&net);
}

/* A pump's members are checked by type and name like every component's. */
static void test_pump_with_unknown_member_is_refused(void **state) {
  (void)state;
  const char *text =
      "{\"power\": {\"buses\": [], \"generators\": []}, \"water\": {\"nodes\": [], \"pumps\": "
      "[{\"id\": \"P\", \"from\": \"a\", \"to\": \"b\", \"shutoff_head\": 5, \"coefficient\": 1, "
      "\"exponent\": 2, \"speed\": 1}]}}";
  json_error_t e;
  json_t *v = json_loads(text, 0, &e);
  assert_non_null(v);
  ng_problem p;
  ng_problem_init(&p);
  ng_network net;
  assert_false(ng_api_decode_network_components(&p, v, "/components", &net));
  assert_int_equal(p.status, 400);
  const char *ptr = json_string_value(json_object_get(json_array_get(p.errors, 0), "pointer"));
  assert_string_equal(ptr, "/components/water/pumps/0/speed");
  assert_true(net.pumps == NULL && net.n_pumps == 0);
  ng_problem_clear(&p);
  json_decref(v);
}

/* Net3 as the water translator gives it (heads solved, pumps, tanks): what an import answers. */
static void test_imported_net3_survives_encode_and_decode(void **state) {
  (void)state;
  FILE *f = fopen(NG_WATER_DATA "/Net3.inp", "rb");
  assert_non_null(f);
  char *text = malloc(1 << 20);
  assert_non_null(text);
  size_t len = fread(text, 1, 1 << 20, f);
  assert_true(len > 0 && len < (1 << 20));
  fclose(f);
  ng_epanet_network en;
  ng_error err;
  ng_error_init(&err);
  assert_int_equal(ng_epanet_read(&en, text, len, NULL, &err), NG_OK);
  free(text);
  ng_import im;
  ng_import_init(&im);
  ng_import_params p;
  ng_import_params_init(&p);
  assert_int_equal(ng_import_water(&im, &en, &p, &err), NG_OK);
  assert_true(im.net.n_water_nodes == 95 && im.net.n_pumps == 1);
  assert_round_trips(&im.net);
  ng_import_free(&im);
  ng_epanet_free(&en);
}

/* The coupled example imports with every kind of component and coupling (gas-driven and
 * electric compressors, a pump that is a load, plants, gas-fired and water-cooled generators):
 * the translated network survives the round trip too. */
static void test_imported_coupled_example_survives_encode_and_decode(void **state) {
  (void)state;
  json_t *example = ng_api_example_network("gas-power-water");
  assert_non_null(example);
  ng_problem p;
  ng_problem_init(&p);
  ng_import im;
  bool ok = ng_api_import_decode(&p, json_object_get(example, "import"), "", 0, &im);
  if (!ok)
    fail_msg("import failed: %s", p.detail);
  size_t electric = 0, gas_driven = 0, fuelled = 0, cooled = 0;
  for (size_t i = 0; i < im.net.n_compressors; i++)
    electric += im.net.compressors[i].bus[0] != '\0', gas_driven += !im.net.compressors[i].bus[0];
  for (size_t i = 0; i < im.net.n_generators; i++)
    fuelled += im.net.generators[i].has_gas, cooled += im.net.generators[i].has_water;
  assert_true(electric >= 1 && gas_driven >= 1);
  assert_int_equal(cooled, 3);
  assert_true(fuelled >= 1);
  assert_int_equal(im.net.n_plants, 3);
  assert_int_equal(im.net.n_pumps, 1);
  assert_true(im.net.pumps[0].has_bus);
  assert_round_trips(&im.net);
  ng_import_free(&im);
  ng_problem_clear(&p);
  json_decref(example);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_city_survives_encode_and_decode),
      cmocka_unit_test(test_pumps_survive_encode_and_decode),
      cmocka_unit_test(test_pump_with_unknown_member_is_refused),
      cmocka_unit_test(test_imported_net3_survives_encode_and_decode),
      cmocka_unit_test(test_imported_coupled_example_survives_encode_and_decode),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
