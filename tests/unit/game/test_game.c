/* test_game.c: strategy counts, enumeration and the payoff matrix against closed forms. */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include <cmocka.h>

#include "fixtures.h"
#include "game/enumerate.h"
#include "game/game.h"

/* A synthetic game without a model: n targets spread round-robin over N subsystems, damage
 * table D_j(level l) = w_j / (l + 1) + small noise (decreasing in the connections). */
static void synthetic_game(ng_game *g, size_t n, size_t N, size_t K, long B, long q,
                           unsigned seed) {
  ng_test_game_skeleton(g, n, N, K, B, q, NG_IMPACT_SEPARABLE);
  if (g->n_levels <= 4096) {
    g->damage = calloc(n * g->n_levels, sizeof *g->damage);
    assert_non_null(g->damage);
    srand(seed);
    for (size_t j = 0; j < n; j++) {
      double w = 0.5 + (double)rand() / RAND_MAX;
      for (size_t l = 0; l < g->n_levels; l++)
        g->damage[j * g->n_levels + l] = w / (double)(l + 1) + 1e-3 * rand() / RAND_MAX;
    }
  }
}

static void test_counts_match_closed_forms_on_paper_size(void **state) {
  (void)state;
  ng_game g;
  synthetic_game(&g, 12, 6, 5, 12, 1, 1);
  ng_count c;
  ng_game_count_attacks(&g, &c);
  assert_true(c.fits_u64);
  assert_int_equal(c.u64, 1586); /* sum_{k<=5} C(12, k) */
  assert_string_equal(c.decimal, "1586");
  assert_true(c.approx == 1586.0);
  ng_game_count_allocations(&g, &c);
  assert_int_equal(c.u64, 924); /* C(6 + 6, 6): slack S = 6 over 6 subsystems */
  assert_string_equal(c.decimal, "924");
  ng_game_free(&g);
}

static void test_counts_of_large_instance_are_exact_decimals(void **state) {
  (void)state;
  ng_game g;
  synthetic_game(&g, 60, 15, 8, 150, 1, 2);
  ng_count c;
  ng_game_count_attacks(&g, &c);
  /* Python: sum(comb(60, k) for k in range(9)) */
  assert_string_equal(c.decimal, "3000876823");
  assert_true(c.fits_u64);
  assert_int_equal(c.u64, 3000876823ull);
  ng_game_count_allocations(&g, &c);
  /* Python: comb(150, 15) = C(135 + 15, 15), beyond u64 */
  assert_string_equal(c.decimal, "162392216278033616560");
  assert_false(c.fits_u64);
  assert_true(c.approx > 1.6239221627e20 && c.approx < 1.6239221628e20);
  ng_game_free(&g);
}

static void test_counts_beyond_u64_and_beyond_the_report(void **state) {
  (void)state;
  ng_game g;
  synthetic_game(&g, 300, 3, 150, 3, 1, 3);
  ng_count c;
  ng_game_count_attacks(&g, &c);
  /* Python: sum(comb(300, k) for k in range(151)) */
  assert_string_equal(c.decimal, "106539783955365676953081972142422112296535052468300880477830"
                                 "6401033678234892588148929629400");
  assert_true(c.approx > 1.0653978395e90 && c.approx < 1.0653978396e90);
  ng_game_free(&g);

  /* 2000 targets, K = 1000: 602 digits, more than the report holds: the leading digits. */
  synthetic_game(&g, 2000, 3, 1000, 3, 1, 4);
  ng_game_count_attacks(&g, &c);
  assert_false(c.fits_u64);
  assert_true(c.decimal[0] == '~');
  assert_non_null(strstr(c.decimal, "e601"));
  assert_true(c.approx == INFINITY || c.approx > 1e300);
  ng_game_free(&g);

  /* Allocation factors beyond 2^32: 5 subsystems with 10^12 spare connections. Python:
   * comb(10**12 + 5, 5). */
  synthetic_game(&g, 5, 5, 1, 1000000000005l, 1, 5);
  ng_game_count_allocations(&g, &c);
  assert_string_equal(c.decimal, "8333333333458333333334041666666668541666666668950000000001");
  ng_game_free(&g);
}

