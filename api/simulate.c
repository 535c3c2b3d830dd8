/* simulate.c: POST /v1/simulate, time series of an attack without detection (paper Fig. 2). */
#include "api/simulate.h"

#include <float.h>
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "api/model_json.h"
#include "api/network_cache.h"
#include "api/problem.h"
#include "api/simulate_stream.h"
#include "base/clock.h"
#include "base/progress.h"
#include "model/model.h"
#include "model/response.h"

/* Most time samples one request may ask for. */
#define NG_SIMULATE_MAX_SAMPLES 100000
/* Samples when neither step_s nor samples is given. */
#define NG_SIMULATE_DEFAULT_SAMPLES 501
/* Largest |attack magnitude|, as for game.attack_magnitude of /v1/solve. */
#define NG_SIMULATE_MAX_MAGNITUDE 1e12
/* Most numbers one answer may hold, samples times series (times, the cost deviation, its absolute
 * value, its percentage, each output state): about 25 MB of JSON and 8 MB of samples. */
#define NG_SIMULATE_MAX_VALUES 1000000
/* Times evaluated per ng_response_sample call (bounds the work buffer to CHUNK * n doubles). */
#define NG_SIMULATE_CHUNK 1024

/* Decodes an array of state names at obj[key] into idx (length *count, allocated); unknown or
 * repeated names are 422 problems at their entry. required arrays need at least one entry. */
static bool dec_state_list(ng_problem *p, json_t *obj, const char *ptr, const char *key,
                           bool required, const ng_descriptor *d, long **idx, size_t *count) {
  json_t *arr;
  char ap[NG_POINTER_MAX], ip[NG_POINTER_MAX + 32];
  *idx = NULL;
  *count = 0;
  if (!ng_dec_array(p, obj, ptr, key, required, required ? 1 : 0, d->n, &arr))
    return false;
  if (!arr)
    return true;
  ng_ptr_key(ap, sizeof ap, ptr, key);
  size_t n = json_array_size(arr);
  *idx = calloc(n ? n : 1, sizeof **idx);
  if (!*idx) {
    ng_problem_add(p, 500, ap, "out of memory");
    return false;
  }
  bool ok = true;
  for (size_t i = 0; i < n; i++) {
    json_t *v = json_array_get(arr, i);
    ng_ptr_index(ip, sizeof ip, ap, i);
    if (!json_is_string(v)) {
      ng_problem_add(p, 400, ip, "expected a state name, got %s", ng_json_type_name(v));
      ok = false;
      continue;
    }
    long k = ng_api_state_index(d, json_string_value(v));
    if (k < 0) {
      char q[72];
      ng_problem_add(p, 422, ip, "unknown state \"%s\" (POST /v1/models/assemble lists them)",
                     ng_quote_name(q, sizeof q, json_string_value(v)));
      ok = false;
      continue;
    }
    for (size_t j = 0; j < i; j++)
      if ((*idx)[j] == k) {
        char q[72];
        ng_problem_add(p, 422, ip, "state \"%s\" is listed twice",
                       ng_quote_name(q, sizeof q, json_string_value(v)));
        ok = false;
      }
    (*idx)[i] = k;
  }
  *count = n;
  return ok;
}

/* Appends a series as a JSON array of numbers to obj[key]; false on allocation failure. */
static bool put_series(json_t *obj, const char *key, const double *v, size_t nt) {
  json_t *arr = json_array();
  for (size_t k = 0; arr && k < nt; k++)
    if (json_array_append_new(arr, json_real(v[k])) != 0) {
      json_decref(arr);
      arr = NULL;
    }
  return arr && json_object_set_new(obj, key, arr) == 0;
}

/* A decoded request: the network's model, the attack as an input vector, the states to report
 * and the sample times. Zeroed by the caller, released by sim_request_free. d, info and m are
 * read-only views of net's network (shared with other requests through the cache). */
typedef struct sim_request {
  ng_api_network_ref net;
  ng_descriptor d;
  ng_network_info info;
  ng_model m;
  long *attacked; /* n_attacked states the attack acts on, in request order */
  size_t n_attacked;
  double *u;  /* d.n attack magnitudes by state, 0 for the states not attacked */
  long *outs; /* n_outs states to report, in request order */
  size_t n_outs;
  double horizon_s, step_s, start_s, end_s;
  size_t nt;             /* sample times: k step_s for k < nt, the last at most horizon_s */
  const char *limit_ptr; /* the member blamed when the time limit passes */
} sim_request;

static void sim_request_free(sim_request *r) {
  ng_api_network_release(&r->net);
  free(r->attacked);
  free(r->u);
  free(r->outs);
}

