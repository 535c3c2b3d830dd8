/* simulate.c: POST /v1/simulate, time series of an attack without detection (paper Fig. 2). */
#include "api/simulate.h"

#include <float.h>
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "api/model_json.h"
#include "api/problem.h"
#include "base/clock.h"
#include "model/model.h"
#include "model/response.h"

/* Most time samples one request may ask for. */
#define NG_SIMULATE_MAX_SAMPLES 100000
/* Samples when neither step_s nor samples is given. */
#define NG_SIMULATE_DEFAULT_SAMPLES 501
/* Largest |attack magnitude|, as for game.attack_magnitude of /v1/solve. */
#define NG_SIMULATE_MAX_MAGNITUDE 1e12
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

/* Answers {times_s, cost_deviation, cost_deviation_abs, [cost_deviation_percent], states:
 * [{name, values}]} for the attack u on [start_s, end_s) from rest, sampled exactly (matrix
 * exponentials: no time-stepping error). */
void ng_api_simulate(json_t *request, const ng_api_config *cfg, ng_api_response *out) {
  static const char *const allowed[] = {"network", "attack",  "horizon_s", "step_s",
                                        "samples", "outputs", NULL};
  static const char *const attack_keys[] = {"states",  "magnitude", "magnitudes",
                                            "start_s", "end_s",     NULL};
  /* A simulation has no time limit of its own: the server's cap on any request bounds it,
   * checked between chunks of samples (1024 samples of 60 states take about 20 ms). */
  double deadline_s = ng_clock_s() + cfg->max_time_limit_s;
  ng_problem p;
  ng_problem_init(&p);
  ng_descriptor d;
  memset(&d, 0, sizeof d);
  ng_network_info info;
  memset(&info, 0, sizeof info);
  ng_model m;
  memset(&m, 0, sizeof m);
  long *att = NULL, *outs = NULL;
  size_t n_att = 0, n_outs = 0;
  double *u = NULL, *t = NULL, *x = NULL, *series = NULL;
  json_t *body = NULL;

  if (!ng_dec_object(&p, request, "", allowed))
    goto fail;
  json_t *network = json_object_get(request, "network");
  if (!network) {
    ng_problem_add(&p, 400, "/network", "missing required member \"network\"");
    goto fail;
  }
  json_t *attack = json_object_get(request, "attack");
  if (!attack) {
    ng_problem_add(&p, 400, "/attack", "missing required member \"attack\"");
    goto fail;
  }
  double horizon_s, step_s = 0, start_s, end_s;
  long long samples = 0;
  bool ok = ng_dec_number(&p, request, "", "horizon_s", true, DBL_MIN, 1e6, 0, &horizon_s);
  ok = ng_dec_number(&p, request, "", "step_s", false, DBL_MIN, 1e6, 0, &step_s) && ok;
  ok = ng_dec_int(&p, request, "", "samples", false, 2, NG_SIMULATE_MAX_SAMPLES, 0, &samples) && ok;
  ok = ng_dec_object(&p, attack, "/attack", attack_keys) && ok;
  if (!ok)
    goto fail;
  ok = ng_dec_number(&p, attack, "/attack", "start_s", false, 0, 1e6, 0, &start_s);
  ok = ng_dec_number(&p, attack, "/attack", "end_s", false, 0, 1e6, horizon_s, &end_s) && ok;
  if (ok && end_s < start_s) {
    /* Point at the member given: end_s, or start_s when end_s defaults to the horizon. */
    if (json_object_get(attack, "end_s"))
      ng_problem_add(&p, 422, "/attack/end_s", "must not be before start_s (%g), got %g", start_s,
                     end_s);
    else
      ng_problem_add(&p, 422, "/attack/start_s",
                     "must not be after end_s, which defaults to horizon_s (%g), got %g", end_s,
                     start_s);
    ok = false;
  }
  if (json_object_get(request, "step_s") && json_object_get(request, "samples")) {
    ng_problem_add(&p, 422, "/samples", "give step_s or samples, not both");
    ok = false;
  }
  if (json_object_get(attack, "magnitude") && json_object_get(attack, "magnitudes")) {
    ng_problem_add(&p, 422, "/attack/magnitudes", "give magnitude or magnitudes, not both");
    ok = false;
  }
  if (!ok)
    goto fail;

  /* Sample times: 0, step, 2 step, ... up to the horizon, or `samples` points spanning it. */
  size_t nt;
  if (step_s > 0) {
    double intervals = floor(horizon_s / step_s * (1 + 1e-12));
    if (intervals + 1 > NG_SIMULATE_MAX_SAMPLES) {
      ng_problem_add(&p, 422, "/step_s",
                     "horizon_s / step_s gives %.0f samples; at most %d are allowed: use a larger "
                     "step",
                     intervals + 1, NG_SIMULATE_MAX_SAMPLES);
      goto fail;
    }
    nt = (size_t)intervals + 1;
  } else {
    nt = samples ? (size_t)samples : NG_SIMULATE_DEFAULT_SAMPLES;
    step_s = horizon_s / (double)(nt - 1);
  }

  if (!ng_api_decode_network(&p, network, "/network", &d, &info))
    goto fail;
  if (!ng_api_analyse_network(&p, &d, &info, &m))
    goto fail;
  size_t n = d.n;
  if (!dec_state_list(&p, attack, "/attack", "states", true, &d, &att, &n_att))
    goto fail;
  u = calloc(n, sizeof *u);
  if (!u) {
    ng_problem_add(&p, 500, "", "out of memory");
    goto fail;
  }
  json_t *mags = NULL;
  double magnitude = 1;
  if (!ng_dec_number(&p, attack, "/attack", "magnitude", false, -NG_SIMULATE_MAX_MAGNITUDE,
                     NG_SIMULATE_MAX_MAGNITUDE, 1, &magnitude) ||
      !ng_dec_array(&p, attack, "/attack", "magnitudes", false, n_att, n_att, &mags))
    goto fail;
  for (size_t i = 0; i < n_att; i++) {
    double v = magnitude;
    if (mags) {
      json_t *e = json_array_get(mags, i);
      char ip[NG_POINTER_MAX];
      ng_ptr_index(ip, sizeof ip, "/attack/magnitudes", i);
      if (!json_is_number(e)) {
        ng_problem_add(&p, 400, ip, "expected a number, got %s", ng_json_type_name(e));
        goto fail;
      }
      v = json_number_value(e);
      if (!(fabs(v) <= NG_SIMULATE_MAX_MAGNITUDE)) {
        ng_problem_add(&p, 422, ip, "must be between %g and %g, got %.17g",
                       -NG_SIMULATE_MAX_MAGNITUDE, NG_SIMULATE_MAX_MAGNITUDE, v);
        goto fail;
      }
    }
    u[att[i]] = v;
  }
  if (json_object_get(request, "outputs")) {
    if (!dec_state_list(&p, request, "", "outputs", false, &d, &outs, &n_outs))
      goto fail;
  } else {
    outs = malloc(n_att * sizeof *outs);
    if (!outs) {
      ng_problem_add(&p, 500, "", "out of memory");
      goto fail;
    }
    memcpy(outs, att, n_att * sizeof *outs);
    n_outs = n_att;
  }

  /* series: nt times, cost, abs cost, then one row per output */
  size_t rows = 3 + n_outs;
  if (nt > SIZE_MAX / sizeof(double) / rows) {
    ng_problem_add(&p, 422, "/outputs", "too many outputs");
    goto fail;
  }
  series = malloc(rows * nt * sizeof *series);
  t = malloc(NG_SIMULATE_CHUNK * sizeof *t);
  x = malloc((size_t)NG_SIMULATE_CHUNK * n * sizeof *x);
  if (!series || !t || !x) {
    ng_problem_add(&p, 500, "", "out of memory for %zu samples", nt);
    goto fail;
  }
  double *times = series, *cost = series + nt, *cost_abs = series + 2 * nt;
  for (size_t k = 0; k < nt; k++)
    times[k] = fmin((double)k * step_s, horizon_s);
  for (size_t k0 = 0; k0 <= nt; k0 += NG_SIMULATE_CHUNK) {
    if (ng_clock_s() > deadline_s) {
      ng_problem_add(&p, 504,
                     json_object_get(request, "samples")  ? "/samples"
                     : json_object_get(request, "step_s") ? "/step_s"
                                                          : "",
                     "the simulation passed the server's time limit of %g s after %zu of %zu "
                     "samples; ask for fewer samples (or a larger step_s) or fewer states",
                     cfg->max_time_limit_s, k0 < nt ? k0 : nt, nt);
      goto fail;
    }
    if (k0 == nt)
      break; /* the last check covers the time before encoding */
    size_t len = nt - k0 < NG_SIMULATE_CHUNK ? nt - k0 : NG_SIMULATE_CHUNK;
    memcpy(t, times + k0, len * sizeof *t);
    ng_error err;
    ng_error_init(&err);
    int rc = ng_response_sample(&m, u, start_s, end_s, t, len, x, &err);
    bool finite = rc == NG_OK;
    for (size_t k = 0; finite && k < len * n; k++)
      finite = isfinite(x[k]);
    if (rc == NG_ENUMERIC || rc == NG_EINVAL || (rc == NG_OK && !finite)) {
      /* With validated inputs this is the response itself overflowing: an unstable model grows
       * like e^(a t) and passes DBL_MAX within the horizon. */
      ng_problem_add(&p, 422, "/horizon_s",
                     "the response is not finite within horizon_s = %g s (spectral abscissa %g: "
                     "it grows beyond a double); shorten horizon_s or the attack%s%s",
                     horizon_s, m.spectral_abscissa, err.message[0] ? ": " : "", err.message);
      goto fail;
    }
    if (rc != NG_OK) {
      ng_problem_from_error(&p, &err, "");
      goto fail;
    }
    for (size_t k = 0; k < len; k++) {
      const double *xk = x + k * n;
      double c = 0, ca = 0;
      for (size_t i = 0; i < n; i++) {
        c += d.states[i].cost_weight * xk[i];
        ca += d.states[i].cost_weight * fabs(xk[i]);
      }
      if (!isfinite(ca)) {
        ng_problem_add(&p, 422, "/horizon_s",
                       "the cost deviation is not finite at t = %g s (cost weights times the "
                       "response overflow a double); shorten horizon_s or the attack",
                       t[k]);
        goto fail;
      }
      cost[k0 + k] = c;
      cost_abs[k0 + k] = ca;
      for (size_t o = 0; o < n_outs; o++)
        series[(3 + o) * nt + k0 + k] = xk[outs[o]];
    }
  }

  body = json_object();
  bool enc = body && put_series(body, "times_s", times, nt) &&
             put_series(body, "cost_deviation", cost, nt) &&
             put_series(body, "cost_deviation_abs", cost_abs, nt);
  if (enc && info.nominal_cost > 0) {
    double *pct = malloc(nt * sizeof *pct);
    enc = pct != NULL;
    bool pct_finite = true;
    for (size_t k = 0; enc && k < nt; k++) {
      pct[k] = 100 * cost[k] / info.nominal_cost;
      pct_finite = pct_finite && isfinite(pct[k]);
    }
    if (enc && !pct_finite) {
      char np[NG_POINTER_MAX + 16];
      ng_ptr_key(np, sizeof np, info.source, "nominal_cost");
      ng_problem_add(&p, 422, np,
                     "the cost deviation in percent of nominal_cost (%g) overflows a double; "
                     "give a larger nominal_cost",
                     info.nominal_cost);
      free(pct);
      goto fail;
    }
    enc = enc && put_series(body, "cost_deviation_percent", pct, nt) &&
          json_object_set_new(body, "nominal_cost", json_real(info.nominal_cost)) == 0;
    free(pct);
  }
  json_t *states = enc ? json_array() : NULL;
  enc = enc && states && json_object_set_new(body, "states", states) == 0;
  for (size_t o = 0; enc && o < n_outs; o++) {
    json_t *e = json_pack("{s:s}", "name", d.states[outs[o]].name);
    if (e && !put_series(e, "values", series + (3 + o) * nt, nt)) {
      json_decref(e);
      e = NULL;
    }
    enc = e && json_array_append_new(states, e) == 0;
  }
  if (!enc) {
    ng_problem_add(&p, 500, "", "out of memory encoding %zu samples", nt);
    goto fail;
  }
  out->status = 200;
  out->problem = false;
  out->body = body;
  body = NULL;
  goto done;
fail:
  ng_problem_respond(&p, out);
done:
  json_decref(body);
  ng_model_free(&m);
  ng_descriptor_free(&d);
  json_decref(info.diagnostics);
  free(att);
  free(outs);
  free(u);
  free(t);
  free(x);
  free(series);
}
