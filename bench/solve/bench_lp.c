/* bench_lp.c: prints matrix-game LP times on a paper-sized security game and on small games. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "game/enumerate.h"
#include "solve/lp.h"

#define TARGETS 12
#define SUBSYSTEMS 6
#define MAX_ATTACKED 5
#define CONNECTIONS 12

/* Damage of target t when its subsystem has m connections (detection after T/m, T = 1). */
static double damage(int t, long m) {
  double weight = 1.0 + 0.05 * (double)((t * 7) % 5);
  return weight * (1.0 - exp(-2.0 / (double)m));
}

static int n_sets;
static unsigned sets[2048]; /* bit masks of the attack sets, |set| <= MAX_ATTACKED */
static int n_allocs;
static long allocs[1024][SUBSYSTEMS];

static void enumerate_allocs(long *m, int sub, long used) {
  if (sub == SUBSYSTEMS) {
    for (int i = 0; i < SUBSYSTEMS; i++)
      allocs[n_allocs][i] = m[i];
    n_allocs++;
    return;
  }
  long left = SUBSYSTEMS - sub - 1; /* every later subsystem needs at least one */
  for (long k = 1; used + k + left <= CONNECTIONS; k++) {
    m[sub] = k;
    enumerate_allocs(m, sub + 1, used + k);
  }
}

/* Rows: attack sets (attacker maximises damage); columns: allocations (defender minimises). */
static double *security_matrix(void) {
  for (unsigned mask = 0; mask < (1u << TARGETS); mask++) {
    int bits = 0;
    for (unsigned v = mask; v; v &= v - 1)
      bits++;
    if (bits <= MAX_ATTACKED)
      sets[n_sets++] = mask;
  }
  long m[SUBSYSTEMS];
  enumerate_allocs(m, 0, 0);
  double *P = malloc((size_t)n_sets * (size_t)n_allocs * sizeof *P);
  if (!P)
    return NULL;
  for (int a = 0; a < n_sets; a++)
    for (int d = 0; d < n_allocs; d++) {
      double sum = 0.0;
      for (int t = 0; t < TARGETS; t++)
        if (sets[a] >> t & 1u)
          sum += damage(t, allocs[d][t / (TARGETS / SUBSYSTEMS)]);
      P[(size_t)a * (size_t)n_allocs + (size_t)d] = sum;
    }
  return P;
}

static void bench_security(int presolve) {
  double *P = security_matrix();
  if (!P) {
    fprintf(stderr, "out of memory\n");
    exit(1);
  }
  ng_lp_params p;
  ng_lp_params_init(&p);
  p.presolve = presolve;
  double best = INFINITY;
  ng_matrix_solution s;
  for (int rep = 0; rep < 5; rep++) {
    ng_error err;
    ng_error_init(&err);
    double t0 = ng_clock_s();
    int rc = ng_lp_matrix_game(P, (size_t)n_sets, (size_t)n_allocs, &p, &s, &err);
    double dt = ng_clock_s() - t0;
    if (rc != NG_OK) {
      fprintf(stderr, "solve failed: %s\n", err.message);
      exit(1);
    }
    if (dt < best)
      best = dt;
    if (rep < 4)
      ng_matrix_solution_free(&s);
  }
  size_t support_r = 0, support_c = 0;
  for (size_t i = 0; i < s.rows; i++)
    support_r += s.row[i] > 0.0;
  for (size_t j = 0; j < s.cols; j++)
    support_c += s.col[j] > 0.0;
  printf("security game %d x %d (presolve %s): %.1f ms (best of 5), value %.12g, gap %.2e, "
         "%ld iterations, supports %zu/%zu\n",
         n_sets, n_allocs, presolve ? "on" : "off", 1e3 * best, s.value, s.gap, s.iterations,
         support_r, support_c);
  ng_matrix_solution_free(&s);
  free(P);
  n_sets = n_allocs = 0;
}

/* A random game without structure: nothing is dominated, the simplex does all the work (GLPK
 * handles dense bases poorly: a random 1586 x 924 game does not finish within 10 s). */
static void bench_random_dense(void) {
  size_t m = 500, n = 400;
  double *P = malloc(m * n * sizeof *P);
  if (!P)
    exit(1);
  unsigned seed = 777u;
  for (size_t k = 0; k < m * n; k++) {
    seed = seed * 1103515245u + 12345u;
    P[k] = (double)(seed >> 16 & 0x7fff) / 32768.0;
  }
  ng_lp_params p;
  ng_lp_params_init(&p);
  ng_matrix_solution s;
  ng_error err;
  ng_error_init(&err);
  double t0 = ng_clock_s();
  int rc = ng_lp_matrix_game(P, m, n, &p, &s, &err);
  double dt = ng_clock_s() - t0;
  if (rc != NG_OK) {
    printf("random dense %zu x %zu: %s after %.1f ms\n", m, n, err.message, 1e3 * dt);
  } else {
    printf("random dense %zu x %zu: %.1f ms, gap %.2e, %ld iterations\n", m, n, 1e3 * dt, s.gap,
           s.iterations);
    ng_matrix_solution_free(&s);
  }
  free(P);
}

static void bench_small(void) {
  enum { GAMES = 20000 };
  unsigned seed = 12345u;
  double P[9];
  ng_lp_params p;
  ng_lp_params_init(&p);
  double worst_gap = 0.0;
  double t0 = ng_clock_s();
  for (int g = 0; g < GAMES; g++) {
    for (int k = 0; k < 9; k++) {
      seed = seed * 1103515245u + 12345u;
      P[k] = (double)(seed >> 16 & 0x7fff) / 32768.0 * 2.0 - 1.0;
    }
    ng_matrix_solution s;
    ng_error err;
    ng_error_init(&err);
    if (ng_lp_matrix_game(P, 3, 3, &p, &s, &err) != NG_OK) {
      fprintf(stderr, "3x3 solve failed: %s\n", err.message);
      exit(1);
    }
    if (s.gap > worst_gap)
      worst_gap = s.gap;
    ng_matrix_solution_free(&s);
  }
  double dt = ng_clock_s() - t0;
  printf("random 3x3 games: %.2f us per solve (%d games), worst gap %.2e\n", 1e6 * dt / GAMES,
         GAMES, worst_gap);
}

int main(void) {
  bench_security(0);
  bench_security(1);
  bench_small();
  bench_random_dense();
  return 0;
}
