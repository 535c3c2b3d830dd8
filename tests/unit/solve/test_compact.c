/* test_compact.c: the compact solver against the enumerated matrix game solved by GLPK directly. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>

#include <glpk.h>
#include <math.h>
#include <stdbool.h>
#include <stdlib.h>
#include <string.h>

#include "base/clock.h"
#include "fixtures.h"
#include "game/game.h"
#include "game/oracle.h"
#include "solve/compact.h"
#include "solve/solve.h"

#define MAX_T 48
#define MAX_N 12

/* A synthetic game with the fields the solver reads (model NULL): targets past the first N on
 * random subsystems, response rates b_j in [0.05, 0.55) 1/s (fixtures.h). */
typedef ng_test_table_game fixture;

static uint64_t rng_state = 0x9E3779B97F4A7C15ull;

static double uniform01(void) {
  return ng_test_xorshift_uniform(&rng_state);
}

static void make_game(fixture *f, size_t n, size_t N, long B, long q, size_t K, bool signed_table) {
  static const ng_test_table_recipe recipe = {
      .rate_lo_per_s = 0.05, .rate_span_per_s = 0.5, .random_subsystems = true};
  ng_test_table_game_make(f, &rng_state, &recipe, n, N, B, q, K, signed_table);
}

static void params(ng_solver_params *p) {
  memset(p, 0, sizeof *p);
  p->method = NG_METHOD_COMPACT_LP;
  p->tolerance = 1e-9;
  p->time_limit_s = 10.0;
}

/* ---- the enumerated game ------------------------------------------------------------------- */

typedef struct enumerated {
  size_t n_sets, n_allocs;
  uint32_t *sets; /* bit masks */
  long *allocs;   /* n_allocs x N */
  double *payoff; /* n_sets x n_allocs */
} enumerated;

static void enum_allocs(const ng_game *g, enumerated *en, long *cur, size_t i, long used) {
  size_t N = g->n_subsystems;
  if (i == N) {
    en->allocs = realloc(en->allocs, (en->n_allocs + 1) * N * sizeof *en->allocs);
    assert_non_null(en->allocs);
    memcpy(en->allocs + en->n_allocs * N, cur, N * sizeof *cur);
    en->n_allocs++;
    return;
  }
  long rest = (long)(N - i - 1) * g->q;
  long top = g->defended[i] ? g->B - used - rest : g->q;
  for (long m = g->q; m <= top; m += g->q) {
    cur[i] = m;
    enum_allocs(g, en, cur, i + 1, used + m);
  }
}

static double damage_at(const ng_game *g, size_t j, long m) {
  return g->damage[j * g->n_levels + (size_t)(m / g->q - 1)];
}

static double pure_payoff(const ng_game *g, uint32_t set, const long *alloc) {
  double v = 0.0;
  for (size_t j = 0; j < g->n_targets; j++)
    if (set & (1u << j))
      v += damage_at(g, j, alloc[g->target_subsystem[j]]);
  return v;
}

static void enumerate(const ng_game *g, enumerated *en) {
  memset(en, 0, sizeof *en);
  size_t n = g->n_targets;
  en->sets = malloc(((size_t)1 << n) * sizeof *en->sets);
  assert_non_null(en->sets);
  for (uint32_t mask = 0; mask < (1u << n); mask++)
    if ((size_t)__builtin_popcount(mask) <= g->K)
      en->sets[en->n_sets++] = mask;
  long cur[MAX_N];
  enum_allocs(g, en, cur, 0, 0);
  en->payoff = malloc(en->n_sets * en->n_allocs * sizeof *en->payoff);
  assert_non_null(en->payoff);
  for (size_t r = 0; r < en->n_sets; r++)
    for (size_t c = 0; c < en->n_allocs; c++)
      en->payoff[r * en->n_allocs + c] =
          pure_payoff(g, en->sets[r], en->allocs + c * g->n_subsystems);
}

static void enumerated_free(enumerated *en) {
  free(en->sets);
  free(en->allocs);
  free(en->payoff);
}

