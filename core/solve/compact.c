/* compact.c: exact separable and signed equilibria by column generation over allocations. */
#include "solve/compact.h"
#include "solve/gap.h"

#include <glpk.h>
#include <limits.h>
#include <math.h>
#include <setjmp.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "base/alloc.h"
#include "base/clock.h"
#include "game/oracle.h"
#include "solve/lp.h"

/* Column generation stops once the relative gap between the defender mixture's best-response
 * bound and the attacker marginals' best-response bound is at most this: far under NG_EXACT_GAP
 * so that a certificate recomputed from the decomposed mixtures also passes. */
#define CG_TARGET_GAP 1e-12
/* Absolute stopping gap, relative to the largest payoff K max|D|. */
#define CG_ABS_GAP 1e-15
/* GLPK feasibility and optimality tolerances on the master, whose entries are scaled to
 * |D| <= 1. Tight because the duals are the attacker's answer, not only a pricing signal. */
#define CG_TOL_BND 1e-10
#define CG_TOL_DJ 1e-11
/* When the priced column is already in the master (a stall within tol_dj), the tolerance is
 * tightened by 100x per retry down to this. */
#define CG_TOL_DJ_MIN 1e-15
/* Marginals may exceed their bounds by this much (LP rounding) and are then clamped. */
#define MARGINAL_SLACK 1e-9

/* ---- attacker decomposition ---------------------------------------------------------------- */

static int cmp_double(const void *a, const void *b) {
  double x = *(const double *)a, y = *(const double *)b;
  return (x > y) - (x < y);
}

/* Releases the attacker part of s (arrays from an earlier fill) so it can be refilled. */
static void clear_attacker(ng_solution *s) {
  free(s->attack_size);
  free(s->attack_set);
  free(s->attack_prob);
  free(s->marginal);
  s->attack_size = NULL;
  s->attack_set = NULL;
  s->attack_prob = NULL;
  s->marginal = NULL;
  s->n_attacks = 0;
}

/* Systematic sampling. With S_j the prefix sums of the (cleaned) marginals and a common offset u
 * uniform on [0, 1), pointers u, u + 1, ..., u + K - 1 select the targets whose intervals
 * [S_{j-1}, S_j) they hit; since y_j <= 1 each interval holds at most one pointer, so
 * P(j selected) = y_j, and pointers beyond S_n select nothing (sets smaller than K when
 * sum y < K). The selection is constant between the breakpoints frac(S_j), so each such interval
 * of u is one set with probability its length. Accuracy: the marginals are reproduced to a few
 * ulps of K (interval lengths are differences of doubles in [0, 1]). Inputs beyond the bounds by
 * more than 1e-9 are NG_EINVAL (pointer "/<j>" or ""); smaller excursions are clamped and the
 * sum rescaled to K. Fills s->K, attack_size/set/prob (merged: each set once), marginal, n_targets;
 * frees what those fields held. On error the attacker part of s is empty. */
