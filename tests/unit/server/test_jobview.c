/* test_jobview.c: the progress fractions, ETAs and JSON both job stores share
 * (server/jobview.c), against hand computations from the phase bands. */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <string.h>

#include <cmocka.h>

#include "jobview.h"

/* Bands: analysis [0, 0.05], damage table [0.05, 0.5], payoffs [0.5, 0.9], solve [0.9, 1]. */
static void test_progress_fraction_fills_the_phase_bands(void **state) {
  (void)state;
  ng_job_progress p;
  ng_job_progress_init(&p);
  assert_int_equal(p.total, 1);
  assert_true(p.fraction == 0.0);
  assert_true(ng_job_progress_update(&p, NG_PHASE_DAMAGE, 10, 20, 1.0)); /* a new phase */
  assert_true(fabs(p.fraction - (0.05 + 0.45 * 0.5)) < 1e-15);
  assert_false(ng_job_progress_update(&p, NG_PHASE_DAMAGE, 15, 20, 2.0));
  assert_true(fabs(p.fraction - (0.05 + 0.45 * 0.75)) < 1e-15);
  assert_true(ng_job_progress_update(&p, NG_PHASE_PAYOFFS, 1, 4, 3.0));
  assert_true(fabs(p.fraction - 0.6) < 1e-15);
  /* A report of an earlier phase does not take the fraction back. */
  ng_job_progress_update(&p, NG_PHASE_ANALYSIS, 0, 1, 4.0);
  assert_true(fabs(p.fraction - 0.6) < 1e-15);
  /* done over total is capped; total 0 counts as 1. */
  ng_job_progress_update(&p, NG_PHASE_SOLVE, 9, 0, 5.0);
  assert_int_equal(p.done, 1);
  assert_int_equal(p.total, 1);
  assert_true(fabs(p.fraction - 1.0) < 1e-15);
}

/* A sweep of 4 values with the second under way, halfway through its damage table:
 * (1 + 0.275) / 4. */
static void test_sweep_values_divide_the_fraction(void **state) {
  (void)state;
  ng_job_progress p;
  ng_job_progress_init(&p);
  assert_true(ng_job_progress_update(&p, NG_PHASE_SWEEP, 1, 4, 0.0));
  assert_true(fabs(p.fraction - 0.25) < 1e-15);
  ng_job_progress_update(&p, NG_PHASE_DAMAGE, 10, 20, 1.0);
  assert_true(fabs(p.fraction - (1.0 + 0.275) / 4.0) < 1e-15);
  ng_job_progress_complete(&p);
  assert_true(p.fraction == 1.0);
  assert_int_equal(p.sweep_done, 4);
}

static void test_eta_is_the_rate_of_the_phase_or_of_the_sweep(void **state) {
  (void)state;
  ng_job_progress p;
  ng_job_progress_init(&p);
  assert_true(isnan(ng_job_progress_eta(&p, 0.0, 1.0)));      /* nothing done yet */
  ng_job_progress_update(&p, NG_PHASE_PAYOFFS, 0, 100, 10.0); /* the phase starts at 10 s */
  ng_job_progress_update(&p, NG_PHASE_PAYOFFS, 25, 100, 12.0);
  /* 25 rows in 5 s at 15 s: 75 rows left take 15 s. */
  assert_true(fabs(ng_job_progress_eta(&p, 0.0, 15.0) - 15.0) < 1e-12);
  ng_job_progress q;
  ng_job_progress_init(&q);
  ng_job_progress_update(&q, NG_PHASE_SWEEP, 1, 4, 0.0);
  /* A quarter in 8 s since the start: three quarters take 24 s. */
  assert_true(fabs(ng_job_progress_eta(&q, 2.0, 10.0) - 24.0) < 1e-12);
}

static void test_statuses_parse_by_their_api_names(void **state) {
  (void)state;
  ng_job_status s;
  for (int i = 0; i < NG_JOB_STATUS_COUNT; i++) {
    assert_true(ng_job_status_parse(ng_job_status_names[i], &s));
    assert_int_equal(s, i);
  }
  assert_false(ng_job_status_parse("Running", &s));
  assert_false(ng_job_status_parse("", &s));
  assert_false(ng_job_status_parse(NULL, &s));
  assert_false(ng_job_finished(NG_JOB_RUNNING));
  assert_true(ng_job_finished(NG_JOB_CANCELLED));
}

