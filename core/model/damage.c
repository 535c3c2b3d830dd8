/* damage.c: attack damage integrals (separable, signed, joint) on exact piecewise responses. */
#include "model/damage.h"

#include <cblas.h>
#include <complex.h>
#include <float.h>
#include <lapacke.h>
#include <math.h>
#include <stdbool.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "base/alloc.h"
#include "base/linalg.h"
#include "base/progress.h"
#include "model/expm.h"

/* Method.
 * Within a segment of constant input u the reduced state obeys x_d' = F x_d + g (g = G u) and the
 * weighted outputs y_i = c_i x_i = Cy_i x_d + e_i (Cy = c H, e = c J u) are exact combinations of
 * the modes of F. Two exact evaluators give y, y' and int_0^s y at any s:
 *  - spectral (fast path, used when the eigenvector matrix V of F has rcond >= EIG_RCOND_MIN):
 *    x_d(s) = V (e^{L s} a + s phi1(L s) b), a = V^-1 x_d(0), b = V^-1 g, phi functions evaluated
 *    by series near 0; error about eps / rcond(V) relative to the response's size;
 *  - Van Loan (fallback for defective or badly conditioned F): the augmented state
 *    z = [x_d; 1; int y] with z' = M z, stepped with exact block exponentials (Pade, expm.c), one
 *    exponential per distinct step length per segment and one per root iterate.
 * Sign changes: a time grid per segment starts with a tiny step of 1/(4096 rho) (rho = spectral
 * radius), so the sign just after a switch is resolved, and doubles each step (fast modes are
 * resolved while they are alive, and a response rising like t^k after the switch is cubic-like
 * on every step) up to h_max = min(L/16, 1/omega) (omega = largest |Im lambda|: at most about
 * a sixth of a period per step, so two roots cannot share a step). A step where a weighted output
 * changes sign is refined by safeguarded Newton on the exact expression; a step with the same sign
 * at both ends is bisected (to depth DIP_DEPTH) when the exact end values and derivatives allow a
 * dip to zero (the Hermite cubic comes within half of the smaller end value of zero). Each
 * sign-constant piece is integrated exactly (difference of the exact int y at its ends); a root
 * located to within delta changes the integral by about |y'| delta^2, far below 1e-9 relative.
 * Work saved without changing a result (tables are bitwise those of evaluating every point
 * afresh): the eigendecomposition and weighted outputs come from the model (ng_model_modes, made
 * once in ng_model_init); the grid depends on the model and the detection times only, so a
 * table computes the mode factors e^{lam t}, t phi1, t^2 phi2 at its grid times once for all its
 * states; roots and dips evaluate only the output concerned; segments from rest skip the zero
 * W a terms; a Bernstein bound rules out most dips before the sampled test.
 * The fast table (ng_damage_table; ng_damage_table_reference keeps the evaluator above as the
 * reference): an attack's response needs only b = V^-1 G u and the jump Dy u of its state, both
 * from one ng_model_input per state (one sparse solve for an algebraic state, none for a
 * differential one), and one solve with V gives the b of B_CHUNK states; the grid's factors are
 * laid out as real matrices once per table and each state's y, y', int y at every grid time is two
 * BLAS products (block_mix), whose W b terms are made in one contiguous pass from a transposed copy
 * of W's kept columns made once per table (16 nm nw bytes), a row of W b for mix_one only when
 * root refinement first reads it; and a weighted output within its rounding level ((nm + 2) eps of
 * the sizes of its modal terms) at both ends of a step is not refined: its sign there is rounding
 * noise (in northeast 97% of the roots the reference refines, each by some 30 bisections), and its
 * |.| integral over the step is below that level either way. Tables agree with the reference to
 * 1e-9 relative (tests). */

#define DIP_DEPTH 5
#define MAX_STEPS 2000000 /* grid steps per segment before NG_ETOOBIG */

typedef double complex cplx;

/* What a call reads: the model's weighted outputs and modal form (computed once in
 * ng_model_init; own holds them for a model that has none yet). */
typedef struct spec {
  const ng_model *m;
  size_t n, nd, nw;
  const size_t *wout;  /* nw weighted states */
  const double *csign; /* nw: sign of c_i, since c_i |x_i| = sign(c_i) |c_i x_i| */
  const double *Cy;    /* nw x nd */
  double rho, omega;
  int eigen;         /* the spectral evaluator is usable */
  size_t nm;         /* modes kept (one of each conjugate pair) */
  const cplx *lam;   /* nm */
  const double *wt;  /* nm: 1 for a real mode, 2 for a pair */
  const size_t *col; /* nm: column of V */
  const cplx *V;     /* nd x nd */
  const cplx *LU;    /* nd x nd, LU of V */
  const lapack_int *ipiv;
  const cplx *W; /* nw x nd: Cy V */
  double noise;  /* rounding level of an output as a fraction of its magnitude; 0: reference */
  int reference; /* the reference evaluator: no rounding floor, no blocked products */
  ng_model_modes own;
} spec;

/* One segment of constant input: an evaluator for y, y', int y from its start. */
typedef struct seg {
  const spec *sp;
  double *e;        /* nw: Dy u, the jump of the weighted outputs */
  double *g;        /* nd: G u */
  double *ju;       /* n: J u */
  ng_model_work mw; /* the model's solves */
  /* spectral */
  cplx *a, *b;           /* nd: V^-1 x0, V^-1 g */
  cplx *Wa, *Wb, *Wd;    /* nw x nm: W a, W b, W (a lam + b) per mode */
  cplx *fac;             /* 3 nm: e^{lam t}, t phi1(lam t), t^2 phi2(lam t) at one time */
  int rest;              /* the segment starts at rest (x0 = 0, so a = 0) */
  int wd_wb;             /* W d = W b, read from Wb (seg_start_rest), Wd not filled */
  double *LsT;           /* nk x nw: Re Wb, then -Im Wb of complex modes (gcache nk), transposed */
  double *AbsT;          /* nm x nw: |Wb| transposed */
  cplx *WT;              /* nm x nw: wt_k W[:, col_k], the kept columns of W transposed (blocked) */
  unsigned char *filled; /* nw: row i of Wb is filled (blocked: rows made when first read) */
  int lazy;              /* Wb rows are filled when first read (seg_start_rest with WT) */
  double *yo, *ypo, *iyo; /* nw: outputs of a one-output evaluation (Van Loan) */
  /* Van Loan */
  size_t N;       /* nd + 1 + nw */
  double *M;      /* N x N */
  double *Z;      /* N: augmented state at the current grid point */
  double *Zn;     /* N: at the next grid point */
  double *Zt;     /* N: scratch */
  double *X;      /* N x N: exp(M h) for the cached step */
  double *Xt;     /* N x N: scratch exponential */
  double *Mh;     /* N x N: scratch M h */
  double h_cache; /* step of X, or -1 */
  double *fx;     /* nd scratch */
} seg;

/* The mode factors (e^{lam t}, t phi1, t^2 phi2, 3 nm each) at the grid times of a table, shared
 * by all its single-state segments: they all start at rest and step on the same grid. */
typedef struct gcache {
  size_t n;  /* grid times */
  double *t; /* n */
  cplx *fac; /* n x 3 nm */
  /* The blocked form of the separable table (fast evaluator): the same factors as real matrices,
   * so that one matrix product gives every output at every grid time of a state. */
  size_t nk;    /* columns of R: Re of every mode, then Im of the complex ones (a real mode's Im
                   factors are exact zeros, left out) */
  double *R;    /* 3 n x nk: rows [Re P1, Im P1] at each time, then E, then P2 */
  double *Rabs; /* n x nm: |P1| */
  double *out;  /* 3 n x nw: y, then y', then int y, at each grid time */
  double *mg;   /* n x nw: a bound on the term sizes of y (mix_one's mg) */
} gcache;

static void spec_free(spec *sp) {
  ng_model_modes_free(&sp->own);
  memset(sp, 0, sizeof *sp);
}

