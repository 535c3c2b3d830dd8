/* bench_solve.c: prints timings of the exact solvers, the large instance and fictitious play. */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/resource.h>
#include <time.h>

#include "base/alloc.h"
#include "game/enumerate.h"
#include "game/game.h"
#include "model/descriptor.h"
#include "model/model.h"
#include "rng.h"
#include "solve/baseline.h"
#include "solve/compact.h"
#include "solve/fictplay.h"
#include "solve/lp.h"
#include "solve/solve.h"

/* A random stable system: N subsystems of per states (the first third power), all differential
 * and attackable, A = -diag(1 + u) + coupling of row sum < 0.9 (Gershgorin-stable); cost weights
 * on every state, larger on power, so the equilibrium is mixed. */
static int random_model(ng_descriptor *d, ng_model *m, size_t N, size_t per, uint64_t seed) {
  ng_error err;
  ng_error_init(&err);
  size_t n = N * per;
  if (ng_descriptor_alloc(d, n, N, &err) != NG_OK)
    return -1;
  double coupling = 0.9 / (double)(n > 1 ? n - 1 : 1);
  double *A = ng_calloc2(n, n, sizeof *A);
  if (!A)
    return -1;
  for (size_t i = 0; i < N; i++) {
    snprintf(d->subsystems[i].name, NG_NAME_MAX, "sub%zu", i);
    d->subsystems[i].infra = i < (N + 2) / 3 ? NG_INFRA_POWER
                             : i % 2         ? NG_INFRA_GAS
                                             : NG_INFRA_WATER;
  }
  for (size_t i = 0; i < n; i++) {
    ng_state *s = &d->states[i];
    snprintf(s->name, NG_NAME_MAX, "x%zu", i);
    s->subsystem = i / per;
    s->infra = d->subsystems[s->subsystem].infra;
    s->cost_weight = (s->infra == NG_INFRA_POWER ? 1.0 : 0.3) * (0.5 + ng_test_lcg_uniform(&seed));
    s->attackable = true;
    d->E[i] = 0.5 + ng_test_lcg_uniform(&seed);
    for (size_t j = 0; j < n; j++)
      A[i * n + j] = i == j ? -(1.0 + ng_test_lcg_uniform(&seed))
                            : coupling * (2.0 * ng_test_lcg_uniform(&seed) - 1.0);
  }
  int rc = ng_descriptor_set_A_dense(d, A, &err);
  free(A);
  if (rc != NG_OK || ng_model_init(m, d, &err) != NG_OK) {
    fprintf(stderr, "model: %s\n", err.message);
    return -1;
  }
  return 0;
}