/* The matrix game's value by one LP in GLPK: max v s.t. sum_r x_r P[r][c] >= v for every column
 * c, sum x = 1, x >= 0 (the attacker is the row player). */
static double matrix_game_value(const enumerated *en) {
  size_t R = en->n_sets, C = en->n_allocs;
  glp_prob *lp = glp_create_prob();
  glp_set_obj_dir(lp, GLP_MAX);
  glp_add_rows(lp, (int)(C + 1));
  glp_add_cols(lp, (int)(R + 1));
  for (size_t c = 1; c <= C; c++)
    glp_set_row_bnds(lp, (int)c, GLP_LO, 0.0, 0.0);
  glp_set_row_bnds(lp, (int)C + 1, GLP_FX, 1.0, 1.0);
  for (size_t r = 1; r <= R; r++)
    glp_set_col_bnds(lp, (int)r, GLP_LO, 0.0, 0.0);
  glp_set_col_bnds(lp, (int)R + 1, GLP_FR, 0.0, 0.0);
  glp_set_obj_coef(lp, (int)R + 1, 1.0);
  size_t nnz = R * C + C + R;
  int *ia = malloc((nnz + 1) * sizeof *ia), *ja = malloc((nnz + 1) * sizeof *ja);
  double *ar = malloc((nnz + 1) * sizeof *ar);
  assert_true(ia && ja && ar);
  size_t k = 0;
  for (size_t r = 0; r < R; r++)
    for (size_t c = 0; c < C; c++) {
      k++;
      ia[k] = (int)c + 1, ja[k] = (int)r + 1, ar[k] = en->payoff[r * C + c];
    }
  for (size_t c = 0; c < C; c++) {
    k++;
    ia[k] = (int)c + 1, ja[k] = (int)R + 1, ar[k] = -1.0;
  }
  for (size_t r = 0; r < R; r++) {
    k++;
    ia[k] = (int)C + 1, ja[k] = (int)r + 1, ar[k] = 1.0;
  }
  glp_load_matrix(lp, (int)k, ia, ja, ar);
  glp_smcp parm;
  glp_init_smcp(&parm);
  parm.msg_lev = GLP_MSG_OFF;
  parm.tol_bnd = 1e-10;
  parm.tol_dj = 1e-10;
  assert_int_equal(glp_simplex(lp, &parm), 0);
  assert_int_equal(glp_get_status(lp), GLP_OPT);
  double v = glp_get_obj_val(lp);
  glp_delete_prob(lp);
  free(ia);
  free(ja);
  free(ar);
  return v;
}

/* The certificate recomputed on the enumerated game, independent of the oracles: upper = best
 * attack set against the defender mixture, lower = best allocation against the attack mixture. */
static void certificate(const ng_game *g, const enumerated *en, const ng_solution *s, double *lower,
                        double *upper) {
  *upper = -INFINITY;
  for (size_t r = 0; r < en->n_sets; r++) {
    double v = 0.0;
    for (size_t a = 0; a < s->n_allocs; a++)
      v += s->alloc_prob[a] * pure_payoff(g, en->sets[r], s->alloc + a * g->n_subsystems);
    *upper = fmax(*upper, v);
  }
  *lower = INFINITY;
  for (size_t c = 0; c < en->n_allocs; c++) {
    double v = 0.0;
    for (size_t a = 0; a < s->n_attacks; a++) {
      uint32_t mask = 0;
      for (size_t r = 0; r < s->attack_size[a]; r++)
        mask |= 1u << s->attack_set[a * s->K + r];
      v += s->attack_prob[a] * pure_payoff(g, mask, en->allocs + c * g->n_subsystems);
    }
    *lower = fmin(*lower, v);
  }
}

static double rel(double a, double b) {
  return fabs(a - b) / fmax(fmax(fabs(a), fabs(b)), 1e-300);
}

