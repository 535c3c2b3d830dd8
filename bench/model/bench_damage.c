/* bench_damage.c: times a paper-sized damage table and joint damage on a random stable model. */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "game/enumerate.h"
#include "model/damage.h"
#include "model/model.h"
#include "model/response.h"
#include "rng.h"

#define NGEN 4
#define NBUS 6
#define N (2 * NGEN + NBUS + 8) /* 8 power differential, 6 buses, 2+2 gas, 2+2 water */
#define REPS 41

static uint64_t rng = 0x9e3779b97f4a7c15ULL;

/* Uniform in [lo, hi) from a fixed-seed xorshift. */
static double uni(double lo, double hi) {
  return lo + (hi - lo) * ng_test_xorshift_uniform(&rng);
}

static int cmp_double(const void *a, const void *b) {
  double x = *(const double *)a, y = *(const double *)b;
  return x < y ? -1 : x > y;
}

static double median(double *v, size_t n) {
  qsort(v, n, sizeof *v, cmp_double);
  return v[n / 2];
}

/* A swing-equation power network (4 generators on 6 buses in two subsystems with grid ties),
 * two gas and two water storage-junction pairs coupled into the generators' mechanical power,
 * random parameters: 12 differential and 10 algebraic states, 6 subsystems. */
static void build(ng_descriptor *d) {
  if (ng_descriptor_alloc(d, N, 6, NULL) != NG_OK)
    exit(1);
  const char *sub[6] = {"power-a", "power-b", "gas-a", "gas-b", "water-a", "water-b"};
  for (int k = 0; k < 6; k++) {
    snprintf(d->subsystems[k].name, NG_NAME_MAX, "%s", sub[k]);
    d->subsystems[k].infra = k < 2 ? NG_INFRA_POWER : k < 4 ? NG_INFRA_GAS : NG_INFRA_WATER;
  }
  /* phi = (delta_0..3, theta_0..5): Laplacian over 10 nodes */
  double L[10][10];
  memset(L, 0, sizeof L);
#define EDGE(a, b, s)                                                                              \
  do {                                                                                             \
    double s_ = (s);                                                                               \
    L[a][a] += s_;                                                                                 \
    L[b][b] += s_;                                                                                 \
    L[a][b] -= s_;                                                                                 \
    L[b][a] -= s_;                                                                                 \
  } while (0)
  int genbus[NGEN] = {0, 1, 3, 4};
  for (int g = 0; g < NGEN; g++)
    EDGE(g, NGEN + genbus[g], uni(3, 6));
  EDGE(NGEN + 0, NGEN + 1, uni(5, 15));
  EDGE(NGEN + 1, NGEN + 2, uni(5, 15));
  EDGE(NGEN + 2, NGEN + 0, uni(5, 15));
  EDGE(NGEN + 3, NGEN + 4, uni(5, 15));
  EDGE(NGEN + 4, NGEN + 5, uni(5, 15));
  EDGE(NGEN + 5, NGEN + 3, uni(5, 15));
  EDGE(NGEN + 2, NGEN + 5, uni(2, 5));
  L[NGEN + 0][NGEN + 0] += uni(2, 5); /* grid ties */
  L[NGEN + 3][NGEN + 3] += uni(2, 5);
  /* state order: delta_g, omega_g (8), theta_b (6), gas storage 2, gas junction 2, tank 2,
   * water junction 2 */
  size_t n = N;
  static double A[N * N];
  memset(A, 0, sizeof A);
  int col_phi[10];
  for (int g = 0; g < NGEN; g++)
    col_phi[g] = 2 * g;
  for (int b = 0; b < NBUS; b++)
    col_phi[NGEN + b] = 2 * NGEN + b;
  for (int g = 0; g < NGEN; g++) {
    size_t dl = 2 * g, om = 2 * g + 1;
    d->E[dl] = 1.0;
    A[dl * n + om] = 1.0;
    d->E[om] = uni(0.05, 0.2);
    A[om * n + om] = -uni(0.2, 1.0);
    for (int k = 0; k < 10; k++)
      A[om * n + col_phi[k]] -= L[g][k];
  }
  for (int b = 0; b < NBUS; b++) {
    size_t r = 2 * NGEN + b;
    for (int k = 0; k < 10; k++)
      A[r * n + col_phi[k]] -= L[NGEN + b][k];
  }
  size_t base = 2 * NGEN + NBUS;
  for (int p = 0; p < 4; p++) { /* gas a, gas b, water a, water b */
    size_t st = base + (p < 2 ? p : 4 + (p - 2)), jn = st + 2;
    double kin = uni(0.5, 2.0), kout = uni(0.5, 2.0);
    d->E[st] = uni(0.1, 0.5);
    A[st * n + st] = -kin;
    A[st * n + jn] = kin;
    A[jn * n + st] = kin;
    A[jn * n + jn] = -(kin + kout);
    /* the junction head moves the mechanical power of one generator of the matching area */
    size_t om = 2 * (size_t)(p % 2 == 0 ? 0 : 2) + 1 + (p >= 2 ? 2 : 0);
    A[om * n + jn] += uni(0.5, 2.0);
  }
  for (size_t i = 0; i < n; i++) {
    ng_state *s = &d->states[i];
    snprintf(s->name, NG_NAME_MAX, "x%zu", i);
    if (i < 2 * NGEN) {
      s->subsystem = (i / 2) < 2 ? 0 : 1;
      s->cost_weight = (i % 2) ? 1.0 : 0.5; /* omega and delta deviations cost */
    } else if (i < base) {
      s->subsystem = (i - 2 * NGEN) < 3 ? 0 : 1;
      s->cost_weight = (i - 2 * NGEN) % 3 == 0 ? 0.3 : 0.0; /* two bus angles */
    } else {
      size_t p = i - base; /* 0,1 gas st, 2,3 gas jn, 4,5 tanks, 6,7 water jn */
      s->subsystem = 2 + (p < 4 ? p % 2 : 2 + p % 2);
      s->infra = p < 4 ? NG_INFRA_GAS : NG_INFRA_WATER;
    }
    s->attackable = d->E[i] != 0.0;
  }
  if (ng_descriptor_set_A_dense(d, A, NULL) != NG_OK)
    exit(1);
}