/* CPU seconds of this process: the machine is shared, so wall times can include waiting. */
static double cpu_s(void) {
  struct timespec ts;
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static double peak_rss_mib(void) {
  struct rusage ru;
  getrusage(RUSAGE_SELF, &ru);
  return (double)ru.ru_maxrss / 1024.0;
}

/* Best of `reps` runs of an exact auto solve including the damage tables (ng_game_init). */
static double whole_solve_ms(const ng_model *m, const ng_game_params *gp, int reps,
                             ng_solution *keep) {
  double best = INFINITY;
  for (int r = 0; r < reps; r++) {
    ng_error err;
    ng_error_init(&err);
    double t0 = ng_clock_s();
    ng_game g;
    ng_solution s;
    ng_solver_params sp;
    ng_solver_params_init(&sp);
    if (ng_game_init(&g, m, gp, &err) != NG_OK || ng_solve(&g, &sp, &s, &err) != NG_OK) {
      fprintf(stderr, "solve: %s (%s)\n", err.message, err.pointer);
      exit(1);
    }
    double ms = 1e3 * (ng_clock_s() - t0);
    best = fmin(best, ms);
    if (keep && r == reps - 1)
      *keep = s;
    else
      ng_solution_free(&s);
    ng_game_free(&g);
  }
  return best;
}

/* Best of `reps` runs of the whole solve with the paper's baselines (equal allocation, both
 * restricted games), the restricted games rebuilt from the model (rebuild != 0) or taken from the
 * full game's table. Prints the values once so the two ways can be compared. */
static double baselines_solve_ms(const ng_model *m, const ng_game_params *gp, int reps,
                                 int rebuild) {
  double best = INFINITY, vals[4] = {0};
  for (int r = 0; r < reps; r++) {
    ng_error err;
    ng_error_init(&err);
    double t0 = ng_clock_s();
    ng_game g;
    ng_solution s;
    ng_solver_params sp;
    ng_solver_params_init(&sp);
    ng_equal_baseline eq;
    bool ex;
    int rc = ng_game_init(&g, m, gp, &err);
    if (rc == NG_OK)
      rc = ng_solve(&g, &sp, &s, &err);
    if (rc == NG_OK)
      rc = ng_baseline_equal(&g, &s, &eq, &err);
    for (int k = 0; k < 2 && rc == NG_OK; k++) {
      ng_restriction res = k == 0 ? NG_RESTRICT_DEFEND_POWER_ONLY : NG_RESTRICT_ATTACK_POWER_ONLY;
      rc = rebuild ? ng_baseline_restricted(m, gp, res, &sp, &vals[2 + k], &ex, &err)
                   : ng_baseline_restricted_game(&g, res, &sp, &vals[2 + k], &ex, &err);
    }
    if (rc != NG_OK) {
      fprintf(stderr, "baselines: %s (%s)\n", err.message, err.pointer);
      exit(1);
    }
    best = fmin(best, 1e3 * (ng_clock_s() - t0));
    vals[0] = s.value;
    vals[1] = eq.vs_equilibrium;
    ng_solution_free(&s);
    ng_game_free(&g);
  }
  printf("  solve + baselines, restricted games %s: %.3f ms (best of %d); value %.12g, equal "
         "%.12g, defend-power %.12g, attack-power %.12g\n",
         rebuild ? "rebuilt from the model  " : "from the full game's table", best, reps, vals[0],
         vals[1], vals[2], vals[3]);
  return best;
}

static void paper_sized(void) {
  ng_descriptor d;
  ng_model m;
  if (random_model(&d, &m, 6, 2, 42) != 0)
    exit(1);
  ng_game_params gp;
  ng_game_params_init(&gp); /* K = 5, B = 12, q = 1 */
  ng_game g;
  ng_error err;
  ng_error_init(&err);
  if (ng_game_init(&g, &m, &gp, &err) != NG_OK) {
    fprintf(stderr, "game: %s\n", err.message);
    exit(1);
  }
  printf("paper-sized: %zu targets, %zu subsystems, K = %zu, B = %ld\n", g.n_targets,
         g.n_subsystems, g.K, g.B);

  /* The first build pays the kernel's first touch of ~12 MiB; later ones show the build itself. */
  ng_payoff_matrix pm;
  ng_solver_params sp;
  ng_solver_params_init(&sp);
  double first_ms = 0.0, best_build_ms = INFINITY;
  for (int r = 0; r < 5; r++) {
    double a = ng_clock_s();
    if (ng_payoff_matrix_build(&g, sp.matrix_limit_bytes, 0.0, &pm, &err) != NG_OK)
      exit(1);
    double ms = 1e3 * (ng_clock_s() - a);
    first_ms = r == 0 ? ms : first_ms;
    best_build_ms = fmin(best_build_ms, ms);
    if (r < 4)
      ng_payoff_matrix_free(&pm);
  }
  double t1 = ng_clock_s(), c1 = cpu_s();
  ng_lp_params lp;
  ng_lp_params_init(&lp);
  ng_matrix_solution ms;
  if (ng_lp_matrix_game(pm.P, pm.rows.n, pm.cols.n, &lp, &ms, &err) != NG_OK) {
    fprintf(stderr, "lp: %s\n", err.message);
    exit(1);
  }
  double t2 = ng_clock_s(), c2 = cpu_s();
  printf("  matrix %zu x %zu: build %.2f ms (first %.2f ms), matrix LP %.2f ms (cpu %.2f; %ld "
         "iterations, value %.12g, gap %.2e)\n",
         pm.rows.n, pm.cols.n, best_build_ms, first_ms, 1e3 * (t2 - t1), 1e3 * (c2 - c1),
         ms.iterations, ms.value, ms.gap);
  double v_lp = ms.value;
  ng_matrix_solution_free(&ms);

  double best = INFINITY, v_c = 0.0;
  for (int r = 0; r < 20; r++) {
    ng_solution s;
    double a = ng_clock_s();
    if (ng_compact_solve(&g, &sp, &s, &err) != NG_OK)
      exit(1);
    best = fmin(best, 1e3 * (ng_clock_s() - a));
    v_c = s.value;
    ng_solution_free(&s);
  }
  printf("  compact solve: %.3f ms (best of 20), value %.12g, |compact - matrix| / value = %.1e\n",
         best, v_c, fabs(v_c - v_lp) / fabs(v_lp));
  ng_solution s;
  double whole = whole_solve_ms(&m, &gp, 20, &s);
  printf("  whole exact solve incl. damage tables (auto): %.3f ms (best of 20), gap %.2e, %s\n",
         whole, s.gap, ng_method_name(s.method));
  ng_solution_free(&s);
  baselines_solve_ms(&m, &gp, 20, 1);
  baselines_solve_ms(&m, &gp, 20, 0);

  for (long it = 1000; it <= 100000; it *= 10) {
    ng_fictplay_params fp;
    ng_fictplay_params_init(&fp);
    fp.tolerance = 0.0;
    fp.max_iterations = it;
    fp.time_limit_s = 60.0;
    ng_fictplay_stats st;
    double a = ng_clock_s();
    if (ng_fictplay_implicit(&g, &fp, &s, &st, &err) != NG_OK)
      exit(1);
    double b = ng_clock_s();
    ng_fictplay_stats sm;
    ng_solution s2;
    if (ng_fictplay_listed(&g, &pm, &fp, &s2, &sm, &err) != NG_OK)
      exit(1);
    double c = ng_clock_s();
    printf("  fictitious play %6ld iterations: implicit gap %.3e (best bounds %.3e) %.0f ms; "
           "on the matrix gap %.3e (best %.3e) %.0f ms\n",
           it, st.gap, (st.best_upper - st.best_lower) / fabs(v_lp), 1e3 * (b - a), sm.gap,
           (sm.best_upper - sm.best_lower) / fabs(v_lp), 1e3 * (c - b));
    ng_solution_free(&s);
    ng_solution_free(&s2);
  }
  ng_payoff_matrix_free(&pm);
  ng_game_free(&g);
  ng_model_free(&m);
  ng_descriptor_free(&d);
}

static void large(void) {
  ng_descriptor d;
  ng_model m;
  if (random_model(&d, &m, 15, 4, 7) != 0)
    exit(1);
  ng_game_params gp;
  ng_game_params_init(&gp);
  gp.max_attacked = 8;
  gp.connections = 150;
  ng_game g;
  ng_error err;
  ng_error_init(&err);
  double t0 = ng_clock_s();
  if (ng_game_init(&g, &m, &gp, &err) != NG_OK) {
    fprintf(stderr, "game: %s\n", err.message);
    exit(1);
  }
  double t1 = ng_clock_s();
  ng_count ca, cc;
  ng_game_count_attacks(&g, &ca);
  ng_game_count_allocations(&g, &cc);
  printf("large: %zu targets, %zu subsystems, K = %zu, B = %ld: %s attack sets, %s allocations\n",
         g.n_targets, g.n_subsystems, g.K, g.B, ca.decimal, cc.decimal);
  ng_solver_params sp;
  ng_solver_params_init(&sp);
  ng_solution s;
  if (ng_solve(&g, &sp, &s, &err) != NG_OK) {
    fprintf(stderr, "solve: %s\n", err.message);
    exit(1);
  }
  double t2 = ng_clock_s();
  printf("  damage tables %.1f ms; exact solve (%s) %.1f ms, %ld iterations, gap %.2e, exact %s; "
         "%zu attack sets, %zu allocations in the support; peak RSS %.1f MiB\n",
         1e3 * (t1 - t0), ng_method_name(s.method), 1e3 * (t2 - t1), s.iterations, s.gap,
         s.exact ? "yes" : "no", s.n_attacks, s.n_allocs, peak_rss_mib());
  ng_solution_free(&s);
  ng_game_free(&g);
  ng_model_free(&m);
  ng_descriptor_free(&d);
}

int main(void) {
  paper_sized();
  large();
  return 0;
}