int ng_compact_decompose_marginals(const double *y, size_t n, size_t K, ng_solution *s,
                                   ng_error *err) {
  clear_attacker(s);
  s->K = K;
  s->n_targets = n;
  size_t bytes;
  if (n > SIZE_MAX - 2 || !ng_size_mul(n + 2, sizeof(double), &bytes) ||
      !ng_size_mul3(n + 1, K, sizeof(size_t), &bytes))
    return ng_error_set(err, NG_ENOMEM, "", "%zu marginals with K = %zu overflow the sizes", n, K);
  double *yc = ng_calloc(n, sizeof *yc);
  double *S = ng_calloc(n + 1, sizeof *S);
  double *brk = ng_calloc(n + 2, sizeof *brk);
  size_t *tmp = ng_calloc(K, sizeof *tmp);
  s->marginal = ng_calloc(n, sizeof *s->marginal);
  s->attack_size = ng_calloc(n + 1, sizeof *s->attack_size);
  s->attack_set = ng_calloc2(K, n + 1, sizeof *s->attack_set);
  s->attack_prob = ng_calloc(n + 1, sizeof *s->attack_prob);
  int rc = NG_OK;
  if (!yc || !S || !brk || !tmp || !s->marginal || !s->attack_size || !s->attack_set ||
      !s->attack_prob) {
    rc = ng_error_set(err, NG_ENOMEM, "", "out of memory decomposing %zu marginals", n);
    goto done;
  }
  double sum = 0.0;
  for (size_t j = 0; j < n; j++) {
    double v = y[j];
    if (!(v >= -MARGINAL_SLACK && v <= 1.0 + MARGINAL_SLACK)) {
      char ptr[32];
      snprintf(ptr, sizeof ptr, "/%zu", j);
      rc = ng_error_set(err, NG_EINVAL, ptr, "marginal %zu is %g; it must lie in [0, 1]", j, v);
      goto done;
    }
    yc[j] = fmin(fmax(v, 0.0), 1.0);
    sum += yc[j];
  }
  if (sum > (double)K * (1.0 + MARGINAL_SLACK) + MARGINAL_SLACK) {
    rc = ng_error_set(err, NG_EINVAL, "",
                      "marginals sum to %.17g, more than the %zu states an attacker may alter", sum,
                      K);
    goto done;
  }
  if (sum > (double)K) {
    for (size_t j = 0; j < n; j++)
      yc[j] *= (double)K / sum;
  }
  memcpy(s->marginal, yc, n * sizeof *yc);
  S[0] = 0.0;
  for (size_t j = 0; j < n; j++)
    S[j + 1] = S[j] + yc[j];
  size_t nb = 0;
  for (size_t j = 0; j <= n; j++)
    brk[nb++] = S[j] - floor(S[j]);
  qsort(brk, nb, sizeof *brk, cmp_double);
  brk[nb++] = 1.0;
  double lo = 0.0;
  for (size_t b = 0; b < nb; b++) {
    double hi = brk[b];
    if (!(hi > lo))
      continue;
    double u = 0.5 * (lo + hi), len = hi - lo;
    lo = hi;
    /* Walk the pointers u + t through the prefix sums. */
    size_t k = 0, j = 0;
    for (size_t t = 0; t < K; t++) {
      double x = u + (double)t;
      if (x >= S[n])
        break;
      while (j < n && S[j + 1] <= x)
        j++;
      if (j >= n)
        break;
      if (k == 0 || tmp[k - 1] != j)
        tmp[k++] = j;
    }
    /* Merge with an equal set found before (tmp is ascending). */
    size_t a = 0;
    for (; a < s->n_attacks; a++) {
      if (s->attack_size[a] == k &&
          (k == 0 || !memcmp(s->attack_set + a * K, tmp, k * sizeof *tmp)))
        break;
    }
    if (a == s->n_attacks) {
      s->attack_size[a] = k;
      for (size_t r = 0; r < K; r++)
        s->attack_set[a * K + r] = r < k ? tmp[r] : 0;
      s->attack_prob[a] = 0.0;
      s->n_attacks++;
    }
    s->attack_prob[a] += len;
  }
done:
  free(yc);
  free(S);
  free(brk);
  free(tmp);
  if (rc != NG_OK)
    clear_attacker(s);
  return rc;
}

/* ---- column generation --------------------------------------------------------------------- */

/* The restricted master: allocations (columns) and their GLPK problem. */
typedef struct master {
  const ng_game *g;
  glp_prob *lp;
  double scale; /* max |D|: master entries are D / scale */
  size_t n_cols, cap;
  long *cols; /* n_cols x n_subsystems */
  int *ind;   /* 1-based GLPK work arrays, n_targets + 2 */
  double *val;
} master;