int main(void) {
  ng_descriptor d;
  ng_model m;
  ng_error err;
  ng_error_init(&err);
  build(&d);
  double t0 = ng_clock_s();
  if (ng_model_init(&m, &d, &err) != NG_OK) {
    fprintf(stderr, "model: %s\n", err.message);
    return 1;
  }
  double t_model = ng_clock_s() - t0;
  printf("model: %zu states (%zu differential, %zu algebraic), spectral abscissa %.4f, %s, "
         "first init %.1f us\n",
         m.n, m.nd, m.na, m.spectral_abscissa, m.stable ? "stable" : "unstable", 1e6 * t_model);
  double times_init[REPS];
  for (int r = 0; r < REPS; r++) {
    ng_model m2;
    t0 = ng_clock_s();
    ng_model_init(&m2, &d, NULL);
    times_init[r] = ng_clock_s() - t0;
    ng_model_free(&m2);
  }
  printf("model init (validation, reduction, eigenvalues): median %.3f ms\n",
         1e3 * median(times_init, REPS));
  size_t states[12];
  double mag[12];
  for (size_t k = 0; k < 12; k++) {
    states[k] = m.diff[k];
    mag[k] = 1.0;
  }
  double taus_paper[7], taus_city[7], out[84], times[REPS];
  for (int k = 0; k < 7; k++) {
    taus_paper[k] = 5.0 / (k + 1);
    taus_city[k] = 5.0 / (100.0 * (k + 1));
  }
  struct {
    const char *name;
    ng_impact impact;
    const double *taus;
  } cases[3] = {{"separable, tau = 5/m s, m = 1..7", NG_IMPACT_SEPARABLE, taus_paper},
                {"separable, tau = 5/(100 m) s   ", NG_IMPACT_SEPARABLE, taus_city},
                {"signed,    tau = 5/m s, m = 1..7", NG_IMPACT_SIGNED, taus_paper}};
  for (int c = 0; c < 3; c++) {
    for (int r = 0; r < REPS; r++) {
      t0 = ng_clock_s();
      if (ng_damage_table(&m, cases[c].impact, states, mag, 12, cases[c].taus, 7, out, &err) !=
          NG_OK) {
        fprintf(stderr, "table: %s\n", err.message);
        return 1;
      }
      times[r] = ng_clock_s() - t0;
    }
    printf("damage table 12 states x 7 taus, %s: median %.3f ms (D_0(5 s) = %.10g)\n",
           cases[c].name, 1e3 * median(times, REPS), out[0]);
  }
  size_t js[5] = {m.diff[1], m.diff[3], m.diff[8], m.diff[9], m.diff[11]};
  double jm[5] = {1, -1, 1, 1, 1}, jt[5] = {5.0 / 3, 5.0 / 7, 1.0, 5.0 / 2, 5.0 / 6}, val = 0.0;
  for (int r = 0; r < REPS; r++) {
    t0 = ng_clock_s();
    if (ng_damage_joint(&m, js, jm, jt, 5, 5.0, &val, &err) != NG_OK) {
      fprintf(stderr, "joint: %s\n", err.message);
      return 1;
    }
    times[r] = ng_clock_s() - t0;
  }
  printf("joint damage, 5 attacked states, window 5 s: median %.3f ms (value %.10g)\n",
         1e3 * median(times, REPS), val);
  /* consistency: joint with one attack detected at the window end equals the separable D(T) */
  double T = 5.0, sep, joint;
  ng_damage_table(&m, NG_IMPACT_SEPARABLE, states, mag, 1, &T, 1, &sep, NULL);
  ng_damage_joint(&m, states, mag, &T, 1, T, &joint, NULL);
  printf("joint(one attack, tau = T) vs separable D(T): relative difference %.2e\n",
         fabs(joint - sep) / sep);
  /* responses: 100000 uniform samples over 10 s, attack on [1, 4) s (one exponential per step
   * length) against the same times sampled one call each (one exponential per sample) */
  enum { NS = 100000 };
  double *ts = malloc(NS * sizeof *ts), *xs = malloc((size_t)NS * m.n * sizeof *xs);
  double *u = calloc(m.n, sizeof *u), *x1 = malloc(m.n * sizeof *x1);
  if (!ts || !xs || !u || !x1)
    return 1;
  for (size_t k = 0; k < NS; k++)
    ts[k] = 10.0 * (double)k / (NS - 1);
  u[m.diff[0]] = 1.0;
  t0 = ng_clock_s();
  if (ng_response_sample(&m, u, 1.0, 4.0, ts, NS, xs, &err) != NG_OK) {
    fprintf(stderr, "response: %s\n", err.message);
    return 1;
  }
  double t_resp = ng_clock_s() - t0, worst = 0.0, scale = 0.0;
  t0 = ng_clock_s();
  for (size_t k = 0; k < NS; k += 100) {
    ng_response_sample(&m, u, 1.0, 4.0, &ts[k], 1, x1, NULL);
    for (size_t i = 0; i < m.n; i++) {
      worst = fmax(worst, fabs(x1[i] - xs[k * m.n + i]));
      scale = fmax(scale, fabs(x1[i]));
    }
  }
  double t_single = (ng_clock_s() - t0) * 100.0;
  printf("response, %d uniform samples: %.1f ms (sample by sample: about %.0f ms); max difference "
         "%.1e of the response\n",
         NS, 1e3 * t_resp, 1e3 * t_single, worst / scale);
  free(ts);
  free(xs);
  free(u);
  free(x1);
  ng_model_free(&m);
  ng_descriptor_free(&d);
  return 0;
}