/* Both mixtures are proper distributions over valid pure strategies. */
static void check_mixtures(const ng_game *g, const ng_solution *s) {
  double sa = 0.0, sd = 0.0;
  for (size_t a = 0; a < s->n_attacks; a++) {
    assert_true(s->attack_prob[a] > 0.0);
    assert_true(s->attack_size[a] <= g->K);
    for (size_t r = 1; r < s->attack_size[a]; r++)
      assert_true(s->attack_set[a * s->K + r] > s->attack_set[a * s->K + r - 1]);
    sa += s->attack_prob[a];
  }
  for (size_t a = 0; a < s->n_allocs; a++) {
    assert_true(s->alloc_prob[a] > 0.0);
    long sum = 0;
    for (size_t i = 0; i < g->n_subsystems; i++) {
      long m = s->alloc[a * g->n_subsystems + i];
      assert_true(m >= g->q && m % g->q == 0);
      if (!g->defended[i])
        assert_int_equal(m, g->q);
      sum += m;
    }
    assert_true(sum <= g->B);
    sd += s->alloc_prob[a];
  }
  assert_true(fabs(sa - 1.0) <= 1e-12);
  assert_true(fabs(sd - 1.0) <= 1e-12);
}

static void check_against_matrix_lp(bool signed_table, int reps) {
  fixture f;
  ng_solver_params p;
  params(&p);
  for (int rep = 0; rep < reps; rep++) {
    size_t N = 2 + (size_t)rep % 3, n = N + 1 + (size_t)rep % 5;
    long q = rep % 3 == 2 ? 2 : 1;
    long B = ((long)N + 2 + rep % 4) * q;
    make_game(&f, n, N, B, q, 1 + (size_t)rep % 3, signed_table);
    if (rep % 4 == 3)
      f.defended[0] = false;
    enumerated en;
    enumerate(&f.g, &en);
    double ref = matrix_game_value(&en);
    ng_solution s;
    ng_error err;
    ng_error_init(&err);
    assert_int_equal(ng_compact_solve(&f.g, &p, &s, &err), NG_OK);
    assert_true(rel(s.value, ref) <= 1e-9 || fabs(s.value - ref) <= 1e-12);
    check_mixtures(&f.g, &s);
    double lo, hi;
    certificate(&f.g, &en, &s, &lo, &hi);
    assert_true(lo <= ref + 1e-12 && hi >= ref - 1e-12);
    assert_true(rel(lo, hi) <= 1e-9 || hi - lo <= 1e-12);
    /* A value of 0 leaves only rounding noise (1e-17) in the bounds; relative gap is then 1. */
    assert_true(s.exact || s.upper - s.lower <= 1e-15);
    ng_solution_free(&s);
    enumerated_free(&en);
  }
}

static void test_compact_matches_matrix_lp_on_random_separable_games(void **state) {
  (void)state;
  check_against_matrix_lp(false, 24);
}

static void test_compact_matches_matrix_lp_on_random_signed_games(void **state) {
  (void)state;
  check_against_matrix_lp(true, 24);
}

/* The paper-sized game: 12 targets, 6 subsystems of 2, K = 5, B = 12 (1586 x 924 matrix). */
static void test_compact_matches_matrix_lp_on_paper_sized_game(void **state) {
  (void)state;
  fixture f;
  make_game(&f, 12, 6, 12, 1, 5, false);
  for (size_t j = 0; j < 12; j++)
    f.sub[j] = j / 2;
  enumerated en;
  enumerate(&f.g, &en);
  double ref = matrix_game_value(&en);
  ng_solver_params p;
  params(&p);
  ng_solution s;
  ng_error err;
  ng_error_init(&err);
  assert_int_equal(ng_compact_solve(&f.g, &p, &s, &err), NG_OK);
  assert_true(rel(s.value, ref) <= 1e-9);
  check_mixtures(&f.g, &s);
  double lo, hi;
  certificate(&f.g, &en, &s, &lo, &hi);
  assert_true(rel(lo, hi) <= 1e-9);
  assert_true(s.iterations >= 1);
  ng_solution_free(&s);
  enumerated_free(&en);
}