/* Is alloc one of the master's columns already? */
static bool master_has(const master *mp, const long *alloc) {
  size_t N = mp->g->n_subsystems;
  for (size_t c = 0; c < mp->n_cols; c++)
    if (!memcmp(mp->cols + c * N, alloc, N * sizeof *alloc))
      return true;
  return false;
}

/* Adds alloc as a new column p_a >= 0 with entries -D_j(a) / scale in the target rows and 1 in
 * the convexity row; the new column is non-basic at zero, so the current basis stays valid and
 * the next simplex starts from it. NG_ENOMEM when the column store cannot grow. */
static int master_add(master *mp, const long *alloc, ng_error *err) {
  const ng_game *g = mp->g;
  size_t N = g->n_subsystems, n = g->n_targets;
  if (mp->n_cols == mp->cap) {
    size_t cap = mp->cap ? 2 * mp->cap : 64;
    size_t bytes;
    if (cap > (size_t)INT_MAX - n - 1 || !ng_size_mul3(cap, N, sizeof(long), &bytes))
      return ng_error_set(err, NG_ENOMEM, "", "too many master columns (%zu)", mp->n_cols);
    long *grown = realloc(mp->cols, bytes);
    if (!grown)
      return ng_error_set(err, NG_ENOMEM, "", "out of memory growing the master to %zu columns",
                          cap);
    mp->cols = grown;
    mp->cap = cap;
  }
  memcpy(mp->cols + mp->n_cols * N, alloc, N * sizeof *alloc);
  int len = 0;
  for (size_t j = 0; j < n; j++) {
    long l = alloc[g->target_subsystem[j]] / g->q - 1;
    double d = g->damage[j * g->n_levels + (size_t)l] / mp->scale;
    if (d != 0.0) {
      len++;
      mp->ind[len] = (int)(j + 1);
      mp->val[len] = -d;
    }
  }
  len++;
  mp->ind[len] = (int)(n + 1);
  mp->val[len] = 1.0;
  int col = glp_add_cols(mp->lp, 1);
  glp_set_col_bnds(mp->lp, col, GLP_LO, 0.0, 0.0);
  glp_set_obj_coef(mp->lp, col, 0.0);
  glp_set_mat_col(mp->lp, col, len, mp->ind, mp->val);
  mp->n_cols++;
  return NG_OK;
}

/* Rows 1..n: z + w_j - sum_a p_a D_j(a) / scale >= 0 (duals: the attacker marginals y_j);
 * row n + 1: sum_a p_a = 1. Columns: z (cost K), w_1..w_n (cost 1), then allocations. Minimise. */
static int master_init(master *mp, const ng_game *g, ng_error *err) {
  memset(mp, 0, sizeof *mp);
  mp->g = g;
  size_t n = g->n_targets;
  double scale = 0.0;
  for (size_t k = 0; k < n * g->n_levels; k++)
    scale = fmax(scale, fabs(g->damage[k]));
  mp->scale = scale > 0.0 && isfinite(scale) ? scale : 1.0;
  mp->ind = ng_calloc(n + 2, sizeof *mp->ind);
  mp->val = ng_calloc(n + 2, sizeof *mp->val);
  mp->lp = glp_create_prob();
  if (!mp->ind || !mp->val || !mp->lp)
    return ng_error_set(err, NG_ENOMEM, "", "out of memory building the master LP");
  glp_set_obj_dir(mp->lp, GLP_MIN);
  glp_add_rows(mp->lp, (int)n + 1);
  for (size_t j = 1; j <= n; j++)
    glp_set_row_bnds(mp->lp, (int)j, GLP_LO, 0.0, 0.0);
  glp_set_row_bnds(mp->lp, (int)n + 1, GLP_FX, 1.0, 1.0);
  glp_add_cols(mp->lp, (int)n + 1);
  /* z: coefficient 1 in every target row. */
  for (size_t j = 1; j <= n; j++) {
    mp->ind[j] = (int)j;
    mp->val[j] = 1.0;
  }
  glp_set_col_bnds(mp->lp, 1, GLP_LO, 0.0, 0.0);
  glp_set_obj_coef(mp->lp, 1, (double)g->K);
  glp_set_mat_col(mp->lp, 1, (int)n, mp->ind, mp->val);
  for (size_t j = 1; j <= n; j++) {
    int idx[2] = {0, (int)j};
    double one[2] = {0.0, 1.0};
    glp_set_col_bnds(mp->lp, (int)j + 1, GLP_LO, 0.0, 0.0);
    glp_set_obj_coef(mp->lp, (int)j + 1, 1.0);
    glp_set_mat_col(mp->lp, (int)j + 1, 1, idx, one);
  }
  return NG_OK;
}

