/* test_oracle.c: the best-response oracles against brute force over all pure strategies. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>

#include <math.h>
#include <stdbool.h>
#include <stdlib.h>
#include <string.h>

#include "fixtures.h"
#include "game/game.h"
#include "game/oracle.h"

/* A synthetic game with the fields the oracles read (model NULL): targets round-robin over the
 * subsystems, response rates b_j in [0.1, 1.1) 1/s (fixtures.h). */
typedef ng_test_table_game fixture;

static uint64_t rng_state = 88172645463325252ull;

static double uniform01(void) {
  return ng_test_xorshift_uniform(&rng_state);
}

static void make_game(fixture *f, size_t n, size_t N, long B, long q, size_t K, bool signed_table) {
  static const ng_test_table_recipe recipe = {
      .rate_lo_per_s = 0.1, .rate_span_per_s = 1.0, .random_subsystems = false};
  ng_test_table_game_make(f, &rng_state, &recipe, n, N, B, q, K, signed_table);
}

static double payoff_of(const ng_game *g, const double *y, const long *alloc) {
  double v = 0.0;
  for (size_t j = 0; j < g->n_targets; j++)
    v += y[j] * g->damage[j * g->n_levels + (size_t)(alloc[g->target_subsystem[j]] / g->q - 1)];
  return v;
}

/* Enumerates every valid allocation (recursively) and keeps the least payoff against y. */
static void brute_defender(const ng_game *g, const double *y, long *alloc, size_t i, long used,
                           double *best) {
  if (i == g->n_subsystems) {
    double v = payoff_of(g, y, alloc);
    if (v < *best)
      *best = v;
    return;
  }
  long rest = (long)(g->n_subsystems - i - 1) * g->q;
  long top = g->defended[i] ? g->B - used - rest : g->q;
  for (long m = g->q; m <= top; m += g->q) {
    alloc[i] = m;
    brute_defender(g, y, alloc, i + 1, used + m, best);
  }
}

static bool valid_allocation(const ng_game *g, const long *alloc) {
  long sum = 0;
  for (size_t i = 0; i < g->n_subsystems; i++) {
    if (alloc[i] < g->q || alloc[i] % g->q != 0)
      return false;
    if (!g->defended[i] && alloc[i] != g->q)
      return false;
    sum += alloc[i];
  }
  return sum <= g->B;
}

static void check_defender_against_enumeration(bool signed_table) {
  fixture f;
  const long budgets[] = {4, 7, 10, 13};
  for (int rep = 0; rep < 40; rep++) {
    size_t N = 2 + (size_t)rep % 3, n = N + (size_t)rep % 5;
    long q = rep % 4 == 3 ? 2 : 1;
    long B = budgets[rep % 4] * q + (rep % 7 == 0 ? 1 : 0); /* sometimes not a multiple of q */
    if (B < (long)N * q)
      B = (long)N * q + 3 * q;
    make_game(&f, n, N, B, q, 2, signed_table);
    if (rep % 5 == 4)
      f.defended[1] = false;
    double y[32];
    for (size_t j = 0; j < n; j++)
      y[j] = uniform01();
    long alloc[16], work[16];
    double v = ng_oracle_defender(&f.g, y, alloc);
    double best = INFINITY;
    brute_defender(&f.g, y, work, 0, 0, &best);
    assert_true(valid_allocation(&f.g, alloc));
    assert_true(fabs(v - best) <= 1e-12 * fmax(1.0, fabs(best)));
    assert_true(fabs(payoff_of(&f.g, y, alloc) - v) <= 1e-12 * fmax(1.0, fabs(v)));
  }
}

static void test_defender_dp_matches_enumeration_on_decreasing_damage(void **state) {
  (void)state;
  check_defender_against_enumeration(false);
}

static void test_defender_dp_matches_enumeration_on_signed_damage(void **state) {
  (void)state;
  check_defender_against_enumeration(true);
}

/* With damage increasing in m (signed tables can be), the defender leaves budget unused. */
static void test_defender_leaves_budget_unused_when_connections_hurt(void **state) {
  (void)state;
  fixture f;
  make_game(&f, 4, 2, 10, 1, 2, true);
  for (size_t j = 0; j < 4; j++)
    for (size_t l = 0; l < f.g.n_levels; l++)
      f.damage[j * f.g.n_levels + l] = 1.0 + (double)l;
  double y[4] = {0.5, 0.5, 0.5, 0.5};
  long alloc[2];
  double v = ng_oracle_defender(&f.g, y, alloc);
  assert_int_equal(alloc[0], 1);
  assert_int_equal(alloc[1], 1);
  assert_true(fabs(v - 2.0) <= 1e-15);
}