static void test_undefended_subsystems_do_not_count(void **state) {
  (void)state;
  ng_game g;
  synthetic_game(&g, 12, 6, 5, 12, 1, 6);
  g.defended[1] = g.defended[4] = false;
  ng_count c;
  ng_game_count_allocations(&g, &c);
  assert_int_equal(c.u64, 210); /* C(6 + 4, 4) */
  ng_alloc_list l;
  ng_error err;
  ng_error_init(&err);
  assert_int_equal(ng_enumerate_allocations(&g, &l, &err), NG_OK);
  assert_int_equal(l.n, 210);
  for (size_t c2 = 0; c2 < l.n; c2++) {
    assert_int_equal(l.alloc[c2 * 6 + 1], 1);
    assert_int_equal(l.alloc[c2 * 6 + 4], 1);
  }
  ng_alloc_list_free(&l);
  ng_game_free(&g);
}

static int lex_less(const size_t *a, size_t ka, const size_t *b, size_t kb) {
  for (size_t i = 0; i < ka && i < kb; i++)
    if (a[i] != b[i])
      return a[i] < b[i];
  return ka < kb;
}

static void test_enumerated_attack_sets_are_distinct_lexicographic_and_complete(void **state) {
  (void)state;
  ng_game g;
  synthetic_game(&g, 9, 3, 4, 9, 1, 7);
  ng_attack_list a;
  ng_error err;
  ng_error_init(&err);
  assert_int_equal(ng_enumerate_attacks(&g, &a, &err), NG_OK);
  assert_int_equal(a.n, 1 + 9 + 36 + 84 + 126);
  size_t by_size[5] = {0};
  for (size_t r = 0; r < a.n; r++) {
    by_size[a.size[r]]++;
    for (size_t i = 1; i < a.size[r]; i++)
      assert_true(a.set[r * a.K + i - 1] < a.set[r * a.K + i]);
    if (r > 0) {
      assert_true(lex_less(a.set + (r - 1) * a.K, a.size[r - 1], a.set + r * a.K, a.size[r]));
      size_t p = a.parent[r];
      assert_int_equal(a.size[p] + 1, a.size[r]);
      assert_memory_equal(a.set + p * a.K, a.set + r * a.K, a.size[p] * sizeof(size_t));
    }
  }
  assert_int_equal(by_size[0], 1);
  assert_int_equal(by_size[2], 36);
  assert_int_equal(by_size[4], 126);
  ng_attack_list_free(&a);
  ng_game_free(&g);
}

static void test_enumerated_allocations_match_stars_and_bars(void **state) {
  (void)state;
  ng_game g;
  synthetic_game(&g, 8, 4, 2, 14, 2, 8); /* q = 2: levels m in {2..8}, slack 3 quanta */
  ng_count c;
  ng_game_count_allocations(&g, &c);
  assert_int_equal(c.u64, 35); /* C(3 + 4, 4) */
  ng_alloc_list l;
  ng_error err;
  ng_error_init(&err);
  assert_int_equal(ng_enumerate_allocations(&g, &l, &err), NG_OK);
  assert_int_equal(l.n, 35);
  for (size_t k = 0; k < l.n; k++) {
    long sum = 0;
    for (size_t i = 0; i < 4; i++) {
      long m = l.alloc[k * 4 + i];
      assert_true(m >= 2 && m % 2 == 0);
      sum += m;
    }
    assert_true(sum <= 14);
    if (k > 0) { /* strictly increasing lexicographically */
      const long *p = l.alloc + (k - 1) * 4, *q = l.alloc + k * 4;
      size_t i = 0;
      while (i < 4 && p[i] == q[i])
        i++;
      assert_true(i < 4 && p[i] < q[i]);
    }
  }
  ng_alloc_list_free(&l);
  ng_game_free(&g);
}

