/* model_json.c: the request's "network" (descriptor, components or example) to a model, and back.
 */
#include "api/model_json.h"

#include <float.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>

#include "api/components.h"
#include "api/examples.h"
#include "api/import.h"
#include "base/clock.h"
#include "base/progress.h"
#include "model/stability.h"

/* A JSON number, or null for a non-finite x (JSON has no infinities). */
static json_t *num(double x) {
  return isfinite(x) ? json_real(x) : json_null();
}

/* Reads a[i] as a finite number into *out; 400 on a wrong type, 422 when not finite. */
static bool dec_entry(ng_problem *p, json_t *a, size_t i, const char *ptr, double *out) {
  char ep[NG_POINTER_MAX + 32];
  ng_ptr_index(ep, sizeof ep, ptr, i);
  json_t *v = json_array_get(a, i);
  if (!json_is_number(v)) {
    ng_problem_add(p, 400, ep, "expected a number, got %s", ng_json_type_name(v));
    return false;
  }
  *out = json_number_value(v);
  if (!isfinite(*out)) {
    ng_problem_add(p, 422, ep, "must be a finite number");
    return false;
  }
  return true;
}

/* Decodes one {name, subsystem, infrastructure, cost_weight, attackable} into d->states[i] and
 * the subsystem table (new subsystem names are appended in order of first appearance). *attackable
 * is -1 when not given (the default depends on E). */
static bool dec_state(ng_problem *p, json_t *s, const char *sp, ng_descriptor *d, size_t i,
                      int *attackable) {
  static const char *const allowed[] = {"name",        "subsystem",  "infrastructure",
                                        "cost_weight", "attackable", NULL};
  static const char *const infras[] = {"power", "gas", "water", NULL};
  if (!ng_dec_object(p, s, sp, allowed))
    return false;
  const char *name = NULL, *sub = NULL;
  int infra = 0;
  double w = 0;
  bool ok = ng_dec_string(p, s, sp, "name", true, NULL, &name);
  ok = ng_dec_string(p, s, sp, "subsystem", true, NULL, &sub) && ok;
  ok = ng_dec_enum(p, s, sp, "infrastructure", true, infras, 0, &infra) && ok;
  ok = ng_dec_number(p, s, sp, "cost_weight", false, -NG_API_MAX_COST_WEIGHT,
                     NG_API_MAX_COST_WEIGHT, 0, &w) &&
       ok;
  *attackable = -1;
  if (json_object_get(s, "attackable")) {
    bool a = false;
    ok = ng_dec_bool(p, s, sp, "attackable", false, false, &a) && ok;
    *attackable = a ? 1 : 0;
  }
  char mp[NG_POINTER_MAX + 64];
  if (name && (name[0] == '\0' || strlen(name) >= NG_NAME_MAX)) {
    ng_ptr_key(mp, sizeof mp, sp, "name");
    ng_problem_add(p, 422, mp, "a state name must have 1 to %d characters", NG_NAME_MAX - 1);
    ok = false;
  }
  if (sub && (sub[0] == '\0' || strlen(sub) >= NG_NAME_MAX)) {
    ng_ptr_key(mp, sizeof mp, sp, "subsystem");
    ng_problem_add(p, 422, mp, "a subsystem name must have 1 to %d characters", NG_NAME_MAX - 1);
    ok = false;
  }
  if (!ok)
    return false;
  for (size_t k = 0; k < i; k++)
    if (strcmp(d->states[k].name, name) == 0) {
      ng_ptr_key(mp, sizeof mp, sp, "name");
      ng_problem_add(p, 422, mp, "duplicate state name \"%s\" (also state %zu)", name, k);
      return false;
    }
  ng_state *st = &d->states[i];
  snprintf(st->name, sizeof st->name, "%s", name);
  st->infra = (ng_infra)infra;
  st->cost_weight = w;
  size_t k = 0;
  while (k < d->n_subsystems && strcmp(d->subsystems[k].name, sub) != 0)
    k++;
  if (k == d->n_subsystems) {
    snprintf(d->subsystems[k].name, sizeof d->subsystems[k].name, "%s", sub);
    d->subsystems[k].infra = (ng_infra)infra;
    d->n_subsystems++;
  }
  st->subsystem = k;
  return true;
}