static void master_free(master *mp) {
  if (mp->lp)
    glp_delete_prob(mp->lp);
  free(mp->cols);
  free(mp->ind);
  free(mp->val);
  memset(mp, 0, sizeof *mp);
}

/* The equal allocation: the spare budget spread as evenly as the quantum allows over the defended
 * subsystems (the first ones get the remainder), undefended ones at q. */
static void equal_allocation(const ng_game *g, long *alloc) {
  size_t N = g->n_subsystems, nd = 0;
  for (size_t i = 0; i < N; i++)
    nd += !g->defended || g->defended[i];
  size_t spare = g->n_levels - 1;
  for (size_t i = 0; i < N; i++)
    alloc[i] = g->q;
  if (nd == 0)
    return;
  for (size_t i = 0, r = 0; i < N; i++) {
    alloc[i] = g->q;
    if (g->defended && !g->defended[i])
      continue;
    size_t extra = spare / nd + (r < spare % nd ? 1 : 0);
    r++;
    alloc[i] += (long)extra * g->q;
  }
}

/* Solves the master from its current basis with optimality tolerance tol_dj. NG_ETIMEOUT on GLPK's
 * time limit; NG_ENUMERIC when glp_simplex fails or the basis it ends with is not primal and dual
 * feasible (optimal). */
static int master_solve(master *mp, double tol_dj, double remaining_s, ng_error *err) {
  glp_smcp parm;
  glp_init_smcp(&parm);
  parm.msg_lev = GLP_MSG_OFF;
  parm.meth = GLP_PRIMAL;
  parm.tol_bnd = CG_TOL_BND;
  parm.tol_dj = tol_dj;
  if (isfinite(remaining_s)) {
    double ms = fmax(1.0, fmin(remaining_s * 1e3, (double)INT_MAX));
    parm.tm_lim = (int)ms;
  }
  int ret = glp_simplex(mp->lp, &parm);
  if (ret == GLP_ETMLIM)
    return ng_error_set(err, NG_ETIMEOUT, "/solver/time_limit_s",
                        "the compact LP exceeded its time limit; raise time_limit_s or use "
                        "fictitious-play");
  if (ret != 0)
    return ng_error_set(err, NG_ENUMERIC, "", "GLPK simplex failed on the compact master (code %d)",
                        ret);
  int st = glp_get_status(mp->lp);
  if (st != GLP_OPT || glp_get_prim_stat(mp->lp) != GLP_FEAS ||
      glp_get_dual_stat(mp->lp) != GLP_FEAS)
    return ng_error_set(err, NG_ENUMERIC, "",
                        "GLPK ended the compact master without an optimal basis (status %d)", st);
  return NG_OK;
}

/* Reads the master's answer: the attacker marginals y from the target-row duals (clamped to
 * [0, 1], rescaled so that sum y <= K) and the defender weights p from the allocation columns
 * (negatives from rounding dropped, renormalised to sum 1). */
