/* test_sparse_reduction.c: the sparse index-1 reduction (UMFPACK, matrices applied and never
 * stored) against a dense reduction computed here with LAPACKE, and the damage table and
 * equilibrium value of the dense implementation, on the embedded gas-power-water example
 * (case118 + gaslib-40-E + Net3). */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>
#include <jansson.h>
#include <lapacke.h>
#include <math.h>
#include <stdbool.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "api/api.h"
#include "api/model_json.h"
#include "api/problem.h"
#include "api/wire.h"
#include "model/damage.h"
#include "model/model.h"

/* The damage tables of the dense implementation (main before A was sparse, 430a758) on
 * gas-power-water: every 5th attackable state, magnitude 1 and -0.5 alternately, detection times
 * 0.05, 0.2, 1 and 5 s; {state, D(0.05), D(0.2), D(1), D(5)}, separable then signed. */
typedef struct table_row {
  size_t state;
  double D[4];
} table_row;
static const double table_taus[4] = {0.05, 0.2, 1.0, 5.0};
static const table_row dense_separable[] = {
    {0, {16.748145575822882, 270.95862982716517, 7188.7130683248815, 167658.65435501272}},
    {5, {8.3802728439969894, 135.73692785605013, 3592.7734880498124, 83831.920407753423}},
    {10, {16.757826076048403, 271.37287787106624, 7156.6239075243384, 167674.81579640743}},
    {15, {8.3808458483626467, 135.77027079825325, 3592.4058920729494, 83847.858069059468}},
    {20, {16.764137630281994, 271.64115158262769, 7169.3607009138877, 167691.56860524465}},
    {25, {8.3810134266493286, 135.77521751876003, 3604.0203322087591, 83843.555803491196}},
    {30, {16.759442798792726, 271.44501312054081, 7283.808373442992, 167796.9917667727}},
    {35, {8.3821670222575708, 135.82835569021313, 3577.4752539601986, 83823.779249755302}},
    {40, {16.751559209888065, 271.08817151642251, 7329.095433016374, 167808.4824369468}},
    {45, {8.3795812592789005, 135.71221549120025, 3551.2973744196534, 83808.882112094667}},
    {50, {16.73985674337511, 270.56278107454506, 7373.287189794396, 167911.46676399952}},
    {55, {5.7212614146489118, 339.67320629992543, 40077.559270403464, 4154396.1896950011}},
    {60, {11.442522829297772, 679.34641259993589, 80150.039541722348, 8308785.7515921155}},
    {65, {5.7212614183746622, 339.67320648251984, 40075.643763035361, 4154396.8001392633}},
    {70, {11.442522829291013, 679.34641259465707, 80153.487627548035, 8308791.9088451471}},
    {75, {5.7212614101305688, 339.67320607670621, 40080.875004530557, 4154395.2327425242}},
    {80, {11.44252282928624, 679.34641259069645, 80155.776217826147, 8308789.5931923091}},
    {85, {5.7212614146477145, 339.67320629910432, 40081.499350187667, 4154397.1208176594}},
    {90, {11.442522832791202, 679.34641276596187, 80151.623955456365, 8308787.6955984952}},
    {95, {5.7212614146496934, 339.67320630069889, 40082.204647648781, 4154401.349171795}},
    {100, {11.442522829294472, 679.34641259783064, 80155.903243133333, 8308792.1720999898}},
    {105, {5.7212614146486516, 339.6732062999485, 40083.951602792244, 4154404.7876395606}},
    {228,
     {3.0864936726882523e-06, 0.00071735283259106021, 0.41890408226239478, 212.27519083870033}},
    {233,
     {1.3606791101131376e-07, 3.1759576417480409e-05, 0.018965713108612656, 10.660427829973241}},
    {238,
     {6.6623397737924957e-09, 1.5457931837175352e-06, 0.00089456382737063047, 0.4342654764374746}},
    {243,
     {1.1563344895277784e-13, 8.3059410330273189e-11, 2.4406225809174501e-07,
      0.00065951609386082413}},
    {248,
     {1.0805732083301845e-13, 1.4814577859974131e-10, 2.0092386445498101e-06,
      0.019564204593817719}},
    {253,
     {4.9730979742944351e-12, 4.5215531014886039e-09, 1.3287917768842874e-05, 0.03573087252848773}},
    {258,
     {6.2545981702422229e-14, 7.8134966882899212e-13, 3.2330058727967464e-10,
      4.1015366487738607e-06}},
    {263,
     {2.8436156425755722e-14, 2.2498985768836897e-12, 2.8136747159847751e-08,
      0.00037146795586255333}},
};
static const table_row dense_signed[] = {
    {0, {16.666666666707975, 266.66666667479706, 6666.6666670794666, 166666.66667716583}},
    {5, {-8.333333339430169, -133.33333340254703, -3333.333333583616, -83333.333338639364}},
    {10, {16.66666667485265, 266.66666676939769, 6666.6666671843032, 166666.66667725565}},
    {15, {-8.3333333333436936, -133.33333333546898, -3333.3333335388438, -83333.333338584634}},
    {20, {16.666666659527568, 266.66666658877153, 6666.6666670240302, 166666.66667709133}},
    {25, {-8.3333333333364603, -133.33333333402132, -3333.333333551765, -83333.333338565528}},
    {30, {16.666666666702383, 266.66666667366741, 6666.6666670891109, 166666.66667717934}},
    {35, {-8.3333333333558723, -133.33333333761632, -3333.3333335585426, -83333.333338597091}},
    {40, {16.666666666714509, 266.6666666760255, 6666.6666670855702, 166666.6666772067}},
    {45, {-8.3333333333511455, -133.33333333690862, -3333.3333335383481, -83333.333338597644}},
    {50, {16.666666673213285, 266.66666674863626, 6666.6666671616658, 166666.66667722529}},
    {55, {-5.721261414648894, -339.67320629992503, -40061.875591345539, -4154368.5647139046}},
    {60, {11.442522829297776, 679.34641259993668, 80123.751182620472, 8308737.1294277702}},
    {65, {-5.7212614183746267, -339.6732064825195, -40061.8755930525, -4154368.5647223364}},
    {70, {11.442522829291031, 679.34641259465718, 80123.751182234482, 8308737.1294256588}},
    {75, {-5.7212614101305785, -339.67320607670644, -40061.875588839735, -4154368.5647016969}},
    {80, {11.44252282928619, 679.34641259069667, 80123.751181768312, 8308737.1294231787}},
    {85, {-5.7212614146477225, -339.67320629910444, -40061.875591227392, -4154368.5647136825}},
    {90, {11.442522832791207, 679.34641276596244, 80123.751183828368, 8308737.1294333749}},
    {95, {-5.7212614146497005, -339.67320630069929, -40061.875591355085, -4154368.5647143004}},
    {100, {11.442522829294496, 679.34641259783075, 80123.751182723572, 8308737.1294278819}},
    {105, {-5.7212614146486596, -339.6732062999489, -40061.875591475444, -4154368.5647145221}},
    {228, {3.0864936939930164e-06, 0.00071735283208383075, 0.4189040822633403, 212.27519083888831}},
    {233,
     {-1.3606791110461663e-07, -3.1759576501206777e-05, -0.018965713103624673,
      -10.660427829941431}},
    {238,
     {-6.6623362957797204e-09, -1.5457932712955352e-06, -0.00089456382389132693,
      -0.43426547666732046}},
    {243,
     {-1.0692524113179737e-13, -8.3097814867355115e-11, -2.4406572262598052e-07,
      -0.00065951612903347061}},
    {248,
     {7.8903813441215204e-14, 1.4793253679742973e-10, 2.0092377730082707e-06,
      0.019564204300978168}},
    {253,
     {-4.96359243492648e-12, -4.5215124421058167e-09, -1.3287919232931918e-05,
      -0.035730872445099114}},
    {258,
     {3.7633547283473e-15, -3.3293484194565725e-13, -3.237258345298404e-10,
      -4.1012253798092464e-06}},
    {263,
     {-9.7209379353089646e-15, -2.0664529484906361e-12, -2.8137144152092762e-08,
      -0.00037146794329458936}},
};
/* The equilibrium value of the dense implementation: K = 5, a 5 s window, 1200 connections
 * in quanta of 100. */