static void test_job_json_shows_phase_eta_and_outcome_by_status(void **state) {
  (void)state;
  ng_job_progress p;
  ng_job_progress_init(&p);
  const char *id = "0123456789abcdef0123456789abcdef";
  ng_job_view v = {id, "solve", NG_JOB_QUEUED, &p, NAN, 31536000.25, 0, 0, NULL};
  json_t *o = ng_job_view_json(&v, true);
  assert_non_null(o);
  assert_string_equal(json_string_value(json_object_get(o, "href")),
                      "/v1/jobs/0123456789abcdef0123456789abcdef");
  json_t *progress = json_object_get(o, "progress");
  assert_true(json_is_null(json_object_get(progress, "phase")));
  assert_true(json_is_null(json_object_get(progress, "eta_s")));
  /* 365 days (1970 has no 29 February) and a quarter second after the epoch. */
  assert_string_equal(json_string_value(json_object_get(o, "created_at")),
                      "1971-01-01T00:00:00.250Z");
  assert_true(json_is_null(json_object_get(o, "started_at")));
  json_decref(o);

  v.status = NG_JOB_RUNNING;
  v.eta_s = 2.5;
  ng_job_progress_update(&p, NG_PHASE_DAMAGE, 1, 2, 0.0);
  o = ng_job_view_json(&v, true);
  progress = json_object_get(o, "progress");
  assert_string_equal(json_string_value(json_object_get(progress, "phase")), "damage_table");
  assert_true(json_real_value(json_object_get(progress, "eta_s")) == 2.5);
  assert_null(json_object_get(o, "result"));
  json_decref(o);

  json_t *answer = json_pack("{s:f}", "value", 42.0);
  v.status = NG_JOB_SUCCEEDED;
  v.result = answer;
  o = ng_job_view_json(&v, true);
  assert_true(json_real_value(json_object_get(json_object_get(o, "result"), "value")) == 42.0);
  assert_true(json_real_value(json_object_get(json_object_get(o, "progress"), "eta_s")) == 0.0);
  json_decref(o);
  o = ng_job_view_json(&v, false); /* a summary has no result */
  assert_null(json_object_get(o, "result"));
  json_decref(o);

  v.status = NG_JOB_CANCELLED;
  o = ng_job_view_json(&v, true);
  assert_null(json_object_get(o, "result"));
  assert_int_equal(json_integer_value(json_object_get(json_object_get(o, "problem"), "status")),
                   409);
  json_decref(o);
  json_decref(answer);
}

/* An event is "id", "event" and the view as one line of data, then a blank line; the text of
 * appended metrics lines is kept in order. */
static void test_event_text_and_metric_lines(void **state) {
  (void)state;
  size_t len = 0;
  char *e = ng_job_event_text(json_pack("{s:s, s:f}", "status", "running", "fraction", 0.5), 7,
                              false, &len);
  assert_non_null(e);
  assert_string_equal(
      e, "id: 7\nevent: progress\ndata: {\"status\":\"running\",\"fraction\":0.5}\n\n");
  assert_int_equal(len, strlen(e));
  free(e);
  e = ng_job_event_text(json_pack("{s:s}", "status", "succeeded"), 9, true, &len);
  assert_string_equal(e, "id: 9\nevent: result\ndata: {\"status\":\"succeeded\"}\n\n");
  free(e);
  assert_null(ng_job_event_text(NULL, 1, false, &len));
  assert_int_equal(len, 1);
  char *buf = NULL;
  len = 0;
  assert_true(ng_job_appendf(&buf, &len, "a %d\n", 1));
  assert_true(ng_job_appendf(&buf, &len, "b %s\n", "x"));
  assert_string_equal(buf, "a 1\nb x\n");
  assert_int_equal(len, 8);
  char big[3000];
  memset(big, 'y', sizeof big - 1);
  big[sizeof big - 1] = '\0';
  assert_false(ng_job_appendf(&buf, &len, "%s", big)); /* longer than a line may be */
  assert_int_equal(len, 8);
  free(buf);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_progress_fraction_fills_the_phase_bands),
      cmocka_unit_test(test_sweep_values_divide_the_fraction),
      cmocka_unit_test(test_eta_is_the_rate_of_the_phase_or_of_the_sweep),
      cmocka_unit_test(test_statuses_parse_by_their_api_names),
      cmocka_unit_test(test_job_json_shows_phase_eta_and_outcome_by_status),
      cmocka_unit_test(test_event_text_and_metric_lines),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