/* A zero table: every strategy is an equilibrium; the value is 0 and the certificate closes. */
static void test_compact_degenerate_zero_game_certifies_value_zero(void **state) {
  (void)state;
  fixture f;
  make_game(&f, 6, 3, 8, 1, 2, false);
  memset(f.damage, 0, sizeof f.damage);
  ng_solver_params p;
  params(&p);
  ng_solution s;
  ng_error err;
  ng_error_init(&err);
  assert_int_equal(ng_compact_solve(&f.g, &p, &s, &err), NG_OK);
  assert_true(s.value == 0.0 && s.lower == 0.0 && s.upper == 0.0);
  assert_true(s.exact);
  check_mixtures(&f.g, &s);
  ng_solution_free(&s);
}

/* All-negative signed damage: the attacker's best is the empty set, value 0. */
static void test_compact_all_negative_damage_gives_empty_attack(void **state) {
  (void)state;
  fixture f;
  make_game(&f, 5, 2, 6, 1, 3, true);
  for (size_t k = 0; k < 5 * f.g.n_levels; k++)
    f.damage[k] = -0.1 - fabs(f.damage[k]);
  ng_solver_params p;
  params(&p);
  ng_solution s;
  ng_error err;
  ng_error_init(&err);
  assert_int_equal(ng_compact_solve(&f.g, &p, &s, &err), NG_OK);
  assert_true(fabs(s.value) <= 1e-15);
  assert_int_equal(s.n_attacks, 1);
  assert_int_equal(s.attack_size[0], 0);
  ng_solution_free(&s);
}

/* The certificate on games too large to enumerate, from the decomposed mixtures and the exact
 * oracles: marginals rebuilt from the attack sets against the DP, the allocation mixture against
 * top-K. Values are kept away from 0 (damage tables with a positive part) so the gap is relative.
 */
static void test_compact_certificate_closes_on_mid_sized_games(void **state) {
  (void)state;
  fixture f;
  ng_solver_params p;
  params(&p);
  for (int rep = 0; rep < 30; rep++) {
    size_t N = 4 + (size_t)rep % 8, n = 2 * N + (size_t)rep % 20;
    long q = rep % 3 == 1 ? 2 : 1;
    long B = ((long)N + 5 + 3 * (rep % 7)) * q + rep % 2;
    make_game(&f, n, N, B, q, 2 + (size_t)rep % 6, rep % 2 == 1);
    if (rep % 2 == 1) /* signed: shift up so that the value stays positive */
      for (size_t k = 0; k < n * f.g.n_levels; k++)
        f.damage[k] += 1.0;
    if (rep % 5 == 2)
      f.defended[1] = false;
    ng_solution s;
    ng_error err;
    ng_error_init(&err);
    assert_int_equal(ng_compact_solve(&f.g, &p, &s, &err), NG_OK);
    check_mixtures(&f.g, &s);
    double y[MAX_T] = {0}, e[MAX_T];
    for (size_t a = 0; a < s.n_attacks; a++)
      for (size_t r = 0; r < s.attack_size[a]; r++)
        y[s.attack_set[a * s.K + r]] += s.attack_prob[a];
    for (size_t j = 0; j < n; j++)
      assert_true(fabs(y[j] - s.marginal[j]) <= 1e-12);
    long alloc[MAX_N];
    size_t set[MAX_T], k;
    double lo = ng_oracle_defender(&f.g, y, alloc);
    ng_oracle_expected_damage(&f.g, s.alloc, s.alloc_prob, s.n_allocs, e);
    double hi = ng_oracle_attacker(&f.g, e, set, &k);
    assert_true(lo > 0.0);
    assert_true(rel(lo, hi) <= 1e-9);
    assert_true(lo <= s.value * (1.0 + 1e-12) && hi >= s.value * (1.0 - 1e-12));
    assert_true(s.exact && s.gap <= 1e-9);
    ng_solution_free(&s);
  }
}

/* ---- attacker decomposition ---------------------------------------------------------------- */