static void test_payoff_matrix_entries_equal_game_payoff(void **state) {
  (void)state;
  ng_game g;
  synthetic_game(&g, 10, 4, 3, 10, 1, 9);
  ng_payoff_matrix pm;
  ng_error err;
  ng_error_init(&err);
  assert_int_equal(ng_payoff_matrix_build(&g, (size_t)64 << 20, 0.0, &pm, &err), NG_OK);
  assert_int_equal(pm.rows.n, 1 + 10 + 45 + 120);
  assert_int_equal(pm.cols.n, 210); /* C(6 + 4, 4): slack 6 over 4 subsystems */
  for (size_t r = 0; r < pm.rows.n; r++)
    for (size_t c = 0; c < pm.cols.n; c++) {
      double v;
      assert_int_equal(ng_game_payoff(&g, pm.rows.set + r * pm.rows.K, pm.rows.size[r],
                                      pm.cols.alloc + c * 4, &v, &err),
                       NG_OK);
      assert_true(v == pm.P[r * pm.cols.n + c]);
    }
  /* One entry by hand: set {1, 2}, allocation (1, 1, 1, 7): targets 1, 2 in subsystems 1, 2. */
  size_t set[2] = {1, 2};
  long alloc[4] = {1, 1, 1, 7};
  double v;
  assert_int_equal(ng_game_payoff(&g, set, 2, alloc, &v, &err), NG_OK);
  assert_true(v == g.damage[1 * g.n_levels + 0] + g.damage[2 * g.n_levels + 0]);
  ng_payoff_matrix_free(&pm);
  ng_game_free(&g);
}

static void test_payoff_refuses_invalid_profiles(void **state) {
  (void)state;
  ng_game g;
  synthetic_game(&g, 6, 3, 2, 6, 1, 10);
  ng_error err;
  double v;
  size_t dup[2] = {1, 1};
  long ok[3] = {2, 2, 2}, over[3] = {3, 2, 2};
  ng_error_init(&err);
  assert_int_equal(ng_game_payoff(&g, dup, 2, ok, &v, &err), NG_EINVAL);
  assert_string_equal(err.pointer, "/set/1");
  ng_error_init(&err);
  assert_int_equal(ng_game_payoff(&g, dup, 1, over, &v, &err), NG_EINVAL);
  assert_string_equal(err.pointer, "/alloc");
  ng_game_free(&g);
}

static void test_matrix_over_limit_is_refused_naming_compact_lp(void **state) {
  (void)state;
  ng_game g;
  synthetic_game(&g, 12, 6, 5, 12, 1, 11);
  ng_payoff_matrix pm;
  ng_error err;
  ng_error_init(&err);
  assert_int_equal(ng_payoff_matrix_build(&g, 1 << 20, 0.0, &pm, &err), NG_ETOOBIG);
  /* the game given is too large to list; ng_solve re-points this at its method */
  assert_int_equal(err.base, NG_BASE_INPUT);
  assert_string_equal(err.pointer, "");
  assert_non_null(strstr(err.message, "compact-lp"));
  assert_non_null(strstr(err.message, "1.0 MiB"));
  assert_null(pm.P);
  ng_game_free(&g);

  /* The large instance overflows any size: refused the same way, without allocating. */
  synthetic_game(&g, 60, 15, 8, 150, 1, 12);
  ng_error_init(&err);
  assert_int_equal(ng_payoff_matrix_build(&g, SIZE_MAX, 0.0, &pm, &err), NG_ETOOBIG);
  assert_non_null(strstr(err.message, "162392216278033616560"));
  ng_game_free(&g);
}

/* Restricting a game copies the rows of the remaining targets, keeps their subsystems and the
 * budget, caps K at the remaining targets and ANDs the defended flags in. */
