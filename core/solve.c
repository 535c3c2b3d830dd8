/* solve.c: method dispatch, fallback to fictitious play, and the certificate of every answer. */
#include "solve.h"

#include "gap.h"

#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "clock.h"
#include "compact.h"
#include "enumerate.h"
#include "fictplay.h"
#include "lp.h"
#include "oracle.h"

void ng_solver_params_init(ng_solver_params *p) {
  p->method = NG_METHOD_AUTO;
  p->tolerance = NG_EXACT_GAP;
  p->time_limit_s = 10.0;
  p->max_iterations = 100000;
  p->matrix_limit_bytes = (size_t)256 << 20;
  p->allow_fallback = true;
  p->deadline_s = 0.0;
}

const char *ng_method_name(ng_method m) {
  switch (m) {
  case NG_METHOD_AUTO:
    return "auto";
  case NG_METHOD_MATRIX_LP:
    return "matrix-lp";
  case NG_METHOD_COMPACT_LP:
    return "compact-lp";
  case NG_METHOD_FICTITIOUS_PLAY:
    return "fictitious-play";
  }
  return "unknown";
}

void ng_solution_free(ng_solution *s) {
  if (!s)
    return;
  free(s->attack_size);
  free(s->attack_set);
  free(s->attack_prob);
  free(s->marginal);
  free(s->alloc);
  free(s->alloc_prob);
  free(s->expected_connections);
  memset(s, 0, sizeof *s);
}

/* calloc of count elements (at least one) with the product checked. */
static void *zalloc(size_t count, size_t size) {
  if (size != 0 && count > SIZE_MAX / size)
    return NULL;
  return calloc(count ? count : 1, size);
}

int ng_solution_alloc(ng_solution *s, size_t K, size_t n_attacks, size_t n_targets,
                      size_t n_subsystems, size_t n_allocs) {
  memset(s, 0, sizeof *s);
  size_t set_cells, alloc_cells;
  if ((K && n_attacks > SIZE_MAX / K) || (n_subsystems && n_allocs > SIZE_MAX / n_subsystems))
    return NG_ENOMEM;
  set_cells = n_attacks * K;
  alloc_cells = n_allocs * n_subsystems;
  s->K = K;
  s->n_attacks = n_attacks;
  s->n_targets = n_targets;
  s->n_subsystems = n_subsystems;
  s->n_allocs = n_allocs;
  s->attack_size = zalloc(n_attacks, sizeof *s->attack_size);
  s->attack_set = zalloc(set_cells, sizeof *s->attack_set);
  s->attack_prob = zalloc(n_attacks, sizeof *s->attack_prob);
  s->marginal = zalloc(n_targets, sizeof *s->marginal);
  s->alloc = zalloc(alloc_cells, sizeof *s->alloc);
  s->alloc_prob = zalloc(n_allocs, sizeof *s->alloc_prob);
  s->expected_connections = zalloc(n_subsystems, sizeof *s->expected_connections);
  if (!s->attack_size || !s->attack_set || !s->attack_prob || !s->marginal || !s->alloc ||
      !s->alloc_prob || !s->expected_connections) {
    ng_solution_free(s);
    return NG_ENOMEM;
  }
  return NG_OK;
}

/* Marginals and expected connections of the two mixtures of s. */
static void fill_summary(ng_solution *s) {
  for (size_t j = 0; j < s->n_targets; j++)
    s->marginal[j] = 0.0;
  for (size_t a = 0; a < s->n_attacks; a++)
    for (size_t r = 0; r < s->attack_size[a]; r++)
      s->marginal[s->attack_set[a * s->K + r]] += s->attack_prob[a];
  for (size_t i = 0; i < s->n_subsystems; i++)
    s->expected_connections[i] = 0.0;
  for (size_t b = 0; b < s->n_allocs; b++)
    for (size_t i = 0; i < s->n_subsystems; i++)
      s->expected_connections[i] += s->alloc_prob[b] * (double)s->alloc[b * s->n_subsystems + i];
}

/* Largest |x_k| of n values. */
static double max_abs(const double *x, size_t n) {
  double m = 0.0;
  for (size_t k = 0; k < n; k++)
    m = fmax(m, fabs(x[k]));
  return m;
}

/* lower, upper, gap (core/gap.h, floored at the payoff scale) and exact from the two
 * best-response payoffs. */
static void set_bounds(ng_solution *s, double lower, double upper, double payoff_scale) {
  s->lower = lower;
  s->upper = upper;
  s->gap = ng_gap_relative(lower, upper, payoff_scale);
  s->exact = s->gap <= NG_EXACT_GAP;
}