/* Views the outputs and spectrum of m, computing them only for a model without them. NG_ENOMEM
 * on allocation failure; a failed or badly conditioned eigendecomposition only selects the Van
 * Loan evaluator. */
static int spec_init(spec *sp, const ng_model *m, ng_error *err) {
  memset(sp, 0, sizeof *sp);
  sp->m = m;
  sp->n = m->n;
  sp->nd = m->nd;
  const ng_model_modes *mm = &m->modes;
  bool fresh = mm->ready;
  /* the descriptor is borrowed: a cost weight changed since ng_model_init is honoured */
  for (size_t i = 0; fresh && i < m->n; i++)
    fresh = mm->cost_weight[i] == m->d->states[i].cost_weight;
  if (!fresh) {
    int rc = ng_model_modes_init(&sp->own, m, err);
    if (rc != NG_OK)
      return rc;
    mm = &sp->own;
  }
  sp->nw = mm->nw;
  sp->wout = mm->wout;
  sp->csign = mm->csign;
  sp->Cy = mm->Cy;
  sp->rho = mm->rho;
  sp->omega = mm->omega;
  sp->eigen = mm->usable;
  sp->nm = mm->nm;
  sp->lam = mm->lam;
  sp->wt = mm->wt;
  sp->col = mm->col;
  sp->V = mm->V;
  sp->LU = mm->LU;
  sp->ipiv = (const lapack_int *)mm->ipiv;
  sp->W = mm->W;
  /* a modal sum of nm terms is exact to within about (nm + 2) eps of the sum of their sizes */
  sp->noise = (double)(sp->nm + 2) * DBL_EPSILON;
  return NG_OK;
}

/* e^z, phi1(z) = (e^z - 1) / z and phi2(z) = (e^z - 1 - z) / z^2; series for |z| < 1 (error
 * below 1e-19), the recurrences otherwise (a few ulps). */
static void phis(cplx z, cplx *E, cplx *p1, cplx *p2) {
  *E = cexp(z);
  if (cabs(z) < 1.0) {
    /* term k of phi1 is z^k / (k+1)!, of phi2 z^k / (k+2)!; stop below 1e-17 (|z| < 1) */
    cplx t1 = 1.0, t2 = 0.5, term = 1.0; /* term = z^k / (k+1)! */
    for (int k = 1; k < 24; k++) {
      term *= z / (double)(k + 1);
      t1 += term;
      t2 += term / (double)(k + 2);
      if (fabs(creal(term)) + fabs(cimag(term)) < 1e-17)
        break;
    }
    *p1 = t1;
    *p2 = t2;
  } else {
    *p1 = (*E - 1.0) / z;
    *p2 = (*p1 - 1.0) / z;
  }
}

static void seg_free(seg *s) {
  free(s->e);
  free(s->g);
  free(s->ju);
  ng_model_work_free(&s->mw);
  free(s->a);
  free(s->b);
  free(s->Wa);
  free(s->Wb);
  free(s->Wd);
  free(s->fac);
  free(s->LsT);
  free(s->AbsT);
  free(s->WT);
  free(s->filled);
  free(s->yo);
  free(s->ypo);
  free(s->iyo);
  free(s->M);
  free(s->Z);
  free(s->Zn);
  free(s->Zt);
  free(s->X);
  free(s->Xt);
  free(s->Mh);
  free(s->fx);
  memset(s, 0, sizeof *s);
}

/* Allocates the evaluator buffers for sp once; segments reuse them. */
static int seg_alloc(seg *s, const spec *sp, ng_error *err) {
  memset(s, 0, sizeof *s);
  s->sp = sp;
  size_t nd = sp->nd, nw = sp->nw;
  s->e = ng_calloc(nw, sizeof(double));
  s->g = ng_calloc(nd, sizeof(double));
  s->ju = ng_calloc(sp->n, sizeof(double));
  s->fx = ng_calloc(nd, sizeof(double));
  s->yo = ng_calloc(nw, sizeof(double));
  s->ypo = ng_calloc(nw, sizeof(double));
  s->iyo = ng_calloc(nw, sizeof(double));
  int ok = s->e && s->g && s->ju && s->fx && s->yo && s->ypo && s->iyo &&
           ng_model_work_init(&s->mw, sp->m, NULL) == NG_OK;
  if (sp->eigen) {
    s->a = ng_calloc(nd, sizeof(cplx));
    s->b = ng_calloc(nd, sizeof(cplx));
    s->Wa = ng_calloc2(nw, sp->nm, sizeof(cplx));
    s->Wb = ng_calloc2(nw, sp->nm, sizeof(cplx));
    s->Wd = ng_calloc2(nw, sp->nm, sizeof(cplx));
    s->fac = ng_calloc2(sp->nm, 3, sizeof(cplx));
    ok = ok && s->a && s->b && s->Wa && s->Wb && s->Wd && s->fac;
  } else {
    s->N = nd + 1 + nw;
    s->M = ng_calloc2(s->N, s->N, sizeof(double));
    s->X = ng_calloc2(s->N, s->N, sizeof(double));
    s->Xt = ng_calloc2(s->N, s->N, sizeof(double));
    s->Mh = ng_calloc2(s->N, s->N, sizeof(double));
    s->Z = ng_calloc(s->N, sizeof(double));
    s->Zn = ng_calloc(s->N, sizeof(double));
    s->Zt = ng_calloc(s->N, sizeof(double));
    ok = ok && s->M && s->X && s->Xt && s->Mh && s->Z && s->Zn && s->Zt;
  }
  if (!ok) {
    seg_free(s);
    return ng_error_set_at(err, NG_ENOMEM, NG_BASE_NONE, "",
                           "out of memory for the damage evaluator");
  }
  return NG_OK;
}

/* Starts a segment from reduced state x0 (nd) under input u (n). */
static void seg_start(seg *s, const double *x0, const double *u) {
  const spec *sp = s->sp;
  const ng_model *m = sp->m;
  size_t nd = sp->nd, nw = sp->nw, nm = sp->nm;
  ng_model_input(m, u, s->g, s->ju, &s->mw);
  for (size_t i = 0; i < nw; i++)
    s->e[i] = m->d->states[sp->wout[i]].cost_weight * s->ju[sp->wout[i]];
  s->rest = 1;
  s->wd_wb = 0;
  s->lazy = 0;
  for (size_t k = 0; k < nd; k++)
    s->rest = s->rest && x0[k] == 0.0;
  if (sp->eigen) {
    if (nd == 0)
      return;
    for (size_t k = 0; k < nd; k++) {
      s->a[k] = x0[k];
      s->b[k] = s->g[k];
    }
    /* the _work form: no NaN scan of the nd x nd factors per call (they are the model's, finite) */
    LAPACKE_zgetrs_work(LAPACK_COL_MAJOR, 'N', (lapack_int)nd, 1, sp->LU, (lapack_int)nd, sp->ipiv,
                        s->a, (lapack_int)nd);
    LAPACKE_zgetrs_work(LAPACK_COL_MAJOR, 'N', (lapack_int)nd, 1, sp->LU, (lapack_int)nd, sp->ipiv,
                        s->b, (lapack_int)nd);
    for (size_t i = 0; i < nw; i++)
      for (size_t k = 0; k < nm; k++) {
        size_t c = sp->col[k];
        cplx w = sp->W[i * nd + c] * sp->wt[k];
        s->Wa[i * nm + k] = w * s->a[c];
        s->Wb[i * nm + k] = w * s->b[c];
        s->Wd[i * nm + k] = w * (s->a[c] * sp->lam[k] + s->b[c]);
      }
    return;
  }
  size_t N = s->N;
  memset(s->M, 0, N * N * sizeof *s->M);
  for (size_t k = 0; k < nd; k++) {
    memcpy(s->M + k * N, m->F + k * nd, nd * sizeof *s->M);
    s->M[k * N + nd] = s->g[k];
  }
  for (size_t i = 0; i < nw; i++) {
    memcpy(s->M + (nd + 1 + i) * N, sp->Cy + i * nd, nd * sizeof *s->M);
    s->M[(nd + 1 + i) * N + nd] = s->e[i];
  }
  memset(s->Z, 0, N * sizeof *s->Z);
  memcpy(s->Z, x0, nd * sizeof *s->Z);
  s->Z[nd] = 1.0;
  s->h_cache = -1.0;
}

