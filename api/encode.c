/* encode.c: JSON encoders of solve answers shared by /v1/solve and /v1/sweeps. */
#include "api/encode.h"

#include <math.h>
#include <stdlib.h>

/* Largest integer every IEEE double holds exactly. */
#define NG_EXACT_INT_MAX 9007199254740992ULL

static json_t *num(double x) {
  return isfinite(x) ? json_real(x) : json_null();
}

/* A position in a solver list, sorted by probability (descending), then position. */
typedef struct ranked {
  double prob;
  size_t idx;
} ranked;

static int ranked_cmp(const void *a, const void *b) {
  const ranked *x = a, *y = b;
  if (x->prob != y->prob)
    return x->prob > y->prob ? -1 : 1;
  return x->idx < y->idx ? -1 : x->idx > y->idx;
}

/* A sorted order of n probabilities, or NULL on allocation failure (n == 0 gives a valid block). */
static ranked *rank(const double *prob, size_t n) {
  ranked *r = calloc(n ? n : 1, sizeof *r);
  if (!r)
    return NULL;
  for (size_t i = 0; i < n; i++) {
    r[i].prob = prob[i];
    r[i].idx = i;
  }
  qsort(r, n, sizeof *r, ranked_cmp);
  return r;
}

static int size_cmp(const void *a, const void *b) {
  size_t x = *(const size_t *)a, y = *(const size_t *)b;
  return x < y ? -1 : x > y;
}

json_t *ng_api_encode_count(const ng_count *c) {
  if (c->fits_u64 && c->u64 <= NG_EXACT_INT_MAX)
    return json_integer((json_int_t)c->u64);
  return json_string(c->decimal);
}

json_t *ng_api_encode_certificate(const ng_solution *s) {
  return json_pack("{s:o, s:o, s:o, s:b}", "lower", num(s->lower), "upper", num(s->upper), "gap",
                   num(s->gap), "exact", s->exact);
}

/* Names of a list of targets, in model order. */
static json_t *target_names(const ng_descriptor *d, const ng_game *g, const size_t *targets,
                            size_t k) {
  size_t states[64];
  if (k > 64)
    return NULL;
  for (size_t i = 0; i < k; i++) {
    if (targets[i] >= g->n_targets)
      return NULL;
    states[i] = g->target_state[targets[i]];
  }
  qsort(states, k, sizeof states[0], size_cmp);
  json_t *names = json_array();
  for (size_t i = 0; names && i < k; i++)
    if (json_array_append_new(names, json_string(d->states[states[i]].name)) != 0) {
      json_decref(names);
      return NULL;
    }
  return names;
}

json_t *ng_api_encode_attacker(const ng_descriptor *d, const ng_game *g, const ng_solution *s) {
  ranked *order = rank(s->attack_prob, s->n_attacks);
  json_t *strategies = json_array(), *marginals = json_array();
  bool ok = order && strategies && marginals;
  for (size_t r = 0; ok && r < s->n_attacks; r++) {
    size_t a = order[r].idx;
    json_t *names = target_names(d, g, s->attack_set + a * s->K, s->attack_size[a]);
    ok = names &&
         json_array_append_new(strategies, json_pack("{s:o, s:o}", "states", names, "probability",
                                                     num(s->attack_prob[a]))) == 0;
  }
  for (size_t t = 0; ok && t < s->n_targets && t < g->n_targets; t++)
    ok = json_array_append_new(marginals,
                               json_pack("{s:s, s:o}", "state", d->states[g->target_state[t]].name,
                                         "probability", num(s->marginal[t]))) == 0;
  free(order);
  if (!ok) {
    json_decref(strategies);
    json_decref(marginals);
    return NULL;
  }
  return json_pack("{s:o, s:o}", "strategies", strategies, "marginals", marginals);
}

json_t *ng_api_encode_defender(const ng_descriptor *d, const ng_game *g, const ng_solution *s) {
  ranked *order = rank(s->alloc_prob, s->n_allocs);
  json_t *strategies = json_array(), *expected = json_array();
  bool ok = order && strategies && expected && s->n_subsystems == d->n_subsystems;
  for (size_t r = 0; ok && r < s->n_allocs; r++) {
    size_t a = order[r].idx;
    json_t *alloc = json_object();
    for (size_t i = 0; alloc && i < s->n_subsystems; i++)
      if (json_object_set_new(alloc, d->subsystems[i].name,
                              json_integer(s->alloc[a * s->n_subsystems + i])) != 0) {
        json_decref(alloc);
        alloc = NULL;
      }
    ok = alloc &&
         json_array_append_new(strategies, json_pack("{s:o, s:o}", "allocation", alloc,
                                                     "probability", num(s->alloc_prob[a]))) == 0;
  }
  for (size_t i = 0; ok && i < s->n_subsystems; i++)
    ok = json_array_append_new(expected,
                               json_pack("{s:s, s:o}", "subsystem", d->subsystems[i].name,
                                         "connections", num(s->expected_connections[i]))) == 0;
  free(order);
  (void)g;
  if (!ok) {
    json_decref(strategies);
    json_decref(expected);
    return NULL;
  }
  return json_pack("{s:o, s:o}", "strategies", strategies, "expected_connections", expected);
}

json_t *ng_api_encode_equal_baseline(const ng_descriptor *d, const ng_game *g,
                                     const ng_equal_baseline *b) {
  json_t *names = target_names(d, g, b->best_response, b->best_response_size);
  if (!names)
    return NULL;
  return json_pack("{s:o, s:o, s:o}", "attacker_equilibrium", num(b->vs_equilibrium),
                   "attacker_best_response", num(b->vs_best_response), "best_response_states",
                   names);
}