/* Undefended subsystems keep q even when extra connections would help there most. */
static void test_defender_keeps_undefended_at_quantum(void **state) {
  (void)state;
  fixture f;
  make_game(&f, 2, 2, 8, 2, 1, false);
  f.defended[0] = false;
  double y[2] = {1.0, 0.0};
  long alloc[2];
  ng_oracle_defender(&f.g, y, alloc);
  assert_int_equal(alloc[0], 2);
  assert_true(alloc[1] >= 2 && alloc[1] <= 6 && alloc[1] % 2 == 0);
}

/* Enumerates all subsets of size <= K of n <= 16 targets. */
static double brute_attacker(const double *e, size_t n, size_t K) {
  double best = 0.0;
  for (uint32_t mask = 0; mask < (1u << n); mask++) {
    if ((size_t)__builtin_popcount(mask) > K)
      continue;
    double v = 0.0;
    for (size_t j = 0; j < n; j++)
      if (mask & (1u << j))
        v += e[j];
    if (v > best)
      best = v;
  }
  return best;
}

static void test_attacker_top_k_matches_subset_enumeration(void **state) {
  (void)state;
  fixture f;
  for (int rep = 0; rep < 60; rep++) {
    size_t n = 1 + (size_t)rep % 12, K = 1 + (size_t)rep % 5;
    make_game(&f, n, 1, 4, 1, K < n ? K : n, false);
    double e[16];
    for (size_t j = 0; j < n; j++)
      e[j] = rep % 2 ? 2.0 * uniform01() - 1.0 : uniform01();
    size_t set[16], k;
    double v = ng_oracle_attacker(&f.g, e, set, &k);
    double best = brute_attacker(e, n, f.g.K);
    assert_true(fabs(v - best) <= 1e-15 * fmax(1.0, best));
    assert_true(k <= f.g.K);
    double sum = 0.0;
    for (size_t a = 0; a < k; a++) {
      assert_true(e[set[a]] > 0.0);
      if (a > 0)
        assert_true(set[a] > set[a - 1]);
      sum += e[set[a]];
    }
    assert_true(fabs(sum - v) <= 1e-15 * fmax(1.0, v));
  }
}

static void test_attacker_breaks_ties_by_lower_index_and_skips_nonpositive(void **state) {
  (void)state;
  fixture f;
  make_game(&f, 6, 1, 4, 1, 3, true);
  double e[6] = {0.0, 2.0, -1.0, 2.0, 1.0, 2.0};
  size_t set[3], k;
  double v = ng_oracle_attacker(&f.g, e, set, &k);
  assert_int_equal(k, 3);
  assert_int_equal(set[0], 1);
  assert_int_equal(set[1], 3);
  assert_int_equal(set[2], 5);
  assert_true(v == 6.0);
  double neg[6] = {-1.0, 0.0, -2.0, -0.5, 0.0, -3.0};
  v = ng_oracle_attacker(&f.g, neg, set, &k);
  assert_int_equal(k, 0);
  assert_true(v == 0.0);
}

/* Two allocations with probabilities 1/4, 3/4: each target's expected damage by hand. */
static void test_expected_damage_mixes_table_entries_by_probability(void **state) {
  (void)state;
  fixture f;
  make_game(&f, 3, 2, 6, 1, 2, false);
  size_t L = f.g.n_levels; /* 5: m = 1..5 */
  for (size_t j = 0; j < 3; j++)
    for (size_t l = 0; l < L; l++)
      f.damage[j * L + l] = (double)(10 * (j + 1)) / (double)(l + 1);
  long allocs[4] = {1, 5, 3, 2};
  double prob[2] = {0.25, 0.75}, e[3];
  ng_oracle_expected_damage(&f.g, allocs, prob, 2, e);
  /* targets 0, 2 on subsystem 0 (m = 1 or 3), target 1 on subsystem 1 (m = 5 or 2). */
  assert_true(fabs(e[0] - (0.25 * 10.0 + 0.75 * 10.0 / 3.0)) <= 1e-14);
  assert_true(fabs(e[1] - (0.25 * 20.0 / 5.0 + 0.75 * 20.0 / 2.0)) <= 1e-14);
  assert_true(fabs(e[2] - (0.25 * 30.0 + 0.75 * 30.0 / 3.0)) <= 1e-14);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_defender_dp_matches_enumeration_on_decreasing_damage),
      cmocka_unit_test(test_defender_dp_matches_enumeration_on_signed_damage),
      cmocka_unit_test(test_defender_leaves_budget_unused_when_connections_hurt),
      cmocka_unit_test(test_defender_keeps_undefended_at_quantum),
      cmocka_unit_test(test_attacker_top_k_matches_subset_enumeration),
      cmocka_unit_test(test_attacker_breaks_ties_by_lower_index_and_skips_nonpositive),
      cmocka_unit_test(test_expected_damage_mixes_table_entries_by_probability),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