/* The inputs of a single-state attack from rest (magnitude mag on state j): G u into g (nd) and
 * the jump of the weighted outputs Dy u into e (nw), from one ng_model_input (one solve with
 * A_aa when j is algebraic, none otherwise), as seg_start computes them. */
static void rest_input(seg *s, size_t j, double mag, double *g, double *e) {
  const spec *sp = s->sp;
  const ng_model *m = sp->m;
  ng_model_input_state(m, j, mag, g, s->ju, &s->mw);
  for (size_t i = 0; i < sp->nw; i++)
    e[i] = m->d->states[sp->wout[i]].cost_weight * s->ju[sp->wout[i]];
}

/* Row i of W b for a segment from rest: wt_k W[i, col_k] b[col_k] for each kept mode k, the
 * same products as seg_start's (W d = W b is read from the same row: wd_wb). */
static void wb_row(seg *s, size_t i) {
  const spec *sp = s->sp;
  size_t nd = sp->nd, nm = sp->nm;
  const cplx *wi = sp->W + i * nd;
  cplx *wb = s->Wb + i * nm;
  for (size_t k = 0; k < nm; k++) {
    size_t c = sp->col[k];
    wb[k] = wi[c] * sp->wt[k] * s->b[c];
  }
}

/* Starts a single-state segment from rest (fast evaluator, spectral only) given b = V^-1 G u (nd)
 * and the outputs' jump e (nw) of its input, both computed for a chunk of states at once
 * (rest_input, then one solve with V for all their b). With the blocked form (s->WT, LsT, AbsT)
 * fills only LsT and AbsT, from the table's transposed W in one contiguous pass (the complex
 * product written out as the compiler forms it, re = ac - bd and im = ad + bc, without its NaN
 * recovery: the factors are finite, so the terms are bitwise those of wb_row); the rows of W b
 * that root refinement reads are then made when first read (seg_row). Otherwise fills every row
 * of W b as seg_start does (W a = 0, W d = W b). */
static void seg_start_rest(seg *s, const cplx *b, const double *e) {
  const spec *sp = s->sp;
  size_t nd = sp->nd, nw = sp->nw, nm = sp->nm;
  memcpy(s->e, e, nw * sizeof *s->e);
  s->rest = 1;
  s->wd_wb = 1;
  memcpy(s->b, b, nd * sizeof *s->b);
  memset(s->a, 0, nd * sizeof *s->a);
  s->lazy = s->WT != NULL;
  if (!s->lazy) {
    for (size_t i = 0; i < nw; i++)
      wb_row(s, i);
    return;
  }
  memset(s->filled, 0, nw * sizeof *s->filled);
  size_t q = nm; /* the next row of an imaginary part: complex modes only, as gcache's R */
  for (size_t k = 0; k < nm; k++) {
    const cplx *wk = s->WT + k * nw;
    double br = creal(b[sp->col[k]]), bi = cimag(b[sp->col[k]]);
    double *re = s->LsT + k * nw, *ab = s->AbsT + k * nw;
    double *im = cimag(sp->lam[k]) != 0.0 ? s->LsT + q++ * nw : NULL;
    for (size_t i = 0; i < nw; i++) {
      double wr = creal(wk[i]), wi = cimag(wk[i]), vr = wr * br - wi * bi, vi = wr * bi + wi * br;
      re[i] = vr;
      if (im)
        im[i] = -vi;
      ab[i] = fabs(vr) + fabs(vi); /* >= |v|: a bound, without hypot's cost */
    }
  }
}

/* Makes row i of W b when it is filled on first read (seg_start_rest's blocked form). */
static inline void seg_row(seg *s, size_t i) {
  if (s->lazy && !s->filled[i]) {
    wb_row(s, i);
    s->filled[i] = 1;
  }
}

/* Outputs y, y', int y of an augmented Van Loan state z. */
static void vl_outputs(seg *s, const double *z, double *y, double *yp, double *iy) {
  const spec *sp = s->sp;
  size_t nd = sp->nd, nw = sp->nw;
  ng_linalg_matvec(nd, nd, sp->m->F, z, s->fx);
  for (size_t k = 0; k < nd; k++)
    s->fx[k] += s->g[k];
  for (size_t i = 0; i < nw; i++) {
    const double *c = sp->Cy + i * nd;
    double v = s->e[i], dv = 0.0;
    for (size_t k = 0; k < nd; k++) {
      v += c[k] * z[k];
      dv += c[k] * s->fx[k];
    }
    y[i] = v;
    yp[i] = dv;
    iy[i] = z[nd + 1 + i];
  }
}

/* exp(M h) into out (N x N). */
static int vl_exp(seg *s, double h, double *out, ng_error *err) {
  size_t NN = s->N * s->N;
  for (size_t k = 0; k < NN; k++)
    s->Mh[k] = s->M[k] * h;
  return ng_expm(s->Mh, s->N, out, err);
}

/* Re(a b + c d), computed as the real part of the complex expression is (no NaN recovery needed:
 * all factors are finite). */
static inline double re2(cplx a, cplx b, cplx c, cplx d) {
  return (creal(a) * creal(b) - cimag(a) * cimag(b)) + (creal(c) * creal(d) - cimag(c) * cimag(d));
}

static inline double re1(cplx a, cplx b) {
  return creal(a) * creal(b) - cimag(a) * cimag(b);
}

/* The mode factors at time t into fac (3 nm): E = e^{lam t}, P1 = t phi1(lam t),
 * P2 = t^2 phi2(lam t). */
static void mode_factors(const spec *sp, double t, cplx *fac) {
  size_t nm = sp->nm;
  cplx *E = fac, *P1 = fac + nm, *P2 = fac + 2 * nm;
  for (size_t k = 0; k < nm; k++) {
    cplx p1, p2;
    phis(sp->lam[k] * t, &E[k], &p1, &p2);
    P1[k] = p1 * t;
    P2[k] = p2 * t * t;
  }
}

/* y, y', int y of output i at time t from the mode factors at t (spectral evaluator), and *mg
 * the sum of the sizes of the terms of y: its rounding error is about s->sp->noise * *mg. */
static inline void mix_one(seg *s, size_t i, const cplx *fac, double t, double *y, double *yp,
                           double *iy, double *mg) {
  size_t nm = s->sp->nm;
  const cplx *E = fac, *P1 = fac + nm, *P2 = fac + 2 * nm;
  seg_row(s, i);
  const cplx *wa = s->Wa + i * nm, *wb = s->Wb + i * nm;
  const cplx *wd = s->wd_wb ? wb : s->Wd + i * nm;
  double v = s->e[i], dv = 0.0, iv = s->e[i] * t, m = fabs(s->e[i]);
  if (s->rest) {
    /* a = 0: the W a terms are zeros and change no sum (up to the sign of a zero) */
    for (size_t k = 0; k < nm; k++) {
      double term = re1(wb[k], P1[k]);
      v += term;
      m += fabs(term);
      dv += re1(wd[k], E[k]);
      iv += re1(wb[k], P2[k]);
    }
  } else {
    for (size_t k = 0; k < nm; k++) {
      double term = re2(wa[k], E[k], wb[k], P1[k]);
      v += term;
      m += fabs(term);
      dv += re1(wd[k], E[k]);
      iv += re2(wa[k], P1[k], wb[k], P2[k]);
    }
  }
  *y = v;
  *yp = dv;
  *iy = iv;
  *mg = m;
}

/* All outputs at time t from the mode factors at t, with their term sizes (mg, NULL: not
 * wanted). */