/* Decodes a descriptor object {states, E, A} at ptr into out (allocated here). */
static bool dec_descriptor(ng_problem *p, json_t *obj, const char *ptr, ng_descriptor *out) {
  static const char *const allowed[] = {"states", "E", "A", NULL};
  if (!ng_dec_object(p, obj, ptr, allowed))
    return false;
  json_t *states, *E, *A;
  bool ok = ng_dec_array(p, obj, ptr, "states", true, 1, NG_API_MAX_STATES, &states);
  ok = ng_dec_array(p, obj, ptr, "E", true, 0, SIZE_MAX, &E) && ok;
  ok = ng_dec_array(p, obj, ptr, "A", true, 0, SIZE_MAX, &A) && ok;
  if (!ok)
    return false;
  size_t n = json_array_size(states);
  char ap[NG_POINTER_MAX + 16], ep[NG_POINTER_MAX + 16], sp[NG_POINTER_MAX + 16];
  char rp[NG_POINTER_MAX + 32];
  ng_ptr_key(ap, sizeof ap, ptr, "A");
  ng_ptr_key(ep, sizeof ep, ptr, "E");
  ng_ptr_key(sp, sizeof sp, ptr, "states");
  /* Sizes first: they decide whether the entries can be read at all. */
  if (json_array_size(A) != n) {
    ng_problem_add(p, 422, ap, "A must have %zu rows (one per state), got %zu", n,
                   json_array_size(A));
    ok = false;
  }
  for (size_t i = 0; i < json_array_size(A) && i < n; i++) {
    json_t *row = json_array_get(A, i);
    ng_ptr_index(rp, sizeof rp, ap, i);
    if (!json_is_array(row)) {
      ng_problem_add(p, 400, rp, "expected an array (a row of A), got %s", ng_json_type_name(row));
      ok = false;
    } else if (json_array_size(row) != n) {
      ng_problem_add(p, 422, rp, "row %zu of A must have %zu entries, got %zu", i, n,
                     json_array_size(row));
      ok = false;
    }
  }
  if (json_array_size(E) != n) {
    ng_problem_add(p, 422, ep, "E must have %zu entries (the diagonal, one per state), got %zu", n,
                   json_array_size(E));
    ok = false;
  }
  if (!ok)
    return false;
  ng_error err;
  ng_error_init(&err);
  if (ng_descriptor_alloc(out, n, n, &err) != NG_OK) {
    ng_problem_from_error(p, &err, ptr);
    return false;
  }
  out->n_subsystems = 0;
  /* every entry of E and A is checked, so that all bad entries are reported at once; then A's
   * non-zero entries are stored row by row (16 bytes each, nothing for a zero) */
  size_t nnz = 0;
  for (size_t i = 0; i < n; i++) {
    ok = dec_entry(p, E, i, ep, &out->E[i]) && ok;
    ng_ptr_index(rp, sizeof rp, ap, i);
    json_t *row = json_array_get(A, i);
    for (size_t j = 0; j < n; j++) {
      double v = 0.0;
      ok = dec_entry(p, row, j, rp, &v) && ok;
      nnz += v != 0.0;
    }
  }
  if (!ok)
    goto fail;
  if (ng_descriptor_reserve_A(out, nnz, &err) != NG_OK) {
    ng_problem_from_error(p, &err, ptr);
    goto fail;
  }
  for (size_t i = 0; i < n; i++) {
    json_t *row = json_array_get(A, i);
    for (size_t j = 0; j < n; j++) {
      double v = json_number_value(json_array_get(row, j));
      if (v != 0.0)
        ng_descriptor_push_A(out, i, j, v);
    }
  }
  ng_descriptor_finish_A(out);
  for (size_t i = 0; i < n; i++) {
    char stp[NG_POINTER_MAX + 32];
    ng_ptr_index(stp, sizeof stp, sp, i);
    int attackable;
    if (!dec_state(p, json_array_get(states, i), stp, out, i, &attackable))
      goto fail;
    out->states[i].attackable = attackable < 0 ? out->E[i] != 0.0 : attackable == 1;
  }
  if (ng_descriptor_validate(out, &err) != NG_OK) {
    ng_problem_from_error(p, &err, ptr);
    goto fail;
  }
  return true;
fail:
  ng_descriptor_free(out);
  return false;
}

/* False after adding a 504 at info->limit_ptr when info's deadline has passed before doing what
 * step names. */