/* Decodes horizon_s, step_s or samples, and the attack's start_s and end_s into r, with r->nt
 * the number of sample times; false after adding the problems of the members found invalid
 * (every one of a stage before stopping). */
static bool decode_times(ng_problem *p, json_t *request, json_t *attack, sim_request *r) {
  static const char *const attack_keys[] = {"states",  "magnitude", "magnitudes",
                                            "start_s", "end_s",     NULL};
  long long samples = 0;
  r->step_s = 0;
  bool ok = ng_dec_number(p, request, "", "horizon_s", true, DBL_MIN, 1e6, 0, &r->horizon_s);
  ok = ng_dec_number(p, request, "", "step_s", false, DBL_MIN, 1e6, 0, &r->step_s) && ok;
  ok = ng_dec_int(p, request, "", "samples", false, 2, NG_SIMULATE_MAX_SAMPLES, 0, &samples) && ok;
  ok = ng_dec_object(p, attack, "/attack", attack_keys) && ok;
  if (!ok)
    return false;
  ok = ng_dec_number(p, attack, "/attack", "start_s", false, 0, 1e6, 0, &r->start_s);
  ok = ng_dec_number(p, attack, "/attack", "end_s", false, 0, 1e6, r->horizon_s, &r->end_s) && ok;
  if (ok && r->end_s < r->start_s) {
    /* Point at the member given: end_s, or start_s when end_s defaults to the horizon. */
    if (json_object_get(attack, "end_s"))
      ng_problem_add(p, 422, "/attack/end_s", "must not be before start_s (%g), got %g", r->start_s,
                     r->end_s);
    else
      ng_problem_add(p, 422, "/attack/start_s",
                     "must not be after end_s, which defaults to horizon_s (%g), got %g", r->end_s,
                     r->start_s);
    ok = false;
  }
  if (json_object_get(request, "step_s") && json_object_get(request, "samples")) {
    ng_problem_add(p, 422, "/samples", "give step_s or samples, not both");
    ok = false;
  }
  if (json_object_get(attack, "magnitude") && json_object_get(attack, "magnitudes")) {
    ng_problem_add(p, 422, "/attack/magnitudes", "give magnitude or magnitudes, not both");
    ok = false;
  }
  if (!ok)
    return false;
  /* Sample times: 0, step, 2 step, ... up to the horizon, or `samples` points spanning it. */
  if (r->step_s > 0) {
    double intervals = floor(r->horizon_s / r->step_s * (1 + 1e-12));
    if (intervals + 1 > NG_SIMULATE_MAX_SAMPLES) {
      ng_problem_add(p, 422, "/step_s",
                     "horizon_s / step_s gives %.0f samples; at most %d are allowed: use a larger "
                     "step",
                     intervals + 1, NG_SIMULATE_MAX_SAMPLES);
      return false;
    }
    r->nt = (size_t)intervals + 1;
  } else {
    r->nt = samples ? (size_t)samples : NG_SIMULATE_DEFAULT_SAMPLES;
    r->step_s = r->horizon_s / (double)(r->nt - 1);
  }
  r->limit_ptr = json_object_get(request, "samples")  ? "/samples"
                 : json_object_get(request, "step_s") ? "/step_s"
                                                      : "";
  return true;
}

/* Decodes the attacked states and their magnitude (one for all, or one each) of the decoded model
 * r->d into r->attacked and r->u; false after adding a problem. */
static bool decode_attack(ng_problem *p, json_t *attack, sim_request *r) {
  if (!dec_state_list(p, attack, "/attack", "states", true, &r->d, &r->attacked, &r->n_attacked))
    return false;
  r->u = calloc(r->d.n, sizeof *r->u);
  if (!r->u) {
    ng_problem_add(p, 500, "", "out of memory");
    return false;
  }
  json_t *mags = NULL;
  double magnitude = 1;
  if (!ng_dec_number(p, attack, "/attack", "magnitude", false, -NG_SIMULATE_MAX_MAGNITUDE,
                     NG_SIMULATE_MAX_MAGNITUDE, 1, &magnitude) ||
      !ng_dec_array(p, attack, "/attack", "magnitudes", false, r->n_attacked, r->n_attacked, &mags))
    return false;
  for (size_t i = 0; i < r->n_attacked; i++) {
    double v = magnitude;
    if (mags) {
      json_t *e = json_array_get(mags, i);
      char ip[NG_POINTER_MAX];
      ng_ptr_index(ip, sizeof ip, "/attack/magnitudes", i);
      if (!json_is_number(e)) {
        ng_problem_add(p, 400, ip, "expected a number, got %s", ng_json_type_name(e));
        return false;
      }
      v = json_number_value(e);
      if (!(fabs(v) <= NG_SIMULATE_MAX_MAGNITUDE)) {
        ng_problem_add(p, 422, ip, "must be between %g and %g, got %.17g",
                       -NG_SIMULATE_MAX_MAGNITUDE, NG_SIMULATE_MAX_MAGNITUDE, v);
        return false;
      }
    }
    r->u[r->attacked[i]] = v;
  }
  return true;
}