static void mix_all(seg *s, const cplx *fac, double t, double *y, double *yp, double *iy,
                    double *mg) {
  double m;
  for (size_t i = 0; i < s->sp->nw; i++)
    mix_one(s, i, fac, t, &y[i], &yp[i], &iy[i], mg ? &mg[i] : &m);
}

/* y, y', int_0^t y at time t of the segment, with the outputs' term sizes into mg (mix_one; 0
 * from the Van Loan evaluator; NULL: not wanted); base is the grid time whose augmented state is
 * in s->Z (Van Loan only). With x_end (nd) not NULL also writes x_d(t). */
static int seg_eval(seg *s, double base, double t, double *y, double *yp, double *iy, double *mg,
                    double *x_end, ng_error *err) {
  const spec *sp = s->sp;
  size_t nd = sp->nd, nm = sp->nm;
  if (sp->eigen) {
    mode_factors(sp, t, s->fac);
    mix_all(s, s->fac, t, y, yp, iy, mg);
    if (x_end) {
      const cplx *E = s->fac, *P1 = s->fac + nm;
      for (size_t r = 0; r < nd; r++) {
        double v = 0.0;
        for (size_t k = 0; k < nm; k++) {
          size_t c = sp->col[k];
          v += sp->wt[k] * creal(sp->V[r * nd + c] * (s->a[c] * E[k] + s->b[c] * P1[k]));
        }
        x_end[r] = v;
      }
    }
    return NG_OK;
  }
  int rc = vl_exp(s, t - base, s->Xt, err);
  if (rc != NG_OK)
    return rc;
  ng_linalg_matvec(s->N, s->N, s->Xt, s->Z, s->Zt);
  vl_outputs(s, s->Zt, y, yp, iy);
  if (mg)
    memset(mg, 0, sp->nw * sizeof *mg);
  if (x_end)
    memcpy(x_end, s->Zt, nd * sizeof *x_end);
  return NG_OK;
}

/* Output i alone at time t (root refinement and dip bisection): the same values seg_eval gives
 * for it, without mixing the other outputs; *mg its term size (0 from Van Loan). */
static int seg_eval1(seg *s, size_t i, double base, double t, double *y, double *yp, double *iy,
                     double *mg, ng_error *err) {
  if (s->sp->eigen) {
    mode_factors(s->sp, t, s->fac);
    mix_one(s, i, s->fac, t, y, yp, iy, mg);
    return NG_OK;
  }
  int rc = seg_eval(s, base, t, s->yo, s->ypo, s->iyo, NULL, NULL, err);
  *mg = 0.0;
  *y = s->yo[i];
  *yp = s->ypo[i];
  *iy = s->iyo[i];
  return rc;
}

/* Scratch per segment run: end values and the per-output accumulators. */
typedef struct run {
  double *ya, *da, *ia; /* at the step start */
  double *yb, *db, *ib; /* at the step end */
  double *prev_i, *cum; /* per output: int y at the last split, |.| integral up to it */
  double *ma, *mb;      /* term sizes of y at the step start and end (seg_eval's mg) */
  const double *csign;  /* per output: sign of its cost weight */
  double *buf;          /* owns all of the above arrays (they are swapped around) */
  double deadline;      /* absolute (ng_clock_s), 0: none */
  unsigned ticks;       /* grid steps since the run began: the clock is read every 256 */
  char what[160];       /* what is being computed, for the timeout message */
} run;

double ng_damage_clock_s(void) {
  return ng_clock_s();
}

/* NG_ETIMEOUT (at the deadline, NG_BASE_DEADLINE, the message naming w->what) when the deadline
 * of w has passed, else NG_OK. */
static int run_check(run *w, ng_error *err) {
  if (!ng_deadline_passed(w->deadline))
    return NG_OK;
  return ng_error_timeout(err,
                          "the time limit passed while computing %s; raise solver.time_limit_s or "
                          "make the game smaller (a shorter game.window_s, fewer connections or a "
                          "larger allocation_quantum)",
                          w->what[0] ? w->what : "attack damages");
}

/* Every 256th call reads the clock: NG_ETIMEOUT (with w->what in the message) once the deadline
 * of w has passed or the work was cancelled (base/progress.h), else NG_OK. */
static int run_tick(run *w, ng_error *err) {
  if ((++w->ticks & 255u) != 0)
    return NG_OK;
  return run_check(w, err);
}

/* True when the exact end values and slopes leave room for a double root (a dip to zero) inside
 * a step of length h whose ends have the same sign (or a zero end). */
static int dip_possible(double ya, double yb, double da, double db, double h) {
  if (ya == 0.0 && yb == 0.0)
    return 0; /* no information and nothing to integrate at either end */
  /* slopes that move y by less than 1e-9 of the other end over the step are rounding noise */
  if (ya == 0.0)
    return (yb > 0 ? da : -da) * h < -1e-9 * fabs(yb);
  if (yb == 0.0)
    return (ya > 0 ? db : -db) * h > 1e-9 * fabs(ya);
  double sg = ya > 0 ? 1.0 : -1.0;
  double ma = sg * ya, mb = sg * yb, sa = sg * da * h, sb = sg * db * h;
  if (sa >= 0.0 && sb <= 0.0)
    return 0;
  /* a predicted undershoot below half the smaller end value, unless it is negligible against the
   * larger end value (a function rising from near zero, like t^3 after a switch) */
  double floor_v = 0.5 * (ma < mb ? ma : mb), big = ma > mb ? ma : mb;
  /* Quick exclusion: the cubic lies above its smallest Bernstein coefficient (ma, ma + sa/3,
   * mb - sb/3, mb), so when that is above the threshold by more than the rounding of the sampled
   * values below, none of the samples can pass the test (the answer is the same as sampling). */
  double b1 = ma + sa / 3.0, b2 = mb - sb / 3.0, lo = b1 < b2 ? b1 : b2;
  if (lo - floor_v >= -1e-9 * big + 1e-14 * (ma + mb + fabs(sa) + fabs(sb)))
    return 0;
  for (int j = 1; j < 16; j++) {
    double u = j / 16.0, u2 = u * u, u3 = u2 * u;
    double p = (2 * u3 - 3 * u2 + 1) * ma + (u3 - 2 * u2 + u) * sa + (-2 * u3 + 3 * u2) * mb +
               (u3 - u2) * sb;
    if (p < floor_v && floor_v - p > 1e-9 * big)
      return 1;
  }
  return 0;
}

/* Refines the root of output i in (l, r) where it changes sign, by Newton steps safeguarded with
 * bisection on the exact evaluator; returns int y at the root in *iroot. */
static int refine_root(seg *s, size_t i, double base, double l, double r, double yl, double yr,
                       double *iroot, ng_error *err) {
  double len = r - l, x = l - yl * (r - l) / (yr - yl); /* secant start */
  if (!(x > l && x < r))
    x = 0.5 * (l + r);
  int rc = NG_OK;
  double fx = 0.0, dfx = 0.0, ifx = 0.0, mg = 0.0;
  for (int it = 0; it < 60; it++) {
    rc = seg_eval1(s, i, base, x, &fx, &dfx, &ifx, &mg, err);
    if (rc != NG_OK)
      return rc;
    /* a value within its rounding level is a root as far as the evaluator can tell: the true
     * root is then within about noise / |y'|, changing the integral by about noise^2 / |y'| */
    if (fabs(fx) <= s->sp->noise * mg)
      break;
    if ((fx > 0) == (yl > 0))
      l = x;
    else
      r = x;
    double xn = dfx != 0.0 ? x - fx / dfx : 0.5 * (l + r);
    if (!(xn > l && xn < r))
      xn = 0.5 * (l + r);
    /* a root off by delta changes the integral by about |y'| delta^2: 1e-9 of the step is
     * ample, and Newton's last step makes the evaluated point far more accurate still */
    if (fabs(xn - x) <= 1e-9 * len || r - l <= 1e-12 * len)
      break;
    x = xn;
  }
  *iroot = ifx;
  return rc;
}