static bool deadline_holds(ng_problem *p, const ng_network_info *info, const char *step) {
  if (info->deadline_s <= 0 || ng_clock_s() <= info->deadline_s)
    return true;
  ng_problem_add(p, 504, info->limit_ptr ? info->limit_ptr : "",
                 "the request's time limit passed before %s; give a larger time limit (the "
                 "server's maximum bounds it) or a smaller network",
                 step);
  return false;
}

/* An import object at ptr translated and assembled into out (info gets its nominal cost and the
 * assembly's diagnostics). */
static bool decode_import(ng_problem *p, json_t *obj, const char *ptr, ng_descriptor *out,
                          ng_network_info *info) {
  ng_import im;
  bool ok = ng_api_import_decode(p, obj, ptr, info->deadline_s, &im) &&
            deadline_holds(p, info, "assembling the imported network") &&
            ng_api_assemble_components(p, &im.net, ptr, out, &info->diagnostics);
  info->nominal_cost = im.net.nominal_cost;
  ng_import_free(&im);
  return ok;
}

bool ng_api_decode_network(ng_problem *p, json_t *network, const char *ptr, ng_descriptor *out,
                           ng_network_info *info) {
  static const char *const allowed[] = {"descriptor", "components", "example", "import", NULL};
  memset(out, 0, sizeof *out);
  info->nominal_cost = 0;
  info->diagnostics = NULL;
  info->source[0] = '\0';
  info->from_descriptor = false;
  if (!ng_dec_object(p, network, ptr, allowed))
    return false;
  int given = 0;
  for (int i = 0; allowed[i]; i++)
    given += json_object_get(network, allowed[i]) != NULL;
  if (given != 1) {
    ng_problem_add(p, 400, ptr,
                   "give exactly one of \"descriptor\", \"components\", \"example\" or "
                   "\"import\" (got %d)",
                   given);
    return false;
  }
  json_t *v;
  if ((v = json_object_get(network, "descriptor"))) {
    ng_ptr_key(info->source, sizeof info->source, ptr, "descriptor");
    info->from_descriptor = true;
    return dec_descriptor(p, v, info->source, out);
  }
  if ((v = json_object_get(network, "components"))) {
    ng_ptr_key(info->source, sizeof info->source, ptr, "components");
    return ng_api_decode_components(p, v, info->source, out, &info->diagnostics,
                                    &info->nominal_cost);
  }
  if ((v = json_object_get(network, "import"))) {
    ng_ptr_key(info->source, sizeof info->source, ptr, "import");
    return decode_import(p, v, info->source, out, info);
  }
  const char *name;
  if (!ng_dec_string(p, network, ptr, "example", true, NULL, &name))
    return false;
  ng_ptr_key(info->source, sizeof info->source, ptr, "example");
  json_t *example = ng_api_example_network(name);
  if (!example) {
    ng_problem_add(p, 422, info->source, "unknown example \"%s\" (GET /v1/examples lists them)",
                   name);
    return false;
  }
  /* ng_api_decode_components leaves out empty when it fails */
  json_t *comp = json_object_get(example, "components");
  json_t *imp = json_object_get(example, "import");
  bool ok = false;
  if (comp)
    ok = ng_api_decode_components(p, comp, info->source, out, &info->diagnostics,
                                  &info->nominal_cost);
  else if (imp)
    ok = decode_import(p, imp, info->source, out, info);
  else
    ng_problem_add(p, 500, info->source, "example \"%s\" has no components", name);
  json_decref(example);
  return ok;
}

bool ng_api_analyse_network(ng_problem *p, const ng_descriptor *d, const ng_network_info *info,
                            ng_model *m) {
  if (info->deadline_s > 0) {
    double left_s = info->deadline_s - ng_clock_s();
    /* An analysis that cannot fit is refused as such (422, how long it would take) even when the
     * deadline has passed already; one that would fit gets the 504 of the passed deadline. */
    if (!(left_s > 0.0) && ng_model_analysis_estimate_s(d) <= NG_API_ANALYSIS_ALWAYS_S) {
      memset(m, 0, sizeof *m);
      ng_problem_add(p, 504, info->limit_ptr ? info->limit_ptr : "",
                     "the request's time limit passed before the analysis of its %zu states; give "
                     "a larger time limit or a smaller network",
                     d->n);
      return false;
    }
    return ng_api_analyse_network_within(p, d, info, left_s > 1e-9 ? left_s : 1e-9, m);
  }
  return ng_api_analyse_network_within(p, d, info, NG_API_ANALYSIS_BUDGET_S, m);
}