/* Decodes the states to report into r->outs: "outputs" when given (possibly none), else the
 * attacked states; false after adding a problem. */
static bool decode_outputs(ng_problem *p, json_t *request, sim_request *r) {
  if (json_object_get(request, "outputs"))
    return dec_state_list(p, request, "", "outputs", false, &r->d, &r->outs, &r->n_outs);
  r->outs = malloc(r->n_attacked * sizeof *r->outs);
  if (!r->outs) {
    ng_problem_add(p, 500, "", "out of memory");
    return false;
  }
  memcpy(r->outs, r->attacked, r->n_attacked * sizeof *r->outs);
  r->n_outs = r->n_attacked;
  return true;
}

/* Refuses (422) an answer of more than NG_SIMULATE_MAX_VALUES numbers before any is computed,
 * blaming the outputs when they were listed and are the larger factor, else the sampling. */
static bool answer_bounded(ng_problem *p, json_t *request, const sim_request *r) {
  size_t series = 3 + r->n_outs + (r->info.nominal_cost > 0);
  if (r->nt <= NG_SIMULATE_MAX_VALUES / series)
    return true;
  bool outs = json_object_get(request, "outputs") && r->n_outs + 3 > r->nt;
  ng_problem_add_typed(
      p, 422, "limit-exceeded", outs ? "/outputs" : (r->limit_ptr[0] ? r->limit_ptr : "/samples"),
      "the answer would hold %zu samples of %zu series, more than the %d numbers an "
      "answer may hold: ask for fewer samples (or a larger step_s) or fewer outputs",
      r->nt, series, NG_SIMULATE_MAX_VALUES);
  return false;
}

/* Decodes a whole request into r (zeroed by the caller): its members, then the network and its
 * analysis (shared through cache, NULL: none; api/network_cache.h), then the attack and outputs,
 * which name states of the network. False after adding the problems found, with pointers into the
 * request; r is released by sim_request_free either way. */
static bool decode_request(ng_problem *p, json_t *request, ng_cache *cache, sim_request *r) {
  static const char *const allowed[] = {"network", "attack",  "horizon_s", "step_s",
                                        "samples", "outputs", NULL};
  if (!ng_dec_object(p, request, "", allowed))
    return false;
  json_t *network = json_object_get(request, "network");
  if (!network) {
    ng_problem_add(p, 400, "/network", "missing required member \"network\"");
    return false;
  }
  json_t *attack = json_object_get(request, "attack");
  if (!attack) {
    ng_problem_add(p, 400, "/attack", "missing required member \"attack\"");
    return false;
  }
  if (!decode_times(p, request, attack, r) ||
      !ng_api_network_acquire(p, network, "/network", cache, r->info.deadline_s, r->info.limit_ptr,
                              &r->net))
    return false;
  r->d = r->net.net->d;
  r->info = r->net.net->info;
  if (!ng_api_network_analyse(p, &r->net))
    return false;
  r->m = r->net.net->m;
  return decode_attack(p, attack, r) && decode_outputs(p, request, r) &&
         answer_bounded(p, request, r);
}

/* Samples times[k0, k0 + len) (len <= NG_SIMULATE_CHUNK) of r's attack into the series rows
 * (see sample), with t and x as work space (NG_SIMULATE_CHUNK and NG_SIMULATE_CHUNK * r->d.n
 * doubles). False after adding a problem: 422 at /horizon_s when the response or the cost
 * deviation is not finite, else core's error. */