static const double dense_value = 20.895650821657107;

/* Decodes and analyses the embedded example gas-power-water. */
static void load(ng_descriptor *d, ng_model *m) {
  json_t *net = json_pack("{s:s}", "example", "gas-power-water");
  assert_non_null(net);
  ng_problem p;
  ng_problem_init(&p);
  ng_network_info info;
  memset(&info, 0, sizeof info);
  assert_true(ng_api_decode_network(&p, net, "/network", d, &info));
  json_decref(info.diagnostics);
  ng_problem_clear(&p);
  json_decref(net);
  ng_error err;
  ng_error_init(&err);
  assert_int_equal(ng_model_init(m, d, &err), NG_OK);
}

/* The dense reduction of d as the model did it before A was sparse: A_aa by LAPACK dgetrf,
 * X = A_aa^-1 A_ad, S = A_aa^-1, F = E_d^-1 (A_dd - A_da X), G = E_d^-1 [I, -A_da S] (columns in
 * state order), H = [I; -X], J = [0; -S] (rows in state order). */
typedef struct dense {
  size_t n, nd, na;
  double *F, *G, *H, *J; /* nd x nd, nd x n, n x nd, n x n, row-major */
  double rcond;
} dense;

static double *zeros(size_t count) {
  double *p = calloc(count ? count : 1, sizeof *p);
  assert_non_null(p);
  return p;
}