/* Index of the support's attack set a among the listed rows, or SIZE_MAX. */
static size_t find_row(const ng_attack_list *rows, const ng_solution *s, size_t a) {
  for (size_t r = 0; r < rows->n; r++)
    if (rows->size[r] == s->attack_size[a] &&
        memcmp(rows->set + r * rows->K, s->attack_set + a * s->K,
               s->attack_size[a] * sizeof *s->attack_set) == 0)
      return r;
  return SIZE_MAX;
}

static size_t find_col(const ng_alloc_list *cols, const ng_solution *s, size_t b) {
  size_t N = s->n_subsystems;
  for (size_t c = 0; c < cols->n; c++)
    if (memcmp(cols->alloc + c * N, s->alloc + b * N, N * sizeof *s->alloc) == 0)
      return c;
  return SIZE_MAX;
}

/* Certificate over listed strategies: upper = max over rows of the payoff against the defender
 * mixture, lower = min over columns against the attacker mixture; entries from pm->P when built,
 * else by ng_game_payoff (joint: one ng_damage_joint per pair, so slow on large games). */
static int certify_listed(const ng_game *g, const ng_payoff_matrix *pm, ng_solution *s,
                          ng_error *err) {
  size_t R = pm->rows.n, C = pm->cols.n, N = g->n_subsystems;
  size_t *ri = zalloc(s->n_attacks, sizeof *ri), *ci = zalloc(s->n_allocs, sizeof *ci);
  int rc = NG_OK;
  if (!ri || !ci) {
    rc = ng_error_set(err, NG_ENOMEM, "", "out of memory for the certificate");
    goto done;
  }
  if (pm->P) {
    for (size_t a = 0; a < s->n_attacks && rc == NG_OK; a++)
      if ((ri[a] = find_row(&pm->rows, s, a)) == SIZE_MAX)
        rc = ng_error_set(err, NG_EINVAL, "", "attack set %zu of the answer is not a strategy", a);
    for (size_t b = 0; b < s->n_allocs && rc == NG_OK; b++)
      if ((ci[b] = find_col(&pm->cols, s, b)) == SIZE_MAX)
        rc = ng_error_set(err, NG_EINVAL, "", "allocation %zu of the answer is not a strategy", b);
  }
  double upper = -INFINITY, lower = INFINITY;
  for (size_t r = 0; r < R && rc == NG_OK; r++) {
    double v = 0.0;
    for (size_t b = 0; b < s->n_allocs && rc == NG_OK; b++) {
      double x;
      if (pm->P)
        x = pm->P[r * C + ci[b]];
      else
        rc = ng_game_payoff(g, pm->rows.set + r * pm->rows.K, pm->rows.size[r], s->alloc + b * N,
                            &x, err);
      v += s->alloc_prob[b] * x;
    }
    upper = fmax(upper, v);
  }
  for (size_t c = 0; c < C && rc == NG_OK; c++) {
    double v = 0.0;
    for (size_t a = 0; a < s->n_attacks && rc == NG_OK; a++) {
      double x;
      if (pm->P)
        x = pm->P[ri[a] * C + c];
      else
        rc = ng_game_payoff(g, s->attack_set + a * s->K, s->attack_size[a], pm->cols.alloc + c * N,
                            &x, err);
      v += s->attack_prob[a] * x;
    }
    lower = fmin(lower, v);
  }
  if (rc == NG_OK)
    set_bounds(s, lower, upper, pm->P ? max_abs(pm->P, R * C) : ng_game_payoff_scale(g));
done:
  free(ri);
  free(ci);
  return rc;
}