static bool sample_chunk(ng_problem *p, const sim_request *r, size_t k0, size_t len, double *series,
                         double *t, double *x) {
  size_t nt = r->nt, n = r->d.n;
  double *times = series, *cost = series + nt, *cost_abs = series + 2 * nt;
  memcpy(t, times + k0, len * sizeof *t);
  ng_error err;
  ng_error_init(&err);
  int rc = ng_response_sample(&r->m, r->u, r->start_s, r->end_s, t, len, x, &err);
  bool finite = rc == NG_OK;
  for (size_t k = 0; finite && k < len * n; k++)
    finite = isfinite(x[k]);
  if (rc == NG_ENUMERIC || rc == NG_EINVAL || (rc == NG_OK && !finite)) {
    /* With validated inputs this is the response itself overflowing: an unstable model grows
     * like e^(a t) and passes DBL_MAX within the horizon. */
    ng_problem_add(p, 422, "/horizon_s",
                   "the response is not finite within horizon_s = %g s (spectral abscissa %g: "
                   "it grows beyond a double); shorten horizon_s or the attack%s%s",
                   r->horizon_s, r->m.spectral_abscissa, err.message[0] ? ": " : "", err.message);
    return false;
  }
  if (rc != NG_OK) {
    ng_problem_from_error(p, &err, "");
    return false;
  }
  for (size_t k = 0; k < len; k++) {
    const double *xk = x + k * n;
    double c = 0, ca = 0;
    for (size_t i = 0; i < n; i++) {
      c += r->d.states[i].cost_weight * xk[i];
      ca += r->d.states[i].cost_weight * fabs(xk[i]);
    }
    if (!isfinite(ca)) {
      ng_problem_add(p, 422, "/horizon_s",
                     "the cost deviation is not finite at t = %g s (cost weights times the "
                     "response overflow a double); shorten horizon_s or the attack",
                     t[k]);
      return false;
    }
    cost[k0 + k] = c;
    cost_abs[k0 + k] = ca;
    for (size_t o = 0; o < r->n_outs; o++)
      series[(3 + o) * nt + k0 + k] = xk[r->outs[o]];
  }
  return true;
}

/* Samples the attack of r from rest, exactly, at its nt times, chunk by chunk until deadline_s
 * (504, blaming r->limit_ptr, past it). Returns the series, malloc'ed: 3 + r->n_outs rows of nt,
 * the times, the cost deviation, its absolute value, then each output's state; or NULL after
 * adding a problem (422 for too many outputs or a response that overflows, 500 out of memory). */
static double *sample(ng_problem *p, const sim_request *r, double deadline_s,
                      const ng_api_config *cfg) {
  size_t nt = r->nt, rows = 3 + r->n_outs;
  double *series = NULL, *t = NULL, *x = NULL;
  if (nt > SIZE_MAX / sizeof(double) / rows) {
    ng_problem_add(p, 422, "/outputs", "too many outputs");
    goto fail;
  }
  series = malloc(rows * nt * sizeof *series);
  t = malloc(NG_SIMULATE_CHUNK * sizeof *t);
  x = malloc((size_t)NG_SIMULATE_CHUNK * r->d.n * sizeof *x);
  if (!series || !t || !x) {
    ng_problem_add(p, 500, "", "out of memory for %zu samples", nt);
    goto fail;
  }
  for (size_t k = 0; k < nt; k++)
    series[k] = fmin((double)k * r->step_s, r->horizon_s);
  for (size_t k0 = 0; k0 <= nt; k0 += NG_SIMULATE_CHUNK) {
    ng_progress_report(NG_PHASE_SAMPLE, k0 < nt ? k0 : nt, nt);
    if (ng_deadline_passed(deadline_s)) {
      ng_problem_add(p, 504, r->limit_ptr,
                     "the simulation passed the server's time limit of %g s after %zu of %zu "
                     "samples; ask for fewer samples (or a larger step_s) or fewer states",
                     cfg->max_time_limit_s, k0 < nt ? k0 : nt, nt);
      goto fail;
    }
    if (k0 == nt)
      break; /* the last check covers the time before encoding */
    size_t len = nt - k0 < NG_SIMULATE_CHUNK ? nt - k0 : NG_SIMULATE_CHUNK;
    if (!sample_chunk(p, r, k0, len, series, t, x))
      goto fail;
  }
  free(t);
  free(x);
  return series;
fail:
  free(series);
  free(t);
  free(x);
  return NULL;
}

/* Encodes the series of sample into {times_s, cost_deviation, cost_deviation_abs,
 * [cost_deviation_percent, nominal_cost], states: [{name, values}]} (new reference); NULL after
 * adding a problem: 422 at the network's nominal_cost when the percentages overflow, 500 out of
 * memory. */