static void master_read(const master *mp, double *y, double *p) {
  const ng_game *g = mp->g;
  size_t n = g->n_targets;
  double sy = 0.0;
  for (size_t j = 0; j < n; j++) {
    y[j] = fmin(fmax(glp_get_row_dual(mp->lp, (int)j + 1), 0.0), 1.0);
    sy += y[j];
  }
  if (sy > (double)g->K)
    for (size_t j = 0; j < n; j++)
      y[j] *= (double)g->K / sy;
  double sp = 0.0;
  for (size_t c = 0; c < mp->n_cols; c++) {
    p[c] = fmax(glp_get_col_prim(mp->lp, (int)(n + 2 + c)), 0.0);
    sp += p[c];
  }
  for (size_t c = 0; c < mp->n_cols; c++)
    p[c] = sp > 0.0 ? p[c] / sp : 1.0 / (double)mp->n_cols;
}

/* Moves the positive-weight columns into the defender part of s. */
static int fill_defender(const master *mp, const double *p, ng_solution *s, ng_error *err) {
  const ng_game *g = mp->g;
  size_t N = g->n_subsystems, k = 0;
  for (size_t c = 0; c < mp->n_cols; c++)
    k += p[c] > 0.0;
  s->n_subsystems = N;
  s->alloc = ng_calloc2(k, N, sizeof *s->alloc);
  s->alloc_prob = ng_calloc(k, sizeof *s->alloc_prob);
  s->expected_connections = ng_calloc(N, sizeof *s->expected_connections);
  if (!s->alloc || !s->alloc_prob || !s->expected_connections)
    return ng_error_set(err, NG_ENOMEM, "", "out of memory for %zu allocations", k);
  for (size_t c = 0; c < mp->n_cols; c++) {
    if (!(p[c] > 0.0))
      continue;
    memcpy(s->alloc + s->n_allocs * N, mp->cols + c * N, N * sizeof *s->alloc);
    s->alloc_prob[s->n_allocs] = p[c];
    for (size_t i = 0; i < N; i++)
      s->expected_connections[i] += p[c] * (double)mp->cols[c * N + i];
    s->n_allocs++;
  }
  return NG_OK;
}

/* Frees every array of s (as separately allocated by this module) and zeroes it. */
static void clear_solution(ng_solution *s) {
  clear_attacker(s);
  free(s->alloc);
  free(s->alloc_prob);
  free(s->expected_connections);
  memset(s, 0, sizeof *s);
}

/* Checks that g carries what the compact solver needs. */
static int check_game(const ng_game *g, ng_error *err) {
  if (g->impact == NG_IMPACT_JOINT || !g->damage)
    return ng_error_set(err, NG_EUNSUPPORTED, "/solver/method",
                        "compact-lp needs a separable or signed impact; use matrix-lp or "
                        "fictitious-play for joint impact");
  if (g->n_targets == 0 || g->n_subsystems == 0 || g->n_levels == 0 || g->q <= 0)
    return ng_error_set(err, NG_EINVAL, "", "the game has no targets, subsystems or budget levels");
  size_t bytes;
  if (g->n_targets > (size_t)INT_MAX / 2 || g->n_levels > UINT32_MAX ||
      !ng_size_mul3(g->n_targets, g->n_levels, sizeof(double), &bytes))
    return ng_error_set(err, NG_ETOOBIG, "", "%zu targets are too many for the compact LP",
                        g->n_targets);
  for (size_t j = 0; j < g->n_targets; j++)
    if (g->target_subsystem[j] >= g->n_subsystems)
      return ng_error_set(err, NG_EINVAL, "", "target %zu names subsystem %zu of %zu", j,
                          g->target_subsystem[j], g->n_subsystems);
  return ng_game_check_table(g, err);
}

/* The column generation's memory, owned by ng_compact_solve so that it is freed also after a GLPK
 * error unwinds the solve. */
typedef struct cg_work {
  master mp;
  double *y, *e, *w;
  size_t *set;
  long *alloc;
} cg_work;