/* Splits the |.| integral of output i at a point whose int y is iy. */
static void split_at(run *w, size_t i, double iy) {
  w->cum[i] += w->csign[i] * fabs(iy - w->prev_i[i]);
  w->prev_i[i] = iy;
}

/* Finds and splits at the roots of output i inside (a, b), given exact ends, recursing on
 * possible dips. */
static int roots_in(seg *s, run *w, size_t i, double base, double a, double b, double ya, double yb,
                    double da, double db, int depth, ng_error *err) {
  if ((ya > 0 && yb < 0) || (ya < 0 && yb > 0)) {
    double ir;
    int rc = refine_root(s, i, base, a, b, ya, yb, &ir, err);
    if (rc == NG_OK)
      split_at(w, i, ir);
    return rc;
  }
  if (depth >= DIP_DEPTH || !dip_possible(ya, yb, da, db, b - a))
    return NG_OK;
  double mid = 0.5 * (a + b);
  double ym, dm, im, mm;
  int rc = seg_eval1(s, i, base, mid, &ym, &dm, &im, &mm, err);
  if (rc != NG_OK)
    return rc;
  rc = roots_in(s, w, i, base, a, mid, ya, ym, da, dm, depth + 1, err);
  if (rc != NG_OK)
    return rc;
  if (ym == 0.0)
    split_at(w, i, im);
  return roots_in(s, w, i, base, mid, b, ym, yb, dm, db, depth + 1, err);
}

/* The time grid of a segment of length L with sorted queries q: a ramp from a tiny first step
 * doubling up to h_max, every query a grid point (see Method). It depends on the model and the
 * queries only, so all single-state segments of a table step on the same grid. */
typedef struct grid {
  double L, hmax, hlev, t;
  const double *q;
  size_t nq, p, steps;
} grid;

static void grid_start(grid *gr, const spec *sp, double L, const double *q, size_t nq) {
  double hmax = L / 16.0;
  if (sp->omega > 0.0 && 1.0 / sp->omega < hmax)
    hmax = 1.0 / sp->omega;
  double hlev = sp->rho > 0.0 ? 0.25 / sp->rho : hmax;
  if (hlev > hmax)
    hlev = hmax;
  hlev /= 1024.0; /* the ramp starts tiny and doubles, so every step spans at most a factor 2 in
                     time since the switch: responses growing like t^k stay cubic-like */
  gr->L = L;
  gr->hmax = hmax;
  gr->hlev = hlev;
  gr->t = 0.0;
  gr->q = q;
  gr->nq = nq;
  gr->p = 0;
  gr->steps = 0;
  while (gr->p < nq && q[gr->p] <= 0.0)
    gr->p++;
}

/* The next grid time into *next: 1, or 0 when L is reached, or -1 after MAX_STEPS steps. */
static int grid_next(grid *gr, double *next) {
  if (!(gr->t < gr->L))
    return 0;
  if (++gr->steps > MAX_STEPS)
    return -1;
  double h = gr->hlev, nx = gr->t + h;
  if (nx >= gr->L || gr->L - nx < 1e-6 * h)
    nx = gr->L;
  if (gr->p < gr->nq && gr->q[gr->p] < nx)
    nx = gr->q[gr->p];
  gr->t = nx;
  if (gr->hlev < gr->hmax)
    gr->hlev = 2.0 * gr->hlev < gr->hmax ? 2.0 * gr->hlev : gr->hmax;
  while (gr->p < gr->nq && gr->q[gr->p] <= nx)
    gr->p++;
  *next = nx;
  return 1;
}

/* The blocked mix of a segment from rest (fast evaluator): every output's y, y', int y and term
 * size bound at every grid time of gc, by two matrix products (BLAS dgemm) of the grid's factors
 * with the segment's W b terms (s->LsT, s->AbsT), into gc->out and gc->mg. The values are those
 * of mix_one up to the rounding of the products' order of summation (a real mode's imaginary
 * factors, exact zeros, are left out of the first product: gcache nk); mg bounds mix_one's (by
 * |Re| + |Im| of each factor, at most twice it). */
static void block_mix(seg *s, const gcache *gc) {
  const spec *sp = s->sp;
  size_t nw = sp->nw, nm = sp->nm, G = gc->n;
  if (nw == 0)
    return;
  cblas_dgemm(CblasRowMajor, CblasNoTrans, CblasNoTrans, (int)(3 * G), (int)nw, (int)gc->nk, 1.0,
              gc->R, (int)gc->nk, s->LsT, (int)nw, 0.0, gc->out, (int)nw);
  cblas_dgemm(CblasRowMajor, CblasNoTrans, CblasNoTrans, (int)G, (int)nw, (int)nm, 1.0, gc->Rabs,
              (int)nm, s->AbsT, (int)nw, 0.0, gc->mg, (int)nw);
  for (size_t k = 0; k < G; k++) {
    double *y = gc->out + k * nw, *iy = gc->out + (2 * G + k) * nw, *mg = gc->mg + k * nw;
    for (size_t i = 0; i < nw; i++) {
      y[i] += s->e[i];
      iy[i] += s->e[i] * gc->t[k];
      mg[i] += fabs(s->e[i]);
    }
  }
}

/* Runs one segment of length L from the state set by seg_start: for each sorted query time q[p]
 * in [0, L] adds sum_i int_0^q |y_i| to abs_out[p] (when abs_out) and sum_i int_0^q y_i to
 * signed_out[p] (when signed_out); writes x_d(L) into x_end when not NULL. gc (spectral
 * evaluator only, or NULL) holds the mode factors at the grid times (abs_out) or at the queries
 * (signed); a time it does not hold is evaluated afresh, with the same result. */