static void dense_reduce(const ng_descriptor *d, dense *r) {
  size_t n = d->n, nd = 0, na = 0;
  size_t *diff = calloc(n, sizeof *diff), *alg = calloc(n, sizeof *alg);
  assert_non_null(diff);
  assert_non_null(alg);
  for (size_t i = 0; i < n; i++) {
    if (d->E[i] != 0.0)
      diff[nd++] = i;
    else
      alg[na++] = i;
  }
  double *A = zeros(n * n);
  for (size_t i = 0; i < n; i++)
    for (size_t q = d->A.rowptr[i]; q < d->A.rowptr[i + 1]; q++)
      A[i * n + d->A.col[q]] = d->A.val[q];
  double *Aaa = zeros(na * na), *X = zeros(na * nd), *S = zeros(na * na);
  lapack_int *ipiv = calloc(na ? na : 1, sizeof *ipiv);
  assert_non_null(ipiv);
  for (size_t a = 0; a < na; a++) {
    for (size_t b = 0; b < na; b++)
      Aaa[a * na + b] = A[alg[a] * n + alg[b]];
    for (size_t k = 0; k < nd; k++)
      X[a * nd + k] = A[alg[a] * n + diff[k]];
    S[a * na + a] = 1.0;
  }
  double anorm = 0.0;
  for (size_t b = 0; b < na; b++) {
    double s = 0.0;
    for (size_t a = 0; a < na; a++)
      s += fabs(Aaa[a * na + b]);
    anorm = fmax(anorm, s);
  }
  assert_int_equal(
      LAPACKE_dgetrf(LAPACK_ROW_MAJOR, (lapack_int)na, (lapack_int)na, Aaa, (lapack_int)na, ipiv),
      0);
  assert_int_equal(
      LAPACKE_dgecon(LAPACK_ROW_MAJOR, '1', (lapack_int)na, Aaa, (lapack_int)na, anorm, &r->rcond),
      0);
  assert_int_equal(LAPACKE_dgetrs(LAPACK_ROW_MAJOR, 'N', (lapack_int)na, (lapack_int)nd, Aaa,
                                  (lapack_int)na, ipiv, X, (lapack_int)nd),
                   0);
  assert_int_equal(LAPACKE_dgetrs(LAPACK_ROW_MAJOR, 'N', (lapack_int)na, (lapack_int)na, Aaa,
                                  (lapack_int)na, ipiv, S, (lapack_int)na),
                   0);
  /* one step of iterative refinement of X and S with residuals in long double: the reference's
   * forward error then approaches eps instead of eps cond(A_aa) (cond about 1e8 here) */
  for (int pass = 0; pass < 2; pass++) {
    size_t cols = pass ? na : nd;
    double *Y = pass ? S : X, *R = zeros(na * cols);
    for (size_t a = 0; a < na; a++)
      for (size_t c = 0; c < cols; c++) {
        long double s = pass ? (a == c ? 1.0 : 0.0) : A[alg[a] * n + diff[c]];
        for (size_t b = 0; b < na; b++)
          s -= (long double)A[alg[a] * n + alg[b]] * Y[b * cols + c];
        R[a * cols + c] = (double)s;
      }
    if (cols > 0)
      assert_int_equal(LAPACKE_dgetrs(LAPACK_ROW_MAJOR, 'N', (lapack_int)na, (lapack_int)cols, Aaa,
                                      (lapack_int)na, ipiv, R, (lapack_int)cols),
                       0);
    for (size_t k = 0; k < na * cols; k++)
      Y[k] += R[k];
    free(R);
  }
  r->n = n, r->nd = nd, r->na = na;
  r->F = zeros(nd * nd), r->G = zeros(nd * n), r->H = zeros(n * nd), r->J = zeros(n * n);
  for (size_t k = 0; k < nd; k++) {
    size_t ik = diff[k];
    double inv = 1.0 / d->E[ik];
    for (size_t l = 0; l < nd; l++) {
      double s = A[ik * n + diff[l]];
      for (size_t a = 0; a < na; a++)
        s -= A[ik * n + alg[a]] * X[a * nd + l];
      r->F[k * nd + l] = s * inv;
    }
    r->G[k * n + ik] = inv;
    for (size_t b = 0; b < na; b++) {
      double s = 0.0;
      for (size_t a = 0; a < na; a++)
        s += A[ik * n + alg[a]] * S[a * na + b];
      r->G[k * n + alg[b]] = -s * inv;
    }
    r->H[ik * nd + k] = 1.0;
  }
  for (size_t a = 0; a < na; a++) {
    for (size_t l = 0; l < nd; l++)
      r->H[alg[a] * nd + l] = -X[a * nd + l];
    for (size_t b = 0; b < na; b++)
      r->J[alg[a] * n + alg[b]] = -S[a * na + b];
  }
  free(diff);
  free(alg);
  free(A);
  free(Aaa);
  free(X);
  free(S);
  free(ipiv);
}