int ng_solution_certify(const ng_game *g, ng_solution *s, ng_error *err) {
  if (s->n_targets != g->n_targets || s->n_subsystems != g->n_subsystems || s->K != g->K)
    return ng_error_set(err, NG_EINVAL, "", "the solution does not belong to this game");
  fill_summary(s);
  if (g->impact != NG_IMPACT_JOINT) {
    double *e = zalloc(g->n_targets, sizeof *e);
    size_t *set = zalloc(g->K, sizeof *set);
    long *alloc = zalloc(g->n_subsystems, sizeof *alloc);
    if (!e || !set || !alloc) {
      free(e);
      free(set);
      free(alloc);
      return ng_error_set(err, NG_ENOMEM, "", "out of memory for the certificate");
    }
    size_t k;
    ng_oracle_expected_damage(g, s->alloc, s->alloc_prob, s->n_allocs, e);
    double upper = ng_oracle_attacker(g, e, set, &k);
    double lower = ng_oracle_defender(g, s->marginal, alloc);
    free(e);
    free(set);
    free(alloc);
    if (isnan(lower)) {
      s->exact = false;
      return ng_error_set(err, NG_ENOMEM, "",
                          "out of memory for the defender's best response of the certificate");
    }
    set_bounds(s, lower, upper, ng_game_payoff_scale(g));
    return NG_OK;
  }
  ng_payoff_matrix pm;
  memset(&pm, 0, sizeof pm);
  int rc = ng_enumerate_attacks(g, &pm.rows, err);
  if (rc == NG_OK)
    rc = ng_enumerate_allocations(g, &pm.cols, err);
  if (rc == NG_OK)
    rc = certify_listed(g, &pm, s, err);
  ng_payoff_matrix_free(&pm);
  return rc;
}

/* Copies a matrix-game solution over pm into s: positive-probability strategies only,
 * probabilities clamped at 0 and renormalised (GLPK's duals can carry -1e-17 noise). */
static int matrix_to_solution(const ng_game *g, const ng_payoff_matrix *pm, const double *row,
                              const double *col, ng_solution *s, ng_error *err) {
  size_t R = pm->rows.n, C = pm->cols.n, N = g->n_subsystems, K = g->K;
  size_t na = 0, nd = 0;
  double sr = 0.0, sc = 0.0;
  for (size_t r = 0; r < R; r++)
    if (row[r] > 0.0) {
      na++;
      sr += row[r];
    }
  for (size_t c = 0; c < C; c++)
    if (col[c] > 0.0) {
      nd++;
      sc += col[c];
    }
  if (na == 0 || nd == 0)
    return ng_error_set(err, NG_ENUMERIC, "", "the matrix LP returned an empty mixture");
  if (ng_solution_alloc(s, K, na, g->n_targets, N, nd) != NG_OK)
    return ng_error_set(err, NG_ENOMEM, "", "out of memory for the solution");
  for (size_t r = 0, a = 0; r < R; r++) {
    if (!(row[r] > 0.0))
      continue;
    s->attack_size[a] = pm->rows.size[r];
    memcpy(s->attack_set + a * K, pm->rows.set + r * pm->rows.K,
           pm->rows.size[r] * sizeof *s->attack_set);
    s->attack_prob[a++] = row[r] / sr;
  }
  for (size_t c = 0, b = 0; c < C; c++) {
    if (!(col[c] > 0.0))
      continue;
    memcpy(s->alloc + b * N, pm->cols.alloc + c * N, N * sizeof *s->alloc);
    s->alloc_prob[b++] = col[c] / sc;
  }
  return NG_OK;
}

/* Seconds left before deadline (may be <= 0). */
static double remaining(double deadline) {
  return deadline - ng_clock_s();
}

/* The matrix LP over pm (built by the caller); sets value and iterations. */
static int run_matrix_lp(const ng_game *g, const ng_payoff_matrix *pm, double deadline,
                         ng_solution *s, ng_error *err) {
  ng_lp_params lp;
  ng_lp_params_init(&lp);
  lp.time_limit_s = remaining(deadline);
  if (lp.time_limit_s <= 0.0)
    return ng_error_set(err, NG_ETIMEOUT, "/solver/time_limit_s",
                        "the time limit passed before the matrix LP could start");
  ng_matrix_solution ms;
  memset(&ms, 0, sizeof ms);
  int rc = ng_lp_matrix_game(pm->P, pm->rows.n, pm->cols.n, &lp, &ms, err);
  if (rc != NG_OK)
    return rc;
  rc = matrix_to_solution(g, pm, ms.row, ms.col, s, err);
  if (rc == NG_OK) {
    s->value = ms.value;
    s->iterations = ms.iterations;
  }
  ng_matrix_solution_free(&ms);
  return rc;
}

/* Fictitious play with what is left of the time. Uses pm when given (joint impact); st gets the
 * run's bounds. */