static int seg_run(seg *s, run *w, double L, const double *q, size_t nq, double *abs_out,
                   double *signed_out, double *x_end, const gcache *gc, ng_error *err) {
  const spec *sp = s->sp;
  size_t nw = sp->nw, nd = sp->nd, nm3 = 3 * sp->nm;
  if (!sp->eigen)
    gc = NULL;
  int rc = NG_OK;
  size_t p = 0;
  while (p < nq && q[p] <= 0.0)
    p++; /* a query at 0 adds nothing */
  if (!abs_out) {
    /* Signed: the exact integral at each query, stepping from query to query. */
    double base = 0.0;
    for (; p < nq; p++) {
      if ((rc = run_tick(w, err)) != NG_OK)
        return rc;
      if (gc && p < gc->n && gc->t[p] == q[p])
        mix_all(s, gc->fac + p * nm3, q[p], w->yb, w->db, w->ib, NULL);
      else
        rc = seg_eval(s, base, q[p], w->yb, w->db, w->ib, NULL, NULL, err);
      if (rc != NG_OK)
        return rc;
      double sum = 0.0;
      for (size_t i = 0; i < nw; i++)
        sum += w->ib[i];
      signed_out[p] += sum;
      if (!sp->eigen) {
        memcpy(s->Z, s->Zt, s->N * sizeof *s->Z);
        base = q[p];
      }
    }
    if (x_end && L > 0.0)
      rc = seg_eval(s, base, L, w->yb, w->db, w->ib, NULL, x_end, err);
    return rc;
  }
  grid gr;
  grid_start(&gr, sp, L, q, nq);
  int blocked = gc && gc->R && s->rest && s->LsT;
  if (blocked && s->lazy) {
    /* at t = 0 from rest, where E = 1 and P1 = P2 = 0 exactly: y = e, int y = 0, term sizes |e|
     * and y' the sum over the modes of Re W b, in mix_one's order (its other terms are zeros) */
    for (size_t i = 0; i < nw; i++) {
      w->ya[i] = s->e[i];
      w->ma[i] = fabs(s->e[i]);
      w->da[i] = 0.0;
    }
    for (size_t j = 0; j < sp->nm; j++) {
      const double *re = s->LsT + j * nw;
      for (size_t i = 0; i < nw; i++)
        w->da[i] += re[i];
    }
  } else if ((rc = seg_eval(s, 0.0, 0.0, w->ya, w->da, w->ia, w->ma, NULL, err)) != NG_OK) {
    return rc;
  }
  for (size_t i = 0; i < nw; i++) {
    w->prev_i[i] = 0.0;
    w->cum[i] = 0.0;
    w->ia[i] = 0.0;
  }
  double t = 0.0, next;
  int first = 1, more;
  size_t k = 0; /* index of the grid time next */
  if (blocked)
    block_mix(s, gc);
  while ((more = grid_next(&gr, &next)) == 1) {
    if ((rc = run_tick(w, err)) != NG_OK)
      return rc;
    if (blocked && k < gc->n && gc->t[k] == next) {
      size_t G = gc->n;
      memcpy(w->yb, gc->out + k * nw, nw * sizeof *w->yb);
      memcpy(w->db, gc->out + (G + k) * nw, nw * sizeof *w->db);
      memcpy(w->ib, gc->out + (2 * G + k) * nw, nw * sizeof *w->ib);
      memcpy(w->mb, gc->mg + k * nw, nw * sizeof *w->mb);
    } else if (gc && k < gc->n && gc->t[k] == next) {
      mix_all(s, gc->fac + k * nm3, next, w->yb, w->db, w->ib, w->mb);
    } else if (sp->eigen) {
      rc = seg_eval(s, 0.0, next, w->yb, w->db, w->ib, w->mb, NULL, err);
    } else {
      double hs = next - t;
      if (hs != s->h_cache) {
        rc = vl_exp(s, hs, s->X, err);
        s->h_cache = rc == NG_OK ? hs : -1.0;
      }
      if (rc == NG_OK) {
        ng_linalg_matvec(s->N, s->N, s->X, s->Z, s->Zn);
        vl_outputs(s, s->Zn, w->yb, w->db, w->ib);
        memset(w->mb, 0, nw * sizeof *w->mb);
      }
    }
    k++;
    if (rc != NG_OK)
      return rc;
    for (size_t i = 0; i < nw; i++) {
      /* an output within its rounding level at both ends has no sign worth resolving: its |.|
       * integral over the step is below noise * (ma + mb) * h either way */
      int noisy = fabs(w->ya[i]) <= sp->noise * w->ma[i] && fabs(w->yb[i]) <= sp->noise * w->mb[i];
      /* the first, tiny step holds no dip worth finding */
      if (!noisy && (rc = roots_in(s, w, i, t, t, next, w->ya[i], w->yb[i], w->da[i], w->db[i],
                                   first ? DIP_DEPTH : 0, err)) != NG_OK)
        return rc;
      if (w->yb[i] == 0.0)
        split_at(w, i, w->ib[i]);
    }
    t = next;
    first = 0;
    for (; p < nq && q[p] <= t; p++) {
      double sa = 0.0, ss = 0.0;
      for (size_t i = 0; i < nw; i++) {
        sa += w->cum[i] + w->csign[i] * fabs(w->ib[i] - w->prev_i[i]);
        ss += w->ib[i];
      }
      abs_out[p] += sa;
      if (signed_out)
        signed_out[p] += ss;
    }
    double *tmp;
    tmp = w->ya, w->ya = w->yb, w->yb = tmp;
    tmp = w->da, w->da = w->db, w->db = tmp;
    tmp = w->ia, w->ia = w->ib, w->ib = tmp;
    tmp = w->ma, w->ma = w->mb, w->mb = tmp;
    if (!sp->eigen) {
      tmp = s->Z, s->Z = s->Zn, s->Zn = tmp;
    }
  }
  if (more < 0) /* the evaluator's own step limit, no argument's value */
    return ng_error_set_at(err, NG_ETOOBIG, NG_BASE_NONE, "",
                           "the response oscillates too fast (%g rad/s) for exact damage over "
                           "%g s",
                           sp->omega, L);
  if (x_end) {
    if (sp->eigen)
      rc = seg_eval(s, 0.0, L, w->yb, w->db, w->ib, NULL, x_end, err);
    else
      memcpy(x_end, s->Z, nd * sizeof *x_end);
  }
  return rc;
}

static void gcache_free(gcache *gc) {
  free(gc->t);
  free(gc->fac);
  free(gc->R);
  free(gc->Rabs);
  free(gc->out);
  free(gc->mg);
  memset(gc, 0, sizeof *gc);
}

/* Largest mode-factor cache of a table; a longer grid is evaluated point by point instead. */
#define GCACHE_MAX_BYTES ((size_t)4 << 20)

/* Fills gc with the mode factors at the grid times of a separable table over [0, L] with sorted
 * queries q (abs != 0), or at the queries themselves (signed). Leaves gc empty, which is not an
 * error, for the Van Loan evaluator, a grid too long for GCACHE_MAX_BYTES or an allocation
 * failure: seg_run then evaluates every time afresh. */
static void gcache_build(gcache *gc, const spec *sp, double L, const double *q, size_t nq,
                         int abs) {
  memset(gc, 0, sizeof *gc);
  if (!sp->eigen || sp->nm == 0)
    return;
  size_t n = 0, per = 3 * sp->nm * sizeof(cplx);
  grid gr;
  double next;
  int more = 1;
  if (abs) {
    grid_start(&gr, sp, L, q, nq);
    while ((more = grid_next(&gr, &next)) == 1 && n <= GCACHE_MAX_BYTES / per)
      n++;
  } else {
    n = nq;
  }
  if (more < 0 || n == 0 || n > GCACHE_MAX_BYTES / per)
    return;
  gc->t = ng_calloc(n, sizeof(double));
  gc->fac = ng_calloc2(n, 3 * sp->nm, sizeof(cplx));
  if (!gc->t || !gc->fac) {
    gcache_free(gc);
    return;
  }
  if (abs) {
    grid_start(&gr, sp, L, q, nq);
    for (size_t k = 0; k < n && grid_next(&gr, &next) == 1; k++)
      gc->t[k] = next;
  } else {
    memcpy(gc->t, q, n * sizeof *gc->t);
  }
  gc->n = n;
  size_t nm = sp->nm;
  for (size_t k = 0; k < n; k++)
    mode_factors(sp, gc->t[k], gc->fac + k * 3 * nm);
  if (sp->reference || !abs || sp->nw == 0)
    return;
  /* the blocked form; without memory for it the table mixes point by point, with the same
   * result to rounding */
  size_t nk = nm;
  for (size_t j = 0; j < nm; j++)
    nk += cimag(sp->lam[j]) != 0.0;
  gc->nk = nk;
  gc->R = ng_calloc2(3 * n, nk, sizeof(double));
  gc->Rabs = ng_calloc2(n, nm, sizeof(double));
  gc->out = ng_calloc2(3 * n, sp->nw, sizeof(double));
  gc->mg = ng_calloc2(n, sp->nw, sizeof(double));
  if (!gc->R || !gc->Rabs || !gc->out || !gc->mg) {
    free(gc->R);
    free(gc->Rabs);
    free(gc->out);
    free(gc->mg);
    gc->R = gc->Rabs = gc->out = gc->mg = NULL;
    return;
  }
  for (size_t k = 0; k < n; k++) {
    const cplx *f = gc->fac + k * 3 * nm; /* E, P1, P2 */
    for (size_t j = 0, qi = nm; j < nm; j++) {
      cplx E = f[j], P1 = f[nm + j], P2 = f[2 * nm + j];
      gc->R[k * nk + j] = creal(P1);
      gc->R[(n + k) * nk + j] = creal(E);
      gc->R[(2 * n + k) * nk + j] = creal(P2);
      if (cimag(sp->lam[j]) != 0.0) {
        gc->R[k * nk + qi] = cimag(P1);
        gc->R[(n + k) * nk + qi] = cimag(E);
        gc->R[(2 * n + k) * nk + qi] = cimag(P2);
        qi++;
      }
      gc->Rabs[k * nm + j] = fabs(creal(P1)) + fabs(cimag(P1));
    }
  }
}

