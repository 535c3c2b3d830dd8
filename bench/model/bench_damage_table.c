/* bench_damage_table.c: the damage table of an imported or embedded network alone, as the solve
 * of bench_stages computes it (every attackable state, a 5 s window, 200 connections per subsystem
 * in quanta of 100: tau = 5 / (100 l), l = 1..N + 1 for N subsystems, and the equal allocation's
 * tau), with the analysis estimate and the analysis itself timed apart. Usage: bench_damage_table
 * NAME|FILE [STATES] (an embedded example's name or a file holding {"import": {...}}; STATES: only
 * the first so many attackable states, for a quick run). */
#include <jansson.h>
#include <stdbool.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "api/model_json.h"
#include "api/problem.h"
#include "base/clock.h"
#include "base/linalg.h"
#include "model/damage.h"
#include "model/model.h"

#define ESTIMATE_REPS 21

static int cmp_double(const void *a, const void *b) {
  double x = *(const double *)a, y = *(const double *)b;
  return x < y ? -1 : x > y;
}

/* The network member {"example": name} or {"import": ...} of argument arg (a new reference), or
 * NULL. */
static json_t *network_of(const char *arg) {
  if (!strchr(arg, '/') && !strstr(arg, ".json"))
    return json_pack("{s:s}", "example", arg);
  json_error_t je;
  json_t *doc = json_load_file(arg, 0, &je);
  json_t *imp = doc ? json_object_get(doc, "import") : NULL;
  json_t *net = imp ? json_pack("{s:O}", "import", imp) : NULL;
  json_decref(doc);
  return net;
}

int main(int argc, char **argv) {
  if (argc < 2) {
    fprintf(stderr, "usage: bench_damage_table NAME|FILE [STATES]\n");
    return 2;
  }
  ng_linalg_blas_single_thread(); /* as nashgridd and the CLI */
  size_t limit = argc > 2 ? (size_t)strtoul(argv[2], NULL, 10) : 0;
  bool every = argc > 3 && strcmp(argv[3], "all") == 0;
  json_t *net = network_of(argv[1]);
  if (!net) {
    fprintf(stderr, "%s: no {\"import\": ...} network\n", argv[1]);
    return 1;
  }
  ng_problem p;
  ng_problem_init(&p);
  ng_network_info info;
  memset(&info, 0, sizeof info);
  ng_descriptor d;
  double t0 = ng_clock_s();
  if (!ng_api_decode_network(&p, net, "/network", &d, &info)) {
    fprintf(stderr, "%s: %s\n", argv[1], p.detail);
    return 1;
  }
  double t_decode = ng_clock_s() - t0;
  json_decref(info.diagnostics);
  json_decref(net);
  double est[ESTIMATE_REPS], need = 0.0;
  for (int r = 0; r < ESTIMATE_REPS; r++) {
    t0 = ng_clock_s();
    need = ng_model_analysis_estimate_s(&d);
    est[r] = ng_clock_s() - t0;
  }
  qsort(est, ESTIMATE_REPS, sizeof *est, cmp_double);
  ng_model m;
  ng_error err;
  ng_error_init(&err);
  t0 = ng_clock_s();
  if (ng_model_init(&m, &d, &err) != NG_OK) {
    fprintf(stderr, "model: %s\n", err.message);
    return 1;
  }
  double t_model = ng_clock_s() - t0;
  /* the game's levels: B / q - (N - 1) with B = 200 N connections in quanta q = 100 */
  size_t n_sub = d.n_subsystems ? d.n_subsystems : 1, L = n_sub + 1, nt = L + 1;
  size_t *st = calloc(d.n, sizeof *st);
  double *mag = calloc(d.n, sizeof *mag), *taus = calloc(nt, sizeof *taus);
  if (!st || !mag || !taus)
    return 1;
  size_t ns = 0, n_alg = 0;
  for (size_t i = 0; i < d.n && (limit == 0 || ns < limit); i++)
    if (every || d.states[i].attackable) {
      n_alg += d.E[i] == 0.0;
      st[ns] = i;
      mag[ns++] = 1.0;
    }
  for (size_t l = 0; l < L; l++)
    taus[l] = 5.0 / (100.0 * (double)(l + 1));
  taus[L] = 5.0 * (double)n_sub / (200.0 * (double)n_sub);
  double *out = calloc(ns * nt, sizeof *out), steps = 0.0;
  if (!out || ng_damage_grid_steps(&m, taus[L] > taus[0] ? taus[L] : taus[0], &steps, &err))
    return 1;
  printf("%s: %zu states (%zu differential, %zu algebraic), %zu weighted outputs, %zu modes; "
         "decode %.2f s\n",
         argv[1], m.n, m.nd, m.na, m.modes.nw, m.modes.nm, t_decode);
  printf("  analysis estimate %.17g s, computed in median %.3f ms (min %.3f); analysis %.2f s\n",
         need, 1e3 * est[ESTIMATE_REPS / 2], 1e3 * est[0], t_model);
  /* the cost of one input (G u and J u, ng_model_input) of an algebraic state: one sparse solve */
  ng_model_work w;
  double *g = calloc(m.nd ? m.nd : 1, sizeof *g), *ju = calloc(m.n, sizeof *ju);
  if (!g || !ju || ng_model_work_init(&w, &m, &err) != NG_OK)
    return 1;
  t0 = ng_clock_s();
  for (size_t a = 0; a < m.na; a++)
    ng_model_input_state(&m, m.alg[a], 1.0, g, ju, &w);
  double t_input = m.na ? (ng_clock_s() - t0) / (double)m.na : 0.0;
  ng_model_work_free(&w);
  free(g);
  free(ju);
  printf("  input of an algebraic state (one sparse solve): %.3f ms\n", 1e3 * t_input);
  t0 = ng_clock_s();
  int rc = ng_damage_table(&m, NG_IMPACT_SEPARABLE, st, mag, ns, taus, nt, out, &err);
  double t_table = ng_clock_s() - t0;
  if (rc != NG_OK) {
    fprintf(stderr, "table: %s\n", err.message);
    return 1;
  }
  double sum = 0.0;
  for (size_t k = 0; k < ns * nt; k++)
    sum += out[k];
  printf("  damage table %zu states (%zu algebraic) x %zu taus, about %.0f grid steps: %.2f s "
         "(%.2f ms per state), sum of entries %.15g\n",
         ns, n_alg, nt, steps, t_table, 1e3 * t_table / (double)(ns ? ns : 1), sum);
  free(st);
  free(mag);
  free(taus);
  free(out);
  ng_model_free(&m);
  ng_descriptor_free(&d);
  ng_problem_clear(&p);
  return 0;
}
