/* fixtures.c: shared unit-test fixtures: a random stable descriptor model and synthetic games. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "fixtures.h"

void ng_test_model_random(ng_test_model *f, uint64_t seed) {
  ng_error err;
  ng_error_init(&err);
  size_t n = 14, nd = 12;
  double A[14 * 14];
  assert_int_equal(ng_descriptor_alloc(&f->d, n, 6, &err), NG_OK);
  for (size_t i = 0; i < 6; i++) {
    snprintf(f->d.subsystems[i].name, NG_NAME_MAX, "sub%zu", i);
    f->d.subsystems[i].infra = i < 2 ? NG_INFRA_POWER : i < 4 ? NG_INFRA_GAS : NG_INFRA_WATER;
  }
  for (size_t i = 0; i < n; i++) {
    ng_state *s = &f->d.states[i];
    snprintf(s->name, NG_NAME_MAX, "x%zu", i);
    s->subsystem = i < nd ? i / 2 : i - nd;
    s->infra = f->d.subsystems[s->subsystem].infra;
    s->cost_weight = s->infra == NG_INFRA_POWER ? 0.5 + ng_test_lcg_uniform(&seed) : 0.0;
    s->attackable = i < nd;
    f->d.E[i] = i < nd ? 0.5 + ng_test_lcg_uniform(&seed) : 0.0;
    for (size_t j = 0; j < n; j++)
      A[i * n + j] = i == j ? (i < nd ? -(1.0 + ng_test_lcg_uniform(&seed)) : -2.0)
                            : 0.05 * (2.0 * ng_test_lcg_uniform(&seed) - 1.0);
  }
  assert_int_equal(ng_descriptor_set_A_dense(&f->d, A, &err), NG_OK);
  assert_int_equal(ng_model_init(&f->m, &f->d, &err), NG_OK);
  assert_true(f->m.stable);
}

void ng_test_model_scalar_pair(ng_test_model *f, double a) {
  ng_error err;
  ng_error_init(&err);
  assert_int_equal(ng_descriptor_alloc(&f->d, 2, 2, &err), NG_OK);
  for (size_t i = 0; i < 2; i++) {
    snprintf(f->d.states[i].name, NG_NAME_MAX, "x%zu", i);
    snprintf(f->d.subsystems[i].name, NG_NAME_MAX, "s%zu", i);
    f->d.states[i].subsystem = i;
    f->d.states[i].cost_weight = 1.0;
    f->d.states[i].attackable = true;
    f->d.E[i] = 1.0;
  }
  double A[4] = {a, 0, 0, -1.0};
  assert_int_equal(ng_descriptor_set_A_dense(&f->d, A, &err), NG_OK);
  assert_int_equal(ng_model_init(&f->m, &f->d, &err), NG_OK);
}

/* Frees what ng_test_model_random or ng_test_model_scalar_pair allocated. */
void ng_test_model_free(ng_test_model *f) {
  ng_model_free(&f->m);
  ng_descriptor_free(&f->d);
}

/* Zeroes g and sets its sizes: n targets, N subsystems, K = min(K, n), budget B in quanta of q,
 * T = 5 s. */
static void game_shape(ng_game *g, size_t n, size_t N, size_t K, long B, long q) {
  memset(g, 0, sizeof *g);
  g->n_targets = n;
  g->n_subsystems = N;
  g->K = K < n ? K : n;
  g->B = B;
  g->q = q;
  g->window_s = 5.0;
}

void ng_test_game_skeleton(ng_game *g, size_t n, size_t N, size_t K, long B, long q,
                           ng_impact impact) {
  game_shape(g, n, N, K, B, q);
  g->impact = impact;
  g->n_levels = (size_t)(B / q) - (N - 1);
  g->target_state = calloc(n, sizeof *g->target_state);
  g->target_subsystem = calloc(n, sizeof *g->target_subsystem);
  g->magnitude = calloc(n, sizeof *g->magnitude);
  g->defended = calloc(N, sizeof *g->defended);
  assert_non_null(g->target_state);
  assert_non_null(g->target_subsystem);
  assert_non_null(g->magnitude);
  assert_non_null(g->defended);
  for (size_t j = 0; j < n; j++) {
    g->target_state[j] = j;
    g->target_subsystem[j] = j % N;
    g->magnitude[j] = 1.0;
  }
  for (size_t i = 0; i < N; i++)
    g->defended[i] = true;
}