static void run_free(run *w) {
  free(w->buf);
  memset(w, 0, sizeof *w);
}

static int run_alloc(run *w, const spec *sp, ng_error *err) {
  size_t nw = sp->nw;
  memset(w, 0, sizeof *w);
  w->csign = sp->csign;
  double *buf = ng_calloc2(nw ? nw : 1, 10, sizeof(double));
  if (!buf)
    return ng_error_set_at(err, NG_ENOMEM, NG_BASE_NONE, "",
                           "out of memory for the damage evaluator");
  w->buf = buf;
  double **v[10] = {&w->ya, &w->da,     &w->ia,  &w->yb, &w->db,
                    &w->ib, &w->prev_i, &w->cum, &w->ma, &w->mb};
  for (size_t k = 0; k < 10; k++)
    *v[k] = buf + k * (nw ? nw : 1);
  return NG_OK;
}

typedef struct keyed {
  double v;
  size_t k;
} keyed;

static int keyed_cmp(const void *x, const void *y) {
  double a = ((const keyed *)x)->v, b = ((const keyed *)y)->v;
  return a < b ? -1 : a > b ? 1 : 0;
}

/* NG_ETOOBIG at ptr (the span of the integral that overflowed: a detection time, or the window)
 * for a damage that is not finite: the response outgrew double precision (an unstable model over
 * a long window, or a huge attack magnitude). */
static int overflow_error(const ng_model *m, size_t state, size_t k, double span_s, const char *ptr,
                          ng_error *err) {
  return ng_error_set(
      err, NG_ETOOBIG, ptr,
      "the damage of attacking \"%s\"%s over %g s is not finite: it overflows double "
      "precision (the model's spectral abscissa is %g); shorten window_s or reduce "
      "attack_magnitude",
      m->d->states[state].name, k > 1 ? " with the other attacked states" : "", span_s,
      m->spectral_abscissa);
}

/* Checks the attacked states and magnitudes of a damage call. */
static int check_attacks(const ng_model *m, const size_t *states, const double *magnitude, size_t k,
                         ng_error *err) {
  char ptr[NG_POINTER_MAX];
  for (size_t r = 0; r < k; r++) {
    if (states[r] >= m->n) {
      snprintf(ptr, sizeof ptr, "/states/%zu", r);
      return ng_error_set(err, NG_EINVAL, ptr, "state index %zu is out of range (%zu states)",
                          states[r], m->n);
    }
    if (!isfinite(magnitude[r])) {
      snprintf(ptr, sizeof ptr, "/magnitude/%zu", r);
      return ng_error_set(err, NG_EINVAL, ptr, "the attack magnitude must be finite");
    }
  }
  return NG_OK;
}

int ng_damage_table(const ng_model *m, ng_impact impact, const size_t *states,
                    const double *magnitude, size_t n_states, const double *taus_s, size_t n_taus,
                    double *out, ng_error *err) {
  return ng_damage_table_until(m, impact, states, magnitude, n_states, taus_s, n_taus, 0.0, out,
                               err);
}

/* States whose b = V^-1 G u one solve of the fast table computes. */
#define B_CHUNK 64

/* ng_damage_table_until, by the fast evaluator or (reference) the reference one. */
static int table_run(const ng_model *m, ng_impact impact, const size_t *states,
                     const double *magnitude, size_t n_states, const double *taus_s, size_t n_taus,
                     double deadline_s, int reference, double *out, ng_error *err) {
  char ptr[NG_POINTER_MAX];
  if (impact != NG_IMPACT_SEPARABLE && impact != NG_IMPACT_SIGNED)
    return ng_error_set(err, NG_EINVAL, "/impact",
                        "a damage table is defined for the separable and signed impacts only");
  int rc = check_attacks(m, states, magnitude, n_states, err);
  if (rc != NG_OK)
    return rc;
  for (size_t k = 0; k < n_taus; k++)
    if (!isfinite(taus_s[k]) || taus_s[k] < 0.0) {
      snprintf(ptr, sizeof ptr, "/taus_s/%zu", k);
      return ng_error_set(err, NG_EINVAL, ptr, "detection time %g must be finite and >= 0",
                          taus_s[k]);
    }
  if (n_states == 0 || n_taus == 0)
    return NG_OK;
  spec sp;
  seg s;
  run w;
  gcache gc;
  memset(&sp, 0, sizeof sp);
  memset(&s, 0, sizeof s);
  memset(&w, 0, sizeof w);
  memset(&gc, 0, sizeof gc);
  keyed *order = NULL;
  double *q = NULL, *u = NULL;
  cplx *bch = NULL;   /* nd x B_CHUNK, column-major: b of the states of the current chunk */
  double *ech = NULL; /* nw x B_CHUNK: their outputs' jumps */
  if ((rc = spec_init(&sp, m, err)) != NG_OK)
    goto done;
  if (reference) {
    sp.reference = 1;
    sp.noise = 0.0;
  }
  if ((rc = seg_alloc(&s, &sp, err)) != NG_OK || (rc = run_alloc(&w, &sp, err)) != NG_OK)
    goto done;
  order = ng_calloc(n_taus, sizeof(keyed));
  q = ng_calloc2(n_taus, 3, sizeof(double));
  u = ng_calloc2(m->n, 2, sizeof(double));
  if (!order || !q || !u) {
    rc = ng_error_set_at(err, NG_ENOMEM, NG_BASE_NONE, "", "out of memory for a damage table");
    goto done;
  }
  double *acc_abs = q + n_taus, *acc_signed = acc_abs + n_taus, *x0 = u + m->n;
  for (size_t k = 0; k < n_taus; k++) {
    order[k].v = taus_s[k];
    order[k].k = k;
  }
  qsort(order, n_taus, sizeof *order, keyed_cmp);
  for (size_t k = 0; k < n_taus; k++)
    q[k] = order[k].v;
  double L = q[n_taus - 1];
  w.deadline = deadline_s;
  gcache_build(&gc, &sp, L, q, n_taus, impact != NG_IMPACT_SIGNED);
  size_t nd = sp.nd, nm = sp.nm, nw = sp.nw;
  /* the fast evaluator: the b of many states by one solve, the grid mixed by matrix products
   * (without memory for the products, point by point) */
  int fast = !reference && sp.eigen && nd > 0;
  if (fast) {
    bch = ng_calloc2(nd, B_CHUNK, sizeof *bch);
    ech = ng_calloc2(nw ? nw : 1, B_CHUNK, sizeof *ech);
    if (!bch || !ech) {
      rc = ng_error_set_at(err, NG_ENOMEM, NG_BASE_NONE, "", "out of memory for a damage table");
      goto done;
    }
    if (gc.R && nw > 0) {
      s.LsT = ng_calloc2(gc.nk, nw, sizeof(double));
      s.AbsT = ng_calloc2(nm, nw, sizeof(double));
      s.WT = ng_calloc2(nm, nw, sizeof(cplx));
      s.filled = ng_calloc(nw, sizeof *s.filled);
      if (!s.LsT || !s.AbsT || !s.WT || !s.filled) {
        free(s.LsT);
        free(s.AbsT);
        free(s.WT);
        free(s.filled);
        s.LsT = s.AbsT = NULL;
        s.WT = NULL;
        s.filled = NULL;
      } else {
        /* once per table, so that each state's terms are made in contiguous passes */
        for (size_t i = 0; i < nw; i++)
          for (size_t k = 0; k < nm; k++)
            s.WT[k * nw + i] = sp.W[i * nd + sp.col[k]] * sp.wt[k];
      }
    }
  }
  for (size_t r = 0; r < n_states && rc == NG_OK; r++) {
    snprintf(w.what, sizeof w.what,
             "the damage table (state %zu of %zu, detection times up to %g s)", r + 1, n_states, L);
    ng_progress_report(NG_PHASE_DAMAGE, r, n_states);
    if ((rc = run_check(&w, err)) != NG_OK)
      break;
    memset(acc_abs, 0, 2 * n_taus * sizeof *acc_abs);
    if (fast) {
      size_t c = r % B_CHUNK;
      if (c == 0) {
        size_t nc = n_states - r < B_CHUNK ? n_states - r : B_CHUNK;
        /* each state's one solve with A_aa gives both its G u and its J u */
        for (size_t a = 0; a < nc; a++) {
          rest_input(&s, states[r + a], magnitude[r + a], s.g, ech + a * nw);
          for (size_t k = 0; k < nd; k++)
            bch[a * nd + k] = s.g[k];
        }
        LAPACKE_zgetrs_work(LAPACK_COL_MAJOR, 'N', (lapack_int)nd, (lapack_int)nc, sp.LU,
                            (lapack_int)nd, sp.ipiv, bch, (lapack_int)nd);
      }
      seg_start_rest(&s, bch + c * nd, ech + c * nw);
    } else {
      memset(u, 0, m->n * sizeof *u);
      memset(x0, 0, m->n * sizeof *x0);
      u[states[r]] = magnitude[r];
      seg_start(&s, x0, u);
    }
    if (impact == NG_IMPACT_SIGNED)
      rc = seg_run(&s, &w, L, q, n_taus, NULL, acc_signed, NULL, &gc, err);
    else
      rc = seg_run(&s, &w, L, q, n_taus, acc_abs, NULL, NULL, &gc, err);
    for (size_t k = 0; k < n_taus && rc == NG_OK; k++) {
      double v = impact == NG_IMPACT_SIGNED ? acc_signed[k] : acc_abs[k];
      if (!isfinite(v)) {
        snprintf(ptr, sizeof ptr, "/taus_s/%zu", order[k].k);
        rc = overflow_error(m, states[r], 1, q[k], ptr, err);
      }
      out[r * n_taus + order[k].k] = v;
    }
  }
  if (rc == NG_OK)
    ng_progress_report(NG_PHASE_DAMAGE, n_states, n_states);
done:
  free(order);
  free(q);
  free(u);
  free(bch);
  free(ech);
  gcache_free(&gc);
  run_free(&w);
  seg_free(&s);
  spec_free(&sp);
  return rc;
}