/* The column generation of ng_compact_solve (below), its memory in wk. */
static int column_generation(const ng_game *g, const ng_solver_params *p, double t0, cg_work *wk,
                             ng_solution *s, ng_error *err) {
  int rc;
  double limit = p && p->time_limit_s > 0.0 ? p->time_limit_s : INFINITY;
  if (p && p->deadline_s > 0.0 && p->deadline_s - t0 < limit)
    limit = p->deadline_s - t0; /* the request's deadline, when earlier */
  size_t n = g->n_targets, N = g->n_subsystems;
  master *mp = &wk->mp;
  double *y = wk->y = ng_calloc(n, sizeof *y);
  double *e = wk->e = ng_calloc(n, sizeof *e);
  size_t *set = wk->set = ng_calloc(g->K, sizeof *set);
  long *alloc = wk->alloc = ng_calloc(N, sizeof *alloc);
  rc = master_init(mp, g, err);
  if (rc == NG_OK && (!y || !e || !set || !alloc))
    rc = ng_error_set(err, NG_ENOMEM, "", "out of memory for the compact solver");
  /* Seeds: the equal allocation; best responses to uniform and to damage-weighted marginals. */
  if (rc == NG_OK) {
    equal_allocation(g, alloc);
    rc = master_add(mp, alloc, err);
  }
  for (int seed = 0; seed < 2 && rc == NG_OK; seed++) {
    double tot = 0.0;
    for (size_t j = 0; j < n; j++) {
      y[j] = seed == 0 ? 1.0 : fmax(g->damage[j * g->n_levels], 0.0);
      tot += y[j];
    }
    for (size_t j = 0; j < n; j++)
      y[j] = tot > 0.0 ? fmin(1.0, y[j] * (double)g->K / tot) : 0.0;
    if (isnan(ng_oracle_defender(g, y, alloc)))
      rc = ng_error_set(err, NG_ENOMEM, "", "out of memory in the defender oracle");
    else if (!master_has(mp, alloc))
      rc = master_add(mp, alloc, err);
  }
  double lower = -INFINITY, upper = INFINITY, gap = INFINITY;
  long iterations = 0;
  double tol_dj = CG_TOL_DJ;
  while (rc == NG_OK) {
    double remaining = limit - (ng_clock_s() - t0);
    if (remaining <= 0.0) {
      rc = ng_error_set(err, NG_ETIMEOUT, "/solver/time_limit_s",
                        "the compact LP exceeded its time limit after %ld iterations (gap %.3g); "
                        "raise time_limit_s or use fictitious-play",
                        iterations, gap);
      break;
    }
    rc = master_solve(mp, tol_dj, remaining, err);
    if (rc != NG_OK)
      break;
    iterations++;
    free(wk->w);
    double *w = wk->w = ng_calloc(mp->n_cols, sizeof *w);
    if (!w) {
      rc = ng_error_set(err, NG_ENOMEM, "", "out of memory reading %zu master columns", mp->n_cols);
      break;
    }
    master_read(mp, y, w);
    size_t k;
    ng_oracle_expected_damage(g, mp->cols, w, mp->n_cols, e);
    upper = ng_oracle_attacker(g, e, set, &k);
    lower = ng_oracle_defender(g, y, alloc);
    if (isnan(lower)) {
      rc = ng_error_set(err, NG_ENOMEM, "", "out of memory in the defender oracle");
      break;
    }
    gap = ng_gap_relative(lower, upper, mp->scale * (double)g->K);
    /* Near a value of 0 the relative gap is rounding noise: also stop at an absolute gap of a
     * few ulps of the payoff scale. */
    if (gap <= CG_TARGET_GAP || upper - lower <= CG_ABS_GAP * mp->scale * (double)g->K)
      break;
    if (master_has(mp, alloc)) {
      /* The best column is in the master but the simplex, within tol_dj, left it out: tighten
       * and re-solve from the same basis, down to CG_TOL_DJ_MIN; then report the gap reached. */
      if (tol_dj <= CG_TOL_DJ_MIN)
        break;
      tol_dj = fmax(tol_dj * 1e-2, CG_TOL_DJ_MIN);
      continue;
    }
    rc = master_add(mp, alloc, err);
  }
  if (rc == NG_OK)
    rc = ng_compact_decompose_marginals(y, n, g->K, s, err);
  if (rc == NG_OK)
    rc = fill_defender(mp, wk->w, s, err);
  if (rc == NG_OK) {
    s->value = glp_get_obj_val(mp->lp) * mp->scale;
    s->lower = lower;
    s->upper = upper;
    s->gap = gap > 0.0 ? gap : 0.0;
    s->exact = s->gap <= NG_EXACT_GAP;
    s->method = NG_METHOD_COMPACT_LP;
    s->iterations = iterations;
    s->elapsed_ms = (ng_clock_s() - t0) * 1e3;
  }
  return rc;
}