static void dense_free(dense *r) {
  free(r->F);
  free(r->G);
  free(r->H);
  free(r->J);
}

/* max |x - ref| / max |ref| over count entries (0 for an all-zero ref equal to x). */
static double rel_diff(const double *x, const double *ref, size_t count) {
  double top = 0.0, diff = 0.0;
  for (size_t k = 0; k < count; k++) {
    top = fmax(top, fabs(ref[k]));
    diff = fmax(diff, fabs(x[k] - ref[k]));
  }
  return top > 0.0 ? diff / top : diff;
}

static void test_sparse_reduction_matches_dense_lapacke_on_gas_power_water(void **state) {
  (void)state;
  ng_descriptor d;
  ng_model m;
  load(&d, &m);
  dense r;
  dense_reduce(&d, &r);
  size_t n = d.n, nd = m.nd;
  assert_int_equal(m.nd, r.nd);
  assert_int_equal(m.na, r.na);
  assert_true(m.na > 0 && m.nd > 0);
  /* F */
  double e = rel_diff(m.F, r.F, nd * nd);
  fprintf(stderr, "gas-power-water: %zu states (%zu differential), nnz(A) %zu, nnz(L + U) %zu\n", n,
          nd, d.A.nnz, m.lu_nnz);
  fprintf(stderr, "  F: %.2e relative to its largest entry\n", e);
  assert_true(e <= 1e-12);
  /* G and J column by column, H through x = H e_k */
  ng_model_work w;
  assert_int_equal(ng_model_work_init(&w, &m, NULL), NG_OK);
  double *g = zeros(nd), *ju = zeros(n), *x = zeros(n), *xd = zeros(nd);
  double gmax = 0.0, gdiff = 0.0, jmax = 0.0, jdiff = 0.0, hmax = 0.0, hdiff = 0.0;
  for (size_t j = 0; j < n; j++) {
    ng_model_input_state(&m, j, 1.0, g, ju, &w);
    for (size_t k = 0; k < nd; k++) {
      gmax = fmax(gmax, fabs(r.G[k * n + j]));
      gdiff = fmax(gdiff, fabs(g[k] - r.G[k * n + j]));
    }
    for (size_t i = 0; i < n; i++) {
      jmax = fmax(jmax, fabs(r.J[i * n + j]));
      jdiff = fmax(jdiff, fabs(ju[i] - r.J[i * n + j]));
    }
  }
  for (size_t k = 0; k < nd; k++) {
    memset(xd, 0, nd * sizeof *xd);
    xd[k] = 1.0;
    ng_model_output(&m, xd, NULL, x, &w);
    for (size_t i = 0; i < n; i++) {
      hmax = fmax(hmax, fabs(r.H[i * nd + k]));
      hdiff = fmax(hdiff, fabs(x[i] - r.H[i * nd + k]));
    }
  }
  double eg = gdiff / gmax, ej = jdiff / jmax, eh = hdiff / hmax;
  fprintf(stderr, "  G: %.2e, H: %.2e, J: %.2e\n", eg, eh, ej);
  assert_true(eg <= 1e-12);
  assert_true(eh <= 1e-12);
  assert_true(ej <= 1e-12);
  /* the weighted outputs Cy = c_i H_i */
  const ng_model_modes *mm = &m.modes;
  assert_true(mm->nw > 0);
  double cmax = 0.0, cdiff = 0.0;
  for (size_t q = 0; q < mm->nw; q++) {
    size_t i = mm->wout[q];
    double c = d.states[i].cost_weight;
    for (size_t k = 0; k < nd; k++) {
      cmax = fmax(cmax, fabs(c * r.H[i * nd + k]));
      cdiff = fmax(cdiff, fabs(mm->Cy[q * nd + k] - c * r.H[i * nd + k]));
    }
  }
  fprintf(stderr, "  Cy: %.2e; rcond %.3g (dgecon %.3g)\n", cdiff / cmax, m.rcond, r.rcond);
  assert_true(cdiff / cmax <= 1e-12);
  /* the example weighs differential states only: weigh every state, algebraic ones too, so that
   * Cy's transposed solves are compared as well */
  ng_descriptor d2;
  ng_model m2;
  assert_int_equal(ng_descriptor_copy(&d2, &d, NULL), NG_OK);
  for (size_t i = 0; i < n; i++)
    d2.states[i].cost_weight = 0.5 + (double)(i % 7) / 7.0;
  assert_int_equal(ng_model_init(&m2, &d2, NULL), NG_OK);
  assert_int_equal(m2.modes.nw, n);
  cmax = cdiff = 0.0;
  for (size_t i = 0; i < n; i++) {
    double c = d2.states[i].cost_weight;
    for (size_t k = 0; k < nd; k++) {
      cmax = fmax(cmax, fabs(c * r.H[i * nd + k]));
      cdiff = fmax(cdiff, fabs(m2.modes.Cy[i * nd + k] - c * r.H[i * nd + k]));
    }
  }
  fprintf(stderr, "  Cy with every state weighed: %.2e\n", cdiff / cmax);
  assert_true(cdiff / cmax <= 1e-12);
  ng_model_free(&m2);
  ng_descriptor_free(&d2);
  /* the condition estimate is dgecon's within the factor such estimators differ by */
  assert_true(m.rcond >= r.rcond / 10.0 && m.rcond <= r.rcond * 10.0);
  free(g);
  free(ju);
  free(x);
  free(xd);
  ng_model_work_free(&w);
  dense_free(&r);
  ng_model_free(&m);
  ng_descriptor_free(&d);
}