static json_t *encode_answer(ng_problem *p, const sim_request *r, const double *series) {
  size_t nt = r->nt;
  const double *times = series, *cost = series + nt, *cost_abs = series + 2 * nt;
  double *pct = NULL;
  json_t *body = json_object();
  bool enc = body && put_series(body, "times_s", times, nt) &&
             put_series(body, "cost_deviation", cost, nt) &&
             put_series(body, "cost_deviation_abs", cost_abs, nt);
  if (enc && r->info.nominal_cost > 0) {
    pct = malloc(nt * sizeof *pct);
    enc = pct != NULL;
    bool pct_finite = true;
    for (size_t k = 0; enc && k < nt; k++) {
      pct[k] = 100 * cost[k] / r->info.nominal_cost;
      pct_finite = pct_finite && isfinite(pct[k]);
    }
    if (enc && !pct_finite) {
      char np[NG_POINTER_MAX + 16];
      ng_ptr_key(np, sizeof np, r->info.source, "nominal_cost");
      ng_problem_add(p, 422, np,
                     "the cost deviation in percent of nominal_cost (%g) overflows a double; "
                     "give a larger nominal_cost",
                     r->info.nominal_cost);
      goto fail;
    }
    enc = enc && put_series(body, "cost_deviation_percent", pct, nt) &&
          json_object_set_new(body, "nominal_cost", json_real(r->info.nominal_cost)) == 0;
  }
  json_t *states = enc ? json_array() : NULL;
  enc = enc && states && json_object_set_new(body, "states", states) == 0;
  for (size_t o = 0; enc && o < r->n_outs; o++) {
    json_t *e = json_pack("{s:s}", "name", r->d.states[r->outs[o]].name);
    if (e && !put_series(e, "values", series + (3 + o) * nt, nt)) {
      json_decref(e);
      e = NULL;
    }
    enc = e && json_array_append_new(states, e) == 0;
  }
  if (!enc) {
    ng_problem_add(p, 500, "", "out of memory encoding %zu samples", nt);
    goto fail;
  }
  free(pct);
  return body;
fail:
  free(pct);
  json_decref(body);
  return NULL;
}

/* Answers the series of sample as a stream (api/simulate_stream.h) in *stream, taking *series
 * over (NULL after); false after adding a problem: the same 422 as encode_answer when the
 * percentages overflow, 500 out of memory. */
static bool stream_answer(ng_problem *p, const sim_request *r, double **series,
                          ng_api_response *out, ng_api_stream **stream) {
  size_t nt = r->nt;
  double nominal = r->info.nominal_cost;
  for (size_t k = 0; nominal > 0 && k < nt; k++)
    if (!isfinite(100 * (*series)[nt + k] / nominal)) {
      char np[NG_POINTER_MAX + 16];
      ng_ptr_key(np, sizeof np, r->info.source, "nominal_cost");
      ng_problem_add(p, 422, np,
                     "the cost deviation in percent of nominal_cost (%g) overflows a double; "
                     "give a larger nominal_cost",
                     nominal);
      return false;
    }
  const char **names = calloc(r->n_outs ? r->n_outs : 1, sizeof *names);
  if (!names) {
    ng_problem_add(p, 500, "", "out of memory encoding %zu samples", nt);
    return false;
  }
  for (size_t o = 0; o < r->n_outs; o++)
    names[o] = r->d.states[r->outs[o]].name;
  ng_api_stream *s = ng_simulate_stream_new(*series, nt, r->n_outs, names, nominal);
  *series = NULL;
  free(names);
  if (!s) {
    ng_problem_add(p, 500, "", "out of memory encoding %zu samples", nt);
    return false;
  }
  out->status = 200;
  out->problem = false;
  out->body = NULL;
  *stream = s;
  return true;
}

void ng_api_simulate(json_t *request, const ng_api_config *cfg, ng_api_response *out) {
  /* A simulation has no time limit of its own: the server's cap on any request bounds it,
   * checked between chunks of samples (1024 samples of 60 states take about 20 ms). */
  double deadline_s = ng_api_deadline(cfg, cfg->max_time_limit_s);
  ng_problem p;
  ng_problem_init(&p);
  sim_request r;
  memset(&r, 0, sizeof r);
  r.info.deadline_s = deadline_s;
  double *series = NULL;
  json_t *body = NULL;
  if (!decode_request(&p, request, cfg->cache, &r))
    goto fail;
  series = sample(&p, &r, deadline_s, cfg);
  if (!series)
    goto fail;
  if (cfg->stream) {
    if (!stream_answer(&p, &r, &series, out, cfg->stream))
      goto fail;
    ng_problem_clear(&p);
    sim_request_free(&r);
    return;
  }
  body = encode_answer(&p, &r, series);
  if (!body)
    goto fail;
  out->status = 200;
  out->problem = false;
  out->body = body;
  ng_problem_clear(&p);
  free(series);
  sim_request_free(&r);
  return;
fail:
  ng_problem_respond(&p, out);
  free(series);
  sim_request_free(&r);
}