static void check_decomposition(const double *y, size_t n, size_t K) {
  ng_solution s;
  memset(&s, 0, sizeof s);
  ng_error err;
  ng_error_init(&err);
  assert_int_equal(ng_compact_decompose_marginals(y, n, K, &s, &err), NG_OK);
  assert_true(s.n_attacks <= n + 1);
  double back[64] = {0}, total = 0.0;
  for (size_t a = 0; a < s.n_attacks; a++) {
    assert_true(s.attack_prob[a] > 0.0);
    assert_true(s.attack_size[a] <= K);
    for (size_t r = 0; r < s.attack_size[a]; r++) {
      if (r > 0)
        assert_true(s.attack_set[a * K + r] > s.attack_set[a * K + r - 1]);
      back[s.attack_set[a * K + r]] += s.attack_prob[a];
    }
    for (size_t b = 0; b < a; b++)
      assert_false(s.attack_size[a] == s.attack_size[b] &&
                   !memcmp(s.attack_set + a * K, s.attack_set + b * K,
                           s.attack_size[a] * sizeof *s.attack_set));
    total += s.attack_prob[a];
  }
  assert_true(fabs(total - 1.0) <= 1e-12);
  for (size_t j = 0; j < n; j++)
    assert_true(fabs(back[j] - y[j]) <= 1e-12);
  ng_solution_free(&s);
}

static void test_decomposition_reproduces_random_marginals(void **state) {
  (void)state;
  double y[64];
  for (int rep = 0; rep < 200; rep++) {
    size_t n = 1 + (size_t)rep % 60, K = 1 + (size_t)rep % 9;
    double sum = 0.0;
    for (size_t j = 0; j < n; j++) {
      y[j] = rep % 5 == 0 && j % 3 == 0 ? (j % 2 ? 1.0 : 0.0) : uniform01();
      sum += y[j];
    }
    /* Scale to sum exactly K when possible (rep even), else leave it under K. */
    double target = rep % 2 == 0 ? fmin((double)K, sum) : fmin(sum, 0.7 * (double)K);
    for (size_t j = 0; j < n; j++)
      y[j] *= sum > 0.0 ? target / sum : 0.0;
    for (size_t j = 0; j < n; j++)
      if (y[j] > 1.0) /* scaling up can push an entry past 1 */
        y[j] = 1.0;
    check_decomposition(y, n, K);
  }
}

/* K states at marginal 1 give one set of all of them; sum y = 1.5 with K = 2 splits in two. */
static void test_decomposition_of_simple_marginals_is_explicit(void **state) {
  (void)state;
  double ones[3] = {1.0, 1.0, 1.0};
  ng_solution s;
  memset(&s, 0, sizeof s);
  ng_error err;
  ng_error_init(&err);
  assert_int_equal(ng_compact_decompose_marginals(ones, 3, 3, &s, &err), NG_OK);
  assert_int_equal(s.n_attacks, 1);
  assert_int_equal(s.attack_size[0], 3);
  assert_true(s.attack_prob[0] == 1.0);
  double half[3] = {0.5, 0.5, 0.5};
  assert_int_equal(ng_compact_decompose_marginals(half, 3, 2, &s, &err), NG_OK);
  check_decomposition(half, 3, 2);
  /* Pointers u and u + 1 on [0, 1.5): u < 0.5 hits {0, 2}, u >= 0.5 hits {1} only. */
  assert_int_equal(s.n_attacks, 2);
  size_t big = s.attack_size[0] == 2 ? 0 : 1;
  assert_int_equal(s.attack_size[big], 2);
  assert_int_equal(s.attack_set[big * 2], 0);
  assert_int_equal(s.attack_set[big * 2 + 1], 2);
  assert_int_equal(s.attack_size[1 - big], 1);
  assert_int_equal(s.attack_set[(1 - big) * 2], 1);
  assert_true(fabs(s.attack_prob[0] - 0.5) <= 1e-15);
  ng_solution_free(&s);
}

static void test_decomposition_rejects_marginals_outside_the_polytope(void **state) {
  (void)state;
  ng_solution s;
  memset(&s, 0, sizeof s);
  ng_error err;
  ng_error_init(&err);
  double over[3] = {0.5, 1.2, 0.1};
  assert_int_equal(ng_compact_decompose_marginals(over, 3, 2, &s, &err), NG_EINVAL);
  assert_string_equal(err.pointer, "/1");
  assert_null(s.attack_prob);
  ng_error_init(&err);
  double many[3] = {0.9, 0.9, 0.9};
  assert_int_equal(ng_compact_decompose_marginals(many, 3, 2, &s, &err), NG_EINVAL);
  assert_int_equal(s.n_attacks, 0);
}

