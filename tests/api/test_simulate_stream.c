/* test_simulate_stream.c: the streamed answer of /v1/simulate (api/simulate_stream.h) against the
 * buffered one (the JSON tree written by ng_json_write) and a closed form. */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include <cmocka.h>
#include <jansson.h>

#include "api/simulate.h"
#include "api/stream.h"
#include "api/wire.h"

/* Runs simulate on text, buffered (stream false: *len bytes of ng_wire_dump) or streamed (read
 * max bytes at a time); returns the text, malloc'ed. */
static char *answer(const char *text, bool stream, size_t max, size_t *len) {
  json_t *req = json_loads(text, 0, NULL);
  assert_non_null(req);
  ng_api_config cfg;
  ng_api_config_init(&cfg);
  ng_api_stream *st = NULL;
  cfg.stream = stream ? &st : NULL;
  ng_api_response out;
  ng_api_simulate(req, &cfg, &out);
  json_decref(req);
  assert_int_equal(out.status, 200);
  char *buf;
  if (!stream) {
    buf = ng_wire_dump(out.body, len);
  } else {
    assert_null(out.body);
    assert_non_null(st);
    size_t cap = 1 << 20, n = 0;
    buf = malloc(cap);
    assert_non_null(buf);
    for (size_t got; (got = ng_api_stream_read(st, buf + n, max)) > 0;) {
      assert_true(got <= max);
      n += got;
      if (cap - n < max + 1) {
        cap *= 2;
        buf = realloc(buf, cap);
        assert_non_null(buf);
      }
    }
    buf[n] = '\0';
    *len = n;
    ng_api_stream_free(st);
  }
  ng_api_response_clear(&out);
  assert_non_null(buf);
  return buf;
}

/* The city with two outputs and a nominal cost (so with the percentages), 1500 samples: the
 * streamed text is the buffered text, byte for byte, whatever the size of the reads. */
static void test_simulate_stream_equals_buffered_byte_for_byte(void **state) {
  (void)state;
  const char *req = "{\"network\":{\"example\":\"city\"},\"attack\":{\"states\":[\"head.gs1\","
                    "\"head.wt2\"],\"start_s\":1,\"end_s\":4},\"horizon_s\":5,\"samples\":1500,"
                    "\"outputs\":[\"head.gs1\",\"head.wt2\"]}";
  size_t blen = 0;
  char *buffered = answer(req, false, 0, &blen);
  assert_non_null(strstr(buffered, "\"cost_deviation_percent\":["));
  assert_true(blen > 40000);
  static const size_t reads[] = {1, 7, 31, 4096, 1 << 16};
  for (size_t i = 0; i < sizeof reads / sizeof reads[0]; i++) {
    size_t slen = 0;
    char *streamed = answer(req, true, reads[i], &slen);
    assert_int_equal(slen, blen);
    assert_memory_equal(streamed, buffered, blen);
    free(streamed);
  }
  free(buffered);
}

/* One tank between two reservoirs with linear pipes (tests/api/cases/
 * simulate-scalar-tank-closed-form.json): R h' = -0.75 h + 3 while attacked on [0, 2), so
 * h(2) = 4 (1 - e^-0.75) and h(4) = h(2) e^-0.75; no power, so no percentages. */
static void test_simulate_stream_scalar_tank_closed_form(void **state) {
  (void)state;
  const char *req =
      "{\"network\":{\"components\":{\"power\":{\"buses\":[],\"generators\":[]},\"water\":{"
      "\"nodes\":[{\"id\":\"r1\",\"kind\":\"reservoir\",\"head\":10,\"subsystem\":\"W\"},"
      "{\"id\":\"t\",\"kind\":\"tank\",\"head\":6,\"capacity\":2,\"subsystem\":\"W\"},"
      "{\"id\":\"r2\",\"kind\":\"reservoir\",\"head\":1,\"subsystem\":\"W\"}],\"pipes\":["
      "{\"from\":\"r1\",\"to\":\"t\",\"coefficient\":0.5,\"exponent\":1},"
      "{\"from\":\"t\",\"to\":\"r2\",\"coefficient\":0.25,\"exponent\":1}]}}},"
      "\"attack\":{\"states\":[\"head.t\"],\"magnitude\":3,\"start_s\":0,\"end_s\":2},"
      "\"horizon_s\":4,\"step_s\":2}";
  size_t len = 0;
  char *text = answer(req, true, 5, &len);
  json_error_t err;
  json_t *a = json_loads(text, 0, &err);
  assert_non_null(a);
  assert_null(json_object_get(a, "cost_deviation_percent"));
  json_t *v = json_object_get(json_array_get(json_object_get(a, "states"), 0), "values");
  assert_int_equal(json_array_size(v), 3);
  double h2 = 4 * (1 - exp(-0.75)), h4 = h2 * exp(-0.75);
  assert_true(fabs(json_number_value(json_array_get(v, 0))) < 1e-15);
  assert_true(fabs(json_number_value(json_array_get(v, 1)) - h2) < 1e-12);
  assert_true(fabs(json_number_value(json_array_get(v, 2)) - h4) < 1e-12);
  json_t *t = json_object_get(a, "times_s");
  assert_true(json_number_value(json_array_get(t, 2)) == 4.0);
  json_decref(a);
  free(text);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_simulate_stream_equals_buffered_byte_for_byte),
      cmocka_unit_test(test_simulate_stream_scalar_tank_closed_form),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