int ng_damage_table_until(const ng_model *m, ng_impact impact, const size_t *states,
                          const double *magnitude, size_t n_states, const double *taus_s,
                          size_t n_taus, double deadline_s, double *out, ng_error *err) {
  return table_run(m, impact, states, magnitude, n_states, taus_s, n_taus, deadline_s, 0, out, err);
}

int ng_damage_table_reference(const ng_model *m, ng_impact impact, const size_t *states,
                              const double *magnitude, size_t n_states, const double *taus_s,
                              size_t n_taus, double *out, ng_error *err) {
  return table_run(m, impact, states, magnitude, n_states, taus_s, n_taus, 0.0, 1, out, err);
}

int ng_damage_joint(const ng_model *m, const size_t *states, const double *magnitude,
                    const double *taus_s, size_t k, double window_s, double *out, ng_error *err) {
  return ng_damage_joint_until(m, states, magnitude, taus_s, k, window_s, 0.0, out, err);
}

int ng_damage_joint_until(const ng_model *m, const size_t *states, const double *magnitude,
                          const double *taus_s, size_t k, double window_s, double deadline_s,
                          double *out, ng_error *err) {
  char ptr[NG_POINTER_MAX];
  *out = 0.0;
  if (!isfinite(window_s) || window_s < 0.0)
    return ng_error_set(err, NG_EINVAL, "/window_s", "the window %g must be finite and >= 0",
                        window_s);
  int rc = check_attacks(m, states, magnitude, k, err);
  if (rc != NG_OK)
    return rc;
  for (size_t r = 0; r < k; r++)
    if (isnan(taus_s[r]) || taus_s[r] < 0.0) {
      snprintf(ptr, sizeof ptr, "/taus_s/%zu", r);
      return ng_error_set(err, NG_EINVAL, ptr, "detection time %g must be >= 0", taus_s[r]);
    }
  if (k == 0 || window_s == 0.0)
    return NG_OK;
  spec sp;
  seg s;
  run w;
  memset(&sp, 0, sizeof sp);
  memset(&s, 0, sizeof s);
  memset(&w, 0, sizeof w);
  double *stop = NULL, *u = NULL, *x = NULL;
  if ((rc = spec_init(&sp, m, err)) != NG_OK || (rc = seg_alloc(&s, &sp, err)) != NG_OK ||
      (rc = run_alloc(&w, &sp, err)) != NG_OK)
    goto done;
  stop = ng_calloc(k + 1, sizeof(double));
  u = ng_calloc(m->n, sizeof(double));
  x = ng_calloc2(m->nd, 2, sizeof(double));
  if (!stop || !u || !x) {
    rc = ng_error_set_at(err, NG_ENOMEM, NG_BASE_NONE, "", "out of memory for a joint damage");
    goto done;
  }
  w.deadline = deadline_s;
  snprintf(w.what, sizeof w.what, "a joint damage of %zu attacks over the window of %g s", k,
           window_s);
  if ((rc = run_check(&w, err)) != NG_OK)
    goto done;
  for (size_t r = 0; r < k; r++)
    stop[r] = taus_s[r] < window_s ? taus_s[r] : window_s;
  stop[k] = window_s;
  /* sort the k + 1 switching times (small k: insertion sort) */
  for (size_t a = 1; a <= k; a++)
    for (size_t b = a; b > 0 && stop[b - 1] > stop[b]; b--) {
      double t = stop[b];
      stop[b] = stop[b - 1];
      stop[b - 1] = t;
    }
  double t0 = 0.0, total = 0.0;
  double *xn = x + m->nd;
  for (size_t sw = 0; sw <= k && rc == NG_OK; sw++) {
    double t1 = stop[sw];
    if (t1 <= t0)
      continue;
    memset(u, 0, m->n * sizeof *u);
    for (size_t r = 0; r < k; r++) {
      double sr = taus_s[r] < window_s ? taus_s[r] : window_s;
      if (sr > t0)
        u[states[r]] += magnitude[r];
    }
    seg_start(&s, x, u);
    double L = t1 - t0, acc = 0.0;
    rc = seg_run(&s, &w, L, &L, 1, &acc, NULL, xn, NULL, err);
    total += acc;
    memcpy(x, xn, m->nd * sizeof *x);
    t0 = t1;
  }
  if (rc == NG_OK && !isfinite(total))
    rc = overflow_error(m, states[0], k, window_s, "/window_s", err);
  if (rc == NG_OK)
    *out = total;
done:
  free(stop);
  free(u);
  free(x);
  run_free(&w);
  seg_free(&s);
  spec_free(&sp);
  return rc;
}

int ng_damage_grid_steps(const ng_model *m, double L_s, double *steps, ng_error *err) {
  *steps = 0.0;
  if (!isfinite(L_s) || L_s < 0.0)
    return ng_error_set(err, NG_EINVAL, "/L_s", "the time span %g must be finite and >= 0", L_s);
  if (L_s == 0.0)
    return NG_OK;
  spec sp;
  int rc = spec_init(&sp, m, err);
  if (rc != NG_OK)
    return rc;
  /* grid_start's steps: a ramp doubling from hlev up to hmax, then steps of hmax */
  double hmax = L_s / 16.0;
  if (sp.omega > 0.0 && 1.0 / sp.omega < hmax)
    hmax = 1.0 / sp.omega;
  double hlev = sp.rho > 0.0 ? 0.25 / sp.rho : hmax;
  if (hlev > hmax)
    hlev = hmax;
  hlev /= 1024.0;
  double ramp = 0.0, covered = 0.0;
  while (hlev < hmax && covered < L_s) {
    covered += hlev;
    ramp += 1.0;
    hlev = 2.0 * hlev < hmax ? 2.0 * hlev : hmax;
  }
  *steps = ramp + (covered < L_s ? ceil((L_s - covered) / hmax) : 0.0);
  spec_free(&sp);
  return NG_OK;
}