/* The states and magnitudes of the pinned tables: every 5th attackable state, 1 and -0.5. */
static size_t table_states(const ng_descriptor *d, size_t *st, double *mag) {
  size_t ns = 0, seen = 0;
  for (size_t i = 0; i < d->n; i++)
    if (d->states[i].attackable && seen++ % 5 == 0) {
      st[ns] = i;
      mag[ns] = ns % 2 ? -0.5 : 1.0;
      ns++;
    }
  return ns;
}

/* Each entry within 1e-9 of the dense one, relative to it or, for an entry below 1e-3 of its
 * column's largest (a damage no attacker weighs), to 1e-3 of that largest. */
static void check_table(const ng_model *m, ng_impact impact, const table_row *ref, size_t rows) {
  size_t st[64];
  double mag[64];
  size_t ns = table_states(m->d, st, mag);
  assert_int_equal(ns, rows);
  double *out = calloc(ns * 4, sizeof *out);
  assert_non_null(out);
  ng_error err;
  ng_error_init(&err);
  assert_int_equal(ng_damage_table(m, impact, st, mag, ns, table_taus, 4, out, &err), NG_OK);
  double worst = 0.0;
  for (int k = 0; k < 4; k++) {
    double colmax = 0.0;
    for (size_t r = 0; r < ns; r++)
      colmax = fmax(colmax, fabs(ref[r].D[k]));
    for (size_t r = 0; r < ns; r++) {
      assert_int_equal(st[r], ref[r].state);
      double scale = fmax(fabs(ref[r].D[k]), 1e-3 * colmax);
      double e = fabs(out[r * 4 + k] - ref[r].D[k]) / scale;
      worst = fmax(worst, e);
      if (e > 1e-9)
        fprintf(stderr, "state %zu tau %g: %.17g, dense %.17g\n", st[r], table_taus[k],
                out[r * 4 + k], ref[r].D[k]);
      assert_true(e <= 1e-9);
    }
  }
  fprintf(stderr, "  %s table: %.2e from the dense implementation's\n",
          impact == NG_IMPACT_SIGNED ? "signed" : "separable", worst);
  free(out);
}