static int run_fictplay(const ng_game *g, const ng_solver_params *p, const ng_payoff_matrix *pm,
                        double deadline, ng_solution *s, ng_fictplay_stats *st, ng_error *err) {
  ng_fictplay_params fp;
  ng_fictplay_params_init(&fp);
  fp.tolerance = p->tolerance;
  fp.max_iterations = p->max_iterations;
  fp.time_limit_s = remaining(deadline);
  fp.payoff_scale = g->impact != NG_IMPACT_JOINT ? ng_game_payoff_scale(g)
                    : pm && pm->P                ? max_abs(pm->P, pm->rows.n * pm->cols.n)
                                                 : 0.0;
  if (fp.time_limit_s <= 0.0)
    return ng_error_set(err, NG_ETIMEOUT, "/solver/time_limit_s",
                        "the time limit passed before fictitious play could start");
  if (g->impact != NG_IMPACT_JOINT)
    return ng_fictplay_implicit(g, &fp, s, st, err);
  return ng_fictplay_listed(g, pm, &fp, s, st, err);
}

/* Lists (and, when build_matrix, fills the matrix of) the joint game for fictitious play or the
 * matrix LP; refuses lists alone larger than the matrix limit. */
static int prepare_listed(const ng_game *g, const ng_solver_params *p, bool build_matrix,
                          double deadline, ng_payoff_matrix *pm, ng_error *err) {
  if (build_matrix)
    return ng_payoff_matrix_build(g, p->matrix_limit_bytes, remaining(deadline), pm, err);
  memset(pm, 0, sizeof *pm);
  int rc = ng_enumerate_attacks(g, &pm->rows, err);
  if (rc == NG_OK)
    rc = ng_enumerate_allocations(g, &pm->cols, err);
  if (rc == NG_OK) {
    double list_bytes = (double)pm->rows.n * (double)(g->K + 2) * sizeof(size_t) +
                        (double)pm->cols.n * (double)g->n_subsystems * sizeof(long);
    if (list_bytes > (double)p->matrix_limit_bytes)
      rc = ng_error_set(err, NG_ETOOBIG, "/solver/method",
                        "even the strategy lists of this joint game (%.1f MiB) exceed the matrix "
                        "limit of %.1f MiB; reduce the game or raise the limit",
                        list_bytes / 1048576.0, (double)p->matrix_limit_bytes / 1048576.0);
  }
  if (rc != NG_OK)
    ng_payoff_matrix_free(pm);
  return rc;
}

/* Whether the full payoff matrix of g fits the limit. */
static bool matrix_fits(const ng_game *g, size_t limit) {
  size_t R, C, bytes;
  ng_error quiet;
  ng_error_init(&quiet);
  return ng_payoff_matrix_bytes(g, &R, &C, &bytes, &quiet) == NG_OK && bytes <= limit;
}

static int check_params(const ng_solver_params *p, ng_error *err) {
  if (p->method < NG_METHOD_AUTO || p->method > NG_METHOD_FICTITIOUS_PLAY)
    return ng_error_set(err, NG_EINVAL, "/solver/method",
                        "method must be auto, matrix-lp, compact-lp or fictitious-play");
  if (!(p->tolerance >= 0.0) || !isfinite(p->tolerance))
    return ng_error_set(err, NG_EINVAL, "/solver/tolerance", "tolerance must be a number >= 0");
  if (!(p->time_limit_s > 0.0) || !isfinite(p->time_limit_s))
    return ng_error_set(err, NG_EINVAL, "/solver/time_limit_s",
                        "time_limit_s must be a finite number > 0");
  if (p->max_iterations < 1)
    return ng_error_set(err, NG_EINVAL, "/solver/max_iterations", "max_iterations must be >= 1");
  return NG_OK;
}