/* Runs column_generation under a GLPK error hook: an internal GLPK failure (its own out of
 * memory) frees the thread's GLPK environment, with the master's problem, and comes back here as
 * NG_ENUMERIC instead of aborting the process. Only wk (caller-owned memory) is used after a
 * longjmp(), so nothing is clobbered. */
static int guarded_column_generation(const ng_game *g, const ng_solver_params *p, double t0,
                                     cg_work *wk, ng_solution *s, ng_error *err) {
  jmp_buf jb;
  if (setjmp(jb)) {
    wk->mp.lp = NULL; /* freed with the environment */
    return ng_error_set(err, NG_ENUMERIC, NULL,
                        "GLPK failed internally (probably out of memory) in the compact LP");
  }
  glp_error_hook(ng_lp_glpk_error_hook, &jb);
  int rc = column_generation(g, p, t0, wk, s, err);
  glp_error_hook(NULL, NULL);
  return rc;
}

/* Column generation (DESIGN 2.4, issue 3). The master is the defender's LP restricted to a set of
 * allocations with the attacker's best response written compactly by LP duality:
 *   min K z + sum_j w_j  s.t.  z + w_j >= sum_a p_a D_j(a),  sum_a p_a = 1,  p, z, w >= 0.
 * Its value is the attacker's best response against the mixture p (an upper bound on the game
 * value); its target-row duals are attacker marginals y, and ng_oracle_defender(y) is the lower
 * bound min_a y.D(a) over all allocations and the column of least reduced cost. The loop adds
 * that column (warm start from the previous basis) until both bounds, recomputed from the
 * mixtures by the exact oracles, agree to CG_TARGET_GAP relative (or CG_ABS_GAP absolute near a
 * value of 0). If the best column is already in the master, the simplex tolerance is tightened
 * and the master re-solved; at CG_TOL_DJ_MIN the gap reached is reported and exact set from it
 * (measured: at most 1.5e-12 relative on 400 random games). Finite: there are finitely many
 * allocations and a column never enters twice. s->iterations counts master solves.
 * Errors: NG_EUNSUPPORTED (joint impact, pointer "/solver/method"), NG_EINVAL (empty game),
 * NG_ETOOBIG (a non-finite damage or payoff scale, ng_game_check_table), NG_ENUMERIC (GLPK
 * failure), NG_ENOMEM, NG_ETIMEOUT (pointer
 * "/solver/time_limit_s"; the earlier of start + time_limit_s and deadline_s, each <= 0 or p NULL
 * meaning none); s is then empty. */
int ng_compact_solve(const ng_game *g, const ng_solver_params *p, ng_solution *s, ng_error *err) {
  double t0 = ng_clock_s();
  memset(s, 0, sizeof *s);
  int rc = check_game(g, err);
  if (rc != NG_OK)
    return rc;
  cg_work wk;
  memset(&wk, 0, sizeof wk);
  rc = guarded_column_generation(g, p, t0, &wk, s, err);
  if (rc != NG_OK)
    clear_solution(s);
  master_free(&wk.mp);
  free(wk.y);
  free(wk.e);
  free(wk.set);
  free(wk.alloc);
  free(wk.w);
  return rc;
}