static void test_damage_tables_equal_the_dense_implementations_on_gas_power_water(void **state) {
  (void)state;
  ng_descriptor d;
  ng_model m;
  load(&d, &m);
  assert_true(m.modes.usable);
  check_table(&m, NG_IMPACT_SEPARABLE, dense_separable,
              sizeof dense_separable / sizeof dense_separable[0]);
  check_table(&m, NG_IMPACT_SIGNED, dense_signed, sizeof dense_signed / sizeof dense_signed[0]);
  ng_model_free(&m);
  ng_descriptor_free(&d);
}

static void
test_equilibrium_value_equals_the_dense_implementations_on_gas_power_water(void **state) {
  (void)state;
  const char *body = "{\"network\": {\"example\": \"gas-power-water\"}, \"game\": "
                     "{\"max_attacked_states\": 5, \"window_s\": 5.0, \"connections\": 1200, "
                     "\"allocation_quantum\": 100}}";
  ng_api_config cfg;
  ng_api_config_init(&cfg);
  ng_api_response out = {0, false, NULL};
  ng_wire_handle(ng_wire_find("solve"), body, strlen(body), &cfg, &out);
  assert_int_equal(out.status, 200);
  json_t *v = json_object_get(out.body, "value");
  assert_true(json_is_number(v));
  double value = json_number_value(v);
  fprintf(stderr, "  value %.17g, dense %.17g\n", value, dense_value);
  assert_true(fabs(value - dense_value) <= 1e-9 * dense_value);
  json_decref(out.body);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_sparse_reduction_matches_dense_lapacke_on_gas_power_water),
      cmocka_unit_test(test_damage_tables_equal_the_dense_implementations_on_gas_power_water),
      cmocka_unit_test(test_equilibrium_value_equals_the_dense_implementations_on_gas_power_water),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