bool ng_api_analyse_network_within(ng_problem *p, const ng_descriptor *d,
                                   const ng_network_info *info, double budget_s, ng_model *m) {
  memset(m, 0, sizeof *m);
  double need = ng_model_analysis_estimate_s(d);
  /* an analysis estimated under NG_API_ANALYSIS_ALWAYS_S always runs: the deadline checks after
   * it catch it, and the estimate's own error is larger than such a budget */
  if (budget_s > 0.0 && need > budget_s && need > NG_API_ANALYSIS_ALWAYS_S) {
    ng_problem_add_typed(p, 422, "limit-exceeded", info->limit_ptr ? info->limit_ptr : info->source,
                         "the analysis of this model (%zu states) would take about %.2g s "
                         "(estimated), more than the %.3g s its request has left; it cannot be "
                         "interrupted, so it is not started: give a larger time limit (up to the "
                         "server's --max-time-limit), a smaller network, or run it as a job "
                         "(POST /v1/jobs, limited by --max-job-time)",
                         d->n, need, budget_s);
    return false;
  }
  ng_error err;
  ng_error_init(&err);
  /* The first check of every pipeline: a request only being validated stops here. */
  if (ng_progress_cancelled()) {
    memset(m, 0, sizeof *m);
    ng_problem_add(p, 504, "", "the work was stopped before the model's analysis");
    return false;
  }
  ng_progress_report(NG_PHASE_ANALYSIS, 0, 1);
  if (ng_model_init(m, d, &err) == NG_OK) {
    ng_progress_report(NG_PHASE_ANALYSIS, 1, 1);
    return true;
  }
  if (!info->from_descriptor)
    err.pointer[0] = '\0';
  ng_problem_from_error(p, &err, info->source);
  return false;
}

long ng_api_state_index(const ng_descriptor *d, const char *name) {
  for (size_t i = 0; i < d->n; i++)
    if (strcmp(d->states[i].name, name) == 0)
      return (long)i;
  return -1;
}

/* {n, rows, cols, values} of the non-zero entries of the n x n matrix A in row order (or, with
 * A NULL, of the diagonal matrix whose diagonal is the vector D). New reference or NULL. */
static json_t *triplets(const ng_sparse *A, const double *D, size_t n) {
  json_t *rows = json_array(), *cols = json_array(), *vals = json_array();
  bool ok = rows && cols && vals;
  for (size_t i = 0; ok && i < n; i++) {
    size_t lo = A ? A->rowptr[i] : 0, hi = A ? A->rowptr[i + 1] : 1;
    for (size_t k = lo; ok && k < hi; k++) {
      size_t j = A ? A->col[k] : i;
      double v = A ? A->val[k] : D[i];
      if (v != 0.0)
        ok = json_array_append_new(rows, json_integer((json_int_t)i)) == 0 &&
             json_array_append_new(cols, json_integer((json_int_t)j)) == 0 &&
             json_array_append_new(vals, num(v)) == 0;
    }
  }
  json_t *out = ok ? json_pack("{s:I, s:o, s:o, s:o}", "n", (json_int_t)n, "rows", rows, "cols",
                               cols, "values", vals)
                   : NULL;
  if (!out) {
    json_decref(rows);
    json_decref(cols);
    json_decref(vals);
  }
  return out;
}

json_t *ng_api_encode_descriptor(const ng_descriptor *d) {
  return ng_api_encode_descriptor_as(d, false);
}