void ng_test_game_of_table(ng_game *g, size_t n, size_t N, size_t K, long B, const double *damage) {
  ng_test_game_skeleton(g, n, N, K, B, 1, NG_IMPACT_SEPARABLE);
  g->damage = calloc(n * g->n_levels, sizeof *g->damage);
  assert_non_null(g->damage);
  memcpy(g->damage, damage, n * g->n_levels * sizeof *damage);
}

void ng_test_synthetic_game(ng_game *g, size_t n, size_t N, size_t K, long B, ng_impact impact,
                            uint64_t seed) {
  ng_test_game_skeleton(g, n, N, K, B, 1, impact);
  g->damage = calloc(n * g->n_levels, sizeof *g->damage);
  assert_non_null(g->damage);
  for (size_t j = 0; j < n; j++) {
    double w = 0.2 + ng_test_lcg_uniform(&seed), rate = 0.3 + ng_test_lcg_uniform(&seed);
    double sign = impact == NG_IMPACT_SIGNED && ng_test_lcg_uniform(&seed) < 0.3 ? -1.0 : 1.0;
    for (size_t l = 0; l < g->n_levels; l++) /* 1 - exp(-rate tau), tau = T / (l + 1) */
      g->damage[j * g->n_levels + l] = sign * w * (1.0 - exp(-rate * 5.0 / (double)(l + 1)));
  }
}

int ng_test_fictplay_implicit(const ng_game *g, long max_iterations, double payoff_scale,
                              ng_solution *s, ng_fictplay_stats *st, ng_error *err) {
  ng_fictplay_params fp;
  ng_fictplay_params_init(&fp);
  fp.max_iterations = max_iterations;
  fp.payoff_scale = payoff_scale;
  ng_error_init(err);
  return ng_fictplay_implicit(g, &fp, s, st, err);
}

void ng_test_table_game_make(ng_test_table_game *f, uint64_t *rng,
                             const ng_test_table_recipe *recipe, size_t n, size_t N, long B, long q,
                             size_t K, bool signed_table) {
  memset(f, 0, sizeof *f);
  ng_game *g = &f->g;
  game_shape(g, n, N, K, B, q);
  g->impact = signed_table ? NG_IMPACT_SIGNED : NG_IMPACT_SEPARABLE;
  g->n_levels = (size_t)((B - (long)(N - 1) * q) / q);
  assert_true(n <= NG_TEST_TABLE_MAX_TARGETS);
  assert_true(N <= NG_TEST_TABLE_MAX_SUBSYSTEMS);
  assert_true(g->n_levels <= NG_TEST_TABLE_MAX_LEVELS);
  g->target_subsystem = f->sub;
  g->defended = f->defended;
  g->damage = f->damage;
  for (size_t j = 0; j < n; j++)
    f->sub[j] = !recipe->random_subsystems ? j % N
                : j < N                    ? j
                                           : (size_t)(ng_test_xorshift_uniform(rng) * (double)N);
  for (size_t i = 0; i < N; i++)
    f->defended[i] = true;
  for (size_t j = 0; j < n; j++) {
    double a = 0.5 + 2.0 * ng_test_xorshift_uniform(rng);
    double b = recipe->rate_lo_per_s + recipe->rate_span_per_s * ng_test_xorshift_uniform(rng);
    for (size_t l = 0; l < g->n_levels; l++) {
      double tau = g->window_s / (double)((long)(l + 1) * q);
      f->damage[j * g->n_levels + l] =
          signed_table ? 2.0 * ng_test_xorshift_uniform(rng) - 1.0 : a * (1.0 - exp(-b * tau));
    }
  }
}