int ng_solve(const ng_game *g, const ng_solver_params *p, ng_solution *s, ng_error *err) {
  double start = ng_clock_s();
  memset(s, 0, sizeof *s);
  int rc = check_params(p, err);
  if (rc != NG_OK)
    return rc;
  double deadline = start + p->time_limit_s;
  if (p->deadline_s > 0.0 && p->deadline_s < deadline)
    deadline = p->deadline_s;
  /* A table that outgrew double precision cannot be certified by any method (nor by fallback). */
  if ((rc = ng_game_check_table(g, err)) != NG_OK)
    return rc;
  bool joint = g->impact == NG_IMPACT_JOINT;
  ng_method method = p->method;
  if (method == NG_METHOD_AUTO)
    method = !joint                                  ? NG_METHOD_COMPACT_LP
             : matrix_fits(g, p->matrix_limit_bytes) ? NG_METHOD_MATRIX_LP
                                                     : NG_METHOD_FICTITIOUS_PLAY;
  if (method == NG_METHOD_COMPACT_LP && joint)
    return ng_error_set(err, NG_EUNSUPPORTED, "/solver/method",
                        "compact-lp needs separable or signed impact; the joint impact is solved "
                        "by matrix-lp or fictitious-play");

  ng_payoff_matrix pm;
  memset(&pm, 0, sizeof pm);
  ng_fictplay_stats fp_stats;
  memset(&fp_stats, 0, sizeof fp_stats);
  ng_error attempt;
  ng_error_init(&attempt);
  bool lp_method = method == NG_METHOD_MATRIX_LP || method == NG_METHOD_COMPACT_LP;
  /* With fallback allowed an LP gets three quarters of the time: the rest is the fallback's. */
  double lp_share = p->allow_fallback ? 0.75 : 1.0;
  if (remaining(deadline) <= 0.0) {
    rc = ng_error_set(&attempt, NG_ETIMEOUT, "/solver/time_limit_s",
                      "the time limit of %g s passed before %s could start", p->time_limit_s,
                      ng_method_name(method));
  } else if (method == NG_METHOD_MATRIX_LP) {
    rc = ng_payoff_matrix_build(g, p->matrix_limit_bytes, remaining(deadline), &pm, &attempt);
    if (rc == NG_OK)
      rc = run_matrix_lp(g, &pm, ng_clock_s() + lp_share * remaining(deadline), s, &attempt);
  } else if (method == NG_METHOD_COMPACT_LP) {
    ng_solver_params cp = *p;
    cp.time_limit_s = lp_share * remaining(deadline);
    rc = cp.time_limit_s > 0.0 ? ng_compact_solve(g, &cp, s, &attempt)
                               : ng_error_set(&attempt, NG_ETIMEOUT, "/solver/time_limit_s",
                                              "the time limit passed before compact-lp started");
  } else {
    if (joint)
      rc = prepare_listed(g, p, matrix_fits(g, p->matrix_limit_bytes), deadline, &pm, &attempt);
    if (rc == NG_OK)
      rc = run_fictplay(g, p, &pm, deadline, s, &fp_stats, &attempt);
  }
  ng_method used = method;
  /* An LP that failed numerically or ran out of time falls back to fictitious play. */
  if (rc != NG_OK && lp_method && p->allow_fallback && (rc == NG_ENUMERIC || rc == NG_ETIMEOUT) &&
      remaining(deadline) > 0.0) {
    ng_solution_free(s);
    ng_error again;
    ng_error_init(&again);
    int rc2 = NG_OK;
    if (joint && !pm.rows.n)
      rc2 = prepare_listed(g, p, false, deadline, &pm, &again);
    if (rc2 == NG_OK)
      rc2 = run_fictplay(g, p, &pm, deadline, s, &fp_stats, &again);
    if (rc2 == NG_OK) {
      s->fallback = true;
      snprintf(s->fallback_reason, sizeof s->fallback_reason, "%s failed (%s): %.100s",
               ng_method_name(method), ng_strerror(rc), attempt.message);
      used = NG_METHOD_FICTITIOUS_PLAY;
      rc = NG_OK;
    }
  }
  if (rc != NG_OK) {
    ng_payoff_matrix_free(&pm);
    ng_solution_free(s);
    ng_error_set(err, attempt.code, attempt.pointer, "%s", attempt.message);
    return rc;
  }
  /* The certificate: from the built matrix when there is one, else from the oracles (joint:
   * by enumerating best responses). */
  double value = s->value;
  if (joint && !pm.P && used == NG_METHOD_FICTITIOUS_PLAY) {
    /* Without a matrix the run's last bounds are the exact best-response payoffs against its
     * mixtures: recomputing them would evaluate every joint damage of a row and a column again. */
    set_bounds(s, fp_stats.lower, fp_stats.upper, ng_game_payoff_scale(g));
  } else if (joint)
    rc = certify_listed(g, &pm, s, &attempt);
  else
    rc = ng_solution_certify(g, s, &attempt);
  fill_summary(s);
  ng_payoff_matrix_free(&pm);
  if (rc != NG_OK) {
    ng_solution_free(s);
    ng_error_set(err, attempt.code, attempt.pointer, "%s", attempt.message);
    return rc;
  }
  s->value = used == NG_METHOD_FICTITIOUS_PLAY ? 0.5 * (s->lower + s->upper) : value;
  /* The LP value carries the simplex's rounding (a few ulps); the certificate brackets the value
   * of the game, so a value outside it is moved onto the nearer bound. */
  if (s->value > s->upper)
    s->value = s->upper;
  if (s->value < s->lower)
    s->value = s->lower;
  s->method = used;
  s->elapsed_ms = 1e3 * (ng_clock_s() - start);
  return NG_OK;
}