/* ---- errors -------------------------------------------------------------------------------- */

static void test_compact_refuses_joint_impact(void **state) {
  (void)state;
  fixture f;
  make_game(&f, 4, 2, 6, 1, 2, false);
  f.g.impact = NG_IMPACT_JOINT;
  f.g.damage = NULL;
  ng_solver_params p;
  params(&p);
  ng_solution s;
  ng_error err;
  ng_error_init(&err);
  assert_int_equal(ng_compact_solve(&f.g, &p, &s, &err), NG_EUNSUPPORTED);
  assert_int_equal(err.base, NG_BASE_SOLVER);
  assert_string_equal(err.pointer, "/method");
  assert_null(s.alloc);
}

static void test_compact_honours_time_limit(void **state) {
  (void)state;
  fixture f;
  make_game(&f, 16, 8, 31, 1, 6, false);
  ng_solver_params p;
  params(&p);
  p.time_limit_s = 1e-9;
  ng_solution s;
  ng_error err;
  ng_error_init(&err);
  assert_int_equal(ng_compact_solve(&f.g, &p, &s, &err), NG_ETIMEOUT);
  assert_null(s.attack_prob);
  assert_null(s.alloc);
}

/* ng_compact_solve honours ng_solver_params.deadline_s as ng_solve does (it read only
 * time_limit_s, so a caller's request deadline was ignored): a past deadline times out. */
static void test_compact_solve_honours_the_request_deadline(void **state) {
  (void)state;
  const double damage[] = {3.0, 2.0, 1.0, 4.0, 2.5, 1.5}; /* 2 targets x 3 levels */
  ng_game g;
  ng_test_game_of_table(&g, 2, 2, 1, 4, damage);
  ng_solver_params p;
  ng_solver_params_init(&p);
  p.deadline_s = ng_clock_s() - 1.0;
  ng_solution s;
  ng_error err;
  ng_error_init(&err);
  assert_int_equal(ng_compact_solve(&g, &p, &s, &err), NG_ETIMEOUT);
  assert_int_equal(err.base, NG_BASE_DEADLINE);
  assert_string_equal(err.pointer, "");
  assert_int_equal(s.n_attacks, 0);
  /* a generous deadline changes nothing: the value equals the matrix LP's */
  p.deadline_s = ng_clock_s() + 3600.0;
  ng_error_init(&err);
  assert_int_equal(ng_compact_solve(&g, &p, &s, &err), NG_OK);
  ng_solver_params pm;
  ng_solver_params_init(&pm);
  pm.method = NG_METHOD_MATRIX_LP;
  ng_solution sm;
  assert_int_equal(ng_solve(&g, &pm, &sm, &err), NG_OK);
  assert_true(sm.exact);
  assert_true(fabs(s.value - sm.value) <= 1e-12 * sm.value);
  ng_solution_free(&sm);
  ng_solution_free(&s);
  ng_game_free(&g);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_compact_matches_matrix_lp_on_random_separable_games),
      cmocka_unit_test(test_compact_matches_matrix_lp_on_random_signed_games),
      cmocka_unit_test(test_compact_matches_matrix_lp_on_paper_sized_game),
      cmocka_unit_test(test_compact_certificate_closes_on_mid_sized_games),
      cmocka_unit_test(test_compact_degenerate_zero_game_certifies_value_zero),
      cmocka_unit_test(test_compact_all_negative_damage_gives_empty_attack),
      cmocka_unit_test(test_decomposition_reproduces_random_marginals),
      cmocka_unit_test(test_decomposition_of_simple_marginals_is_explicit),
      cmocka_unit_test(test_decomposition_rejects_marginals_outside_the_polytope),
      cmocka_unit_test(test_compact_refuses_joint_impact),
      cmocka_unit_test(test_compact_honours_time_limit),
      cmocka_unit_test(test_compact_solve_honours_the_request_deadline),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