json_t *ng_api_encode_descriptor_as(const ng_descriptor *d, bool sparse) {
  json_t *states = json_array(), *E = sparse ? NULL : json_array(),
         *A = sparse ? NULL : json_array();
  json_t *out = json_object();
  bool ok = states && (sparse || (E && A)) && out;
  for (size_t i = 0; ok && i < d->n; i++) {
    const ng_state *s = &d->states[i];
    const char *sub = s->subsystem < d->n_subsystems ? d->subsystems[s->subsystem].name : "";
    ok = json_array_append_new(
             states, json_pack("{s:s, s:s, s:s, s:o, s:b}", "name", s->name, "subsystem", sub,
                               "infrastructure", ng_infra_name(s->infra), "cost_weight",
                               num(s->cost_weight), "attackable", s->attackable)) == 0;
    if (sparse)
      continue;
    ok = ok && json_array_append_new(E, num(d->E[i])) == 0;
    json_t *row = json_array();
    size_t k = d->A.rowptr[i], end = d->A.rowptr[i + 1];
    for (size_t j = 0; row && j < d->n; j++) {
      double v = k < end && d->A.col[k] == j ? d->A.val[k++] : 0.0;
      if (json_array_append_new(row, num(v)) != 0) {
        json_decref(row);
        row = NULL;
      }
    }
    ok = ok && row && json_array_append_new(A, row) == 0;
  }
  if (ok && sparse) {
    E = triplets(NULL, d->E, d->n);
    A = triplets(&d->A, NULL, d->n);
    ok = E && A;
  }
  if (!ok) {
    json_decref(states);
    json_decref(E);
    json_decref(A);
    json_decref(out);
    return NULL;
  }
  /* json_object_set_new steals its value also on failure. */
  if (json_object_set_new(out, "states", states) == 0 && json_object_set_new(out, "E", E) == 0 &&
      json_object_set_new(out, "A", A) == 0)
    return out;
  json_decref(out);
  return NULL;
}

/* What the damage of a marginal model means, stated with its modes. */
static const char *const marginal_note =
    "marginal: some mode neither decays nor grows (an exact zero eigenvalue, as in a grid "
    "without a tie, or an undamped oscillation), so a constant attack on a state it moves is "
    "never restored: that state drifts (or keeps oscillating) until the attack is detected, and "
    "the damage grows with the detection time (about quadratically for a drift) instead of "
    "settling. Damages stay finite over any window and the game is solved as usual; the value "
    "depends on window_s more strongly than for a stable model.";

/* [{real, imag, states: [names]}] of the marginal modes of st. New reference or NULL. */
static json_t *encode_modes(const ng_model *m, const ng_stability *st) {
  json_t *modes = json_array();
  for (size_t k = 0; modes && k < st->n_modes; k++) {
    const ng_marginal_mode *mode = &st->modes[k];
    json_t *names = json_array();
    for (size_t i = 0; names && i < mode->n_states; i++)
      if (json_array_append_new(names, json_string(m->d->states[mode->states[i]].name)) != 0) {
        json_decref(names);
        names = NULL;
      }
    json_t *entry =
        names ? json_pack("{s:f, s:f, s:o}", "real", mode->re, "imag", mode->im, "states", names)
              : NULL;
    if (!entry || json_array_append_new(modes, entry) != 0) {
      json_decref(modes);
      modes = NULL;
    }
  }
  return modes;
}

json_t *ng_api_encode_model_summary(const ng_model *m) {
  ng_stability st;
  ng_error err;
  ng_error_init(&err);
  /* Only a marginal model computes eigenvectors; their failure leaves its modes out. */
  bool have_modes = ng_model_stability(m, &st, &err) == NG_OK;
  if (!have_modes) {
    memset(&st, 0, sizeof st);
    st.tolerance = ng_stability_tolerance(m->F, m->nd);
    st.cls = !m->stable                             ? NG_STABILITY_UNSTABLE
             : m->spectral_abscissa < -st.tolerance ? NG_STABILITY_STABLE
                                                    : NG_STABILITY_MARGINAL;
  }
  json_t *out =
      json_pack("{s:I, s:I, s:I, s:o, s:b, s:s, s:f}", "states", (json_int_t)m->n, "differential",
                (json_int_t)m->nd, "algebraic", (json_int_t)m->na, "spectral_abscissa",
                num(m->spectral_abscissa), "stable", m->stable, "stability",
                ng_stability_name(st.cls), "stability_tolerance", st.tolerance);
  if (out && st.cls == NG_STABILITY_MARGINAL) {
    json_t *modes = have_modes ? encode_modes(m, &st) : json_array();
    if (!modes || json_object_set_new(out, "marginal_modes", modes) != 0 ||
        json_object_set_new(out, "stability_note", json_string(marginal_note)) != 0) {
      json_decref(out);
      out = NULL;
    }
  }
  ng_stability_free(&st);
  return out;
}