static void test_restricted_game_copies_rows_of_remaining_targets(void **state) {
  (void)state;
  ng_game g, r;
  synthetic_game(&g, 12, 6, 5, 12, 1, 3);
  bool att[12], def[6] = {true, false, true, true, false, true};
  for (size_t j = 0; j < 12; j++)
    att[j] = j % 3 == 0; /* states 0, 3, 6, 9 */
  ng_error err;
  ng_error_init(&err);
  assert_int_equal(ng_game_init_restricted(&r, &g, att, def, &err), NG_OK);
  assert_int_equal(r.n_targets, 4);
  assert_int_equal(r.K, 4);
  assert_int_equal(r.n_levels, g.n_levels);
  assert_int_equal(r.B, g.B);
  for (size_t t = 0; t < 4; t++) {
    assert_int_equal(r.target_state[t], 3 * t);
    assert_int_equal(r.target_subsystem[t], (3 * t) % 6);
    for (size_t l = 0; l < g.n_levels; l++)
      assert_true(r.damage[t * r.n_levels + l] == g.damage[3 * t * g.n_levels + l]);
  }
  for (size_t i = 0; i < 6; i++)
    assert_true(r.defended[i] == def[i]);
  assert_null(r.equal_damage); /* the parent had none */
  ng_count c;
  ng_game_count_allocations(&r, &c);
  assert_int_equal(c.u64, 210); /* 4 defended subsystems, slack S = 6: C(6 + 4, 4) */
  ng_game_free(&r);
  /* nothing left to attack */
  memset(att, 0, sizeof att);
  ng_error_init(&err);
  assert_int_equal(ng_game_init_restricted(&r, &g, att, NULL, &err), NG_EINVAL);
  assert_int_equal(err.base, NG_BASE_INPUT);
  assert_string_equal(err.pointer, "/attackable");
  ng_game_free(&r);
  ng_game_free(&g);
}

/* An unstable model over a long window: e^{t} overflows double precision. The game was built on
 * a table of NaN and the solve then reported value 0 as exact; now ng_game_init refuses it at
 * /window_s, as it does a table whose payoff scale K max|D| overflows. */
static void test_game_init_refuses_overflowing_damage_at_window_s(void **state) {
  (void)state;
  ng_test_model f;
  ng_test_model_scalar_pair(&f, 1.0);
  assert_false(f.m.stable);
  ng_error err;
  ng_error_init(&err);
  ng_game_params gp;
  ng_game_params_init(&gp);
  gp.window_s = 2000.0;
  gp.max_attacked = 1;
  gp.connections = 4;
  ng_game g;
  assert_int_equal(ng_game_init(&g, &f.m, &gp, &err), NG_ETOOBIG);
  assert_string_equal(err.pointer, "/window_s");
  assert_non_null(strstr(err.message, "window_s"));
  assert_null(g.damage);

  /* a 1e308-sized table whose payoff scale K max|D| overflows is refused as well: e^{709.5} */
  gp.window_s = 709.5;
  gp.max_attacked = 2;
  ng_error_init(&err);
  assert_int_equal(ng_game_init(&g, &f.m, &gp, &err), NG_ETOOBIG);
  assert_string_equal(err.pointer, "/window_s");

  /* the same unstable model over a short window is fine and exact: closed form of x' = x + 1,
   * D(tau) = (e^tau - 1) - tau, and of x' = -x + 1, D(tau) = tau - (1 - e^-tau) */
  gp.window_s = 5.0;
  gp.max_attacked = 1;
  ng_error_init(&err);
  assert_int_equal(ng_game_init(&g, &f.m, &gp, &err), NG_OK);
  for (size_t l = 0; l < g.n_levels; l++) {
    double t = 5.0 / (double)(l + 1);
    double d0 = expm1(t) - t, d1 = t - (1.0 - exp(-t));
    assert_true(fabs(g.damage[l] - d0) <= 1e-9 * d0);
    assert_true(fabs(g.damage[g.n_levels + l] - d1) <= 1e-9 * d1);
  }
  ng_game_free(&g);
  ng_test_model_free(&f);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_counts_match_closed_forms_on_paper_size),
      cmocka_unit_test(test_restricted_game_copies_rows_of_remaining_targets),
      cmocka_unit_test(test_counts_of_large_instance_are_exact_decimals),
      cmocka_unit_test(test_counts_beyond_u64_and_beyond_the_report),
      cmocka_unit_test(test_undefended_subsystems_do_not_count),
      cmocka_unit_test(test_enumerated_attack_sets_are_distinct_lexicographic_and_complete),
      cmocka_unit_test(test_enumerated_allocations_match_stars_and_bars),
      cmocka_unit_test(test_payoff_matrix_entries_equal_game_payoff),
      cmocka_unit_test(test_payoff_refuses_invalid_profiles),
      cmocka_unit_test(test_matrix_over_limit_is_refused_naming_compact_lp),
      cmocka_unit_test(test_game_init_refuses_overflowing_damage_at_window_s),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
