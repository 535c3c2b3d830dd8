/* model.c: validation of a descriptor model and its index-1 reduction to x_d' = F x_d + G u. */
#include "model/model.h"

#include <cblas.h>
#include <complex.h>
#include <lapacke.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <suitesparse/amd.h>
#include <suitesparse/umfpack.h>

#include "base/alloc.h"
#include "base/linalg.h"
#include "model/stability.h"

/* True when the fixed-size name buffer holds a terminated, non-empty string. */
static bool name_ok(const char *name) {
  return name[0] != '\0' && memchr(name, '\0', NG_NAME_MAX) != NULL;
}

int ng_descriptor_validate(const ng_descriptor *d, ng_error *err) {
  char ptr[NG_POINTER_MAX];
  if (!d || d->n == 0)
    return ng_error_set(err, NG_EINVAL, "", "the model has no states");
  if (!d->states || !d->E || !d->A.rowptr || (d->A.nnz && (!d->A.col || !d->A.val)) ||
      (d->n_subsystems && !d->subsystems))
    return ng_error_set(err, NG_EINVAL, "", "the model's arrays are missing");
  if (d->A.rowptr[0] != 0 || d->A.rowptr[d->n] != d->A.nnz)
    return ng_error_set(err, NG_EINVAL, "/A", "the sparse rows of A are inconsistent");
  for (size_t i = 0; i < d->n; i++) {
    size_t lo = d->A.rowptr[i], hi = d->A.rowptr[i + 1];
    if (hi < lo || hi > d->A.nnz)
      return ng_error_set(err, NG_EINVAL, "/A", "the sparse rows of A are inconsistent");
    for (size_t k = lo; k < hi; k++)
      if (d->A.col[k] >= d->n || (k > lo && d->A.col[k] <= d->A.col[k - 1]))
        return ng_error_set(err, NG_EINVAL, "/A",
                            "row %zu of A has its columns out of order or out of range", i);
  }
  for (size_t k = 0; k < d->n_subsystems; k++) {
    const ng_subsystem *s = &d->subsystems[k];
    snprintf(ptr, sizeof ptr, "/subsystems/%zu/name", k);
    if (!name_ok(s->name))
      return ng_error_set(err, NG_EINVAL, ptr, "subsystem %zu needs a non-empty name", k);
    for (size_t l = 0; l < k; l++)
      if (strcmp(d->subsystems[l].name, s->name) == 0)
        return ng_error_set(err, NG_EINVAL, ptr, "subsystem name \"%s\" is already used by #%zu",
                            s->name, l);
    if ((int)s->infra < 0 || (int)s->infra > 2) {
      snprintf(ptr, sizeof ptr, "/subsystems/%zu/infra", k);
      return ng_error_set(err, NG_EINVAL, ptr, "unknown infrastructure %d", (int)s->infra);
    }
  }
  for (size_t i = 0; i < d->n; i++) {
    const ng_state *s = &d->states[i];
    if (!name_ok(s->name)) {
      snprintf(ptr, sizeof ptr, "/states/%zu/name", i);
      return ng_error_set(err, NG_EINVAL, ptr,
                          "state %zu needs a non-empty name (at most %d bytes)", i,
                          NG_NAME_MAX - 1);
    }
    for (size_t l = 0; l < i; l++)
      if (strcmp(d->states[l].name, s->name) == 0) {
        snprintf(ptr, sizeof ptr, "/states/%zu/name", i);
        return ng_error_set(err, NG_EINVAL, ptr,
                            "state name \"%s\" is already used by state %zu; names must be unique",
                            s->name, l);
      }
    if (s->subsystem >= d->n_subsystems) {
      snprintf(ptr, sizeof ptr, "/states/%zu/subsystem", i);
      return ng_error_set(err, NG_EINVAL, ptr,
                          "state \"%s\" refers to subsystem %zu, but there are %zu subsystems",
                          s->name, s->subsystem, d->n_subsystems);
    }
    if ((int)s->infra < 0 || (int)s->infra > 2) {
      snprintf(ptr, sizeof ptr, "/states/%zu/infra", i);
      return ng_error_set(err, NG_EINVAL, ptr, "unknown infrastructure %d", (int)s->infra);
    }
    if (!isfinite(s->cost_weight)) {
      snprintf(ptr, sizeof ptr, "/states/%zu/cost_weight", i);
      return ng_error_set(err, NG_EINVAL, ptr, "the cost weight of \"%s\" is not finite", s->name);
    }
  }
  for (size_t i = 0; i < d->n; i++)
    if (!isfinite(d->E[i])) {
      snprintf(ptr, sizeof ptr, "/E/%zu", i);
      return ng_error_set(err, NG_EINVAL, ptr, "E entry %zu is not a finite number", i);
    }
  for (size_t i = 0; i < d->n; i++)
    for (size_t k = d->A.rowptr[i]; k < d->A.rowptr[i + 1]; k++)
      if (!isfinite(d->A.val[k])) {
        size_t j = d->A.col[k];
        snprintf(ptr, sizeof ptr, "/A/%zu/%zu", i, j);
        return ng_error_set(err, NG_EINVAL, ptr, "A entry (%zu, %zu) is not a finite number", i, j);
      }
  return NG_OK;
}

_Static_assert(sizeof(lapack_int) == sizeof(int32_t), "ng_model_modes.ipiv holds LP64 pivots");

int ng_model_work_init(ng_model_work *w, const ng_model *m, ng_error *err) {
  memset(w, 0, sizeof *w);
  w->wi = ng_calloc(m->na, sizeof *w->wi);
  w->w = ng_calloc2(m->na, 5, sizeof *w->w);
  w->b = ng_calloc(m->na, sizeof *w->b);
  w->y = ng_calloc(m->na, sizeof *w->y);
  w->u = ng_calloc(m->n, sizeof *w->u);
  w->r = ng_calloc(m->na, sizeof *w->r);
  w->acc = ng_calloc(m->na, sizeof *w->acc);
  if (!w->wi || !w->w || !w->b || !w->y || !w->u || !w->r || !w->acc) {
    ng_model_work_free(w);
    return ng_error_set(err, NG_ENOMEM, "", "out of memory for the solves of %zu states", m->n);
  }
  return NG_OK;
}

void ng_model_work_free(ng_model_work *w) {
  if (!w)
    return;
  free(w->wi);
  free(w->w);
  free(w->b);
  free(w->y);
  free(w->u);
  free(w->r);
  free(w->acc);
  memset(w, 0, sizeof *w);
}

/* w->y = A_aa^-1 w->b (sys UMFPACK_A) or A_aa^-T w->b (UMFPACK_At): UMFPACK's solve with its
 * iterative refinement (residuals in double, so a componentwise backward error of a few eps),
 * then one step of refinement with the residual accumulated in long double, which takes the
 * forward error from about eps cond(A_aa) towards eps (A_aa of the coupled examples has a
 * condition number of about 1e8; without this step two correct reductions differ by 1e-12).
 * The numeric factors are only read (UMFPACK's contract), so concurrent callers with their own w
 * may share a model. */
static void aa_solve(const ng_model *m, int sys, ng_model_work *w) {
  double info[UMFPACK_INFO];
  size_t na = m->na;
  _Static_assert(sizeof(int) == sizeof(int32_t), "UMFPACK's di interface takes 32-bit indices");
  umfpack_di_wsolve(sys, (const int *)m->aa_p, (const int *)m->aa_i, m->aa_x, w->y, w->b, m->aa_lu,
                    NULL, info, (int *)w->wi, w->w);
  if (sys == UMFPACK_A) {
    for (size_t a = 0; a < na; a++)
      w->acc[a] = w->b[a];
    for (size_t c = 0; c < na; c++)
      for (int32_t q = m->aa_p[c]; q < m->aa_p[c + 1]; q++)
        w->acc[m->aa_i[q]] -= (long double)m->aa_x[q] * w->y[c];
  } else {
    for (size_t c = 0; c < na; c++) {
      long double s = w->b[c];
      for (int32_t q = m->aa_p[c]; q < m->aa_p[c + 1]; q++)
        s -= (long double)m->aa_x[q] * w->y[m->aa_i[q]];
      w->acc[c] = s;
    }
  }
  bool any = false;
  for (size_t a = 0; a < na; a++) {
    w->r[a] = (double)w->acc[a];
    any = any || w->r[a] != 0.0;
  }
  if (!any)
    return;
  /* the correction: solve into y's place after keeping y in acc */
  for (size_t a = 0; a < na; a++)
    w->acc[a] = w->y[a];
  umfpack_di_wsolve(sys, (const int *)m->aa_p, (const int *)m->aa_i, m->aa_x, w->y, w->r, m->aa_lu,
                    NULL, info, (int *)w->wi, w->w);
  for (size_t a = 0; a < na; a++)
    w->y[a] = (double)(w->acc[a] + w->y[a]);
}

void ng_model_input(const ng_model *m, const double *u, double *g, double *ju, ng_model_work *w) {
  const ng_descriptor *d = m->d;
  size_t nd = m->nd, na = m->na;
  bool alg = false;
  for (size_t a = 0; a < na; a++) {
    w->b[a] = u[m->alg[a]];
    alg = alg || w->b[a] != 0.0;
  }
  if (alg)
    aa_solve(m, UMFPACK_A, w);
  else
    memset(w->y, 0, na * sizeof *w->y);
  for (size_t k = 0; k < nd; k++) {
    size_t r = m->diff[k];
    double s = u[r];
    if (alg)
      for (size_t q = d->A.rowptr[r]; q < d->A.rowptr[r + 1]; q++)
        if (d->E[d->A.col[q]] == 0.0)
          s -= d->A.val[q] * w->y[m->slot[d->A.col[q]]];
    g[k] = s / d->E[r];
  }
  if (!ju)
    return;
  for (size_t k = 0; k < nd; k++)
    ju[m->diff[k]] = 0.0;
  for (size_t a = 0; a < na; a++)
    ju[m->alg[a]] = -w->y[a];
}

void ng_model_input_state(const ng_model *m, size_t j, double mag, double *g, double *ju,
                          ng_model_work *w) {
  memset(w->u, 0, m->n * sizeof *w->u);
  w->u[j] = mag;
  ng_model_input(m, w->u, g, ju, w);
}

void ng_model_output(const ng_model *m, const double *xd, const double *u, double *x,
                     ng_model_work *w) {
  const ng_descriptor *d = m->d;
  size_t nd = m->nd, na = m->na;
  for (size_t k = 0; k < nd; k++)
    x[m->diff[k]] = xd[k];
  if (na == 0)
    return;
  /* A_aa x_a = -(A_ad x_d + u_a) */
  bool any = false;
  for (size_t a = 0; a < na; a++) {
    size_t r = m->alg[a];
    double s = u ? u[r] : 0.0;
    for (size_t q = d->A.rowptr[r]; q < d->A.rowptr[r + 1]; q++)
      if (d->E[d->A.col[q]] != 0.0)
        s += d->A.val[q] * xd[m->slot[d->A.col[q]]];
    w->b[a] = s;
    any = any || s != 0.0;
  }
  if (any)
    aa_solve(m, UMFPACK_A, w);
  else
    memset(w->y, 0, na * sizeof *w->y);
  for (size_t a = 0; a < na; a++)
    x[m->alg[a]] = -w->y[a];
}

/* An estimate of ||A_aa^-1||_1 from solves, Hager's method with Higham's refinements as LAPACK's
 * dlacn2 (at most 5 iterations and the alternating test vector), a lower bound that is
 * usually within a factor of 3. Non-finite solutions give +inf. */
static double aa_inv_norm1(const ng_model *m, ng_model_work *w) {
  size_t na = m->na;
  double est = 0.0;
  for (size_t a = 0; a < na; a++)
    w->b[a] = 1.0 / (double)na;
  for (int iter = 0; iter < 5; iter++) {
    aa_solve(m, UMFPACK_A, w);
    double s = 0.0;
    for (size_t a = 0; a < na; a++)
      s += fabs(w->y[a]);
    if (!isfinite(s))
      return INFINITY;
    if (iter > 0 && s <= est)
      break;
    est = s;
    for (size_t a = 0; a < na; a++)
      w->b[a] = w->y[a] >= 0.0 ? 1.0 : -1.0;
    aa_solve(m, UMFPACK_At, w);
    size_t jmax = 0;
    for (size_t a = 1; a < na; a++)
      if (fabs(w->y[a]) > fabs(w->y[jmax]))
        jmax = a;
    if (!isfinite(w->y[jmax]))
      return INFINITY;
    memset(w->b, 0, na * sizeof *w->b);
    w->b[jmax] = 1.0;
  }
  for (size_t a = 0; a < na; a++)
    w->b[a] = (a % 2 ? -1.0 : 1.0) * (1.0 + (na > 1 ? (double)a / (double)(na - 1) : 0.0));
  aa_solve(m, UMFPACK_A, w);
  double s = 0.0;
  for (size_t a = 0; a < na; a++)
    s += fabs(w->y[a]);
  if (!isfinite(s))
    return INFINITY;
  s = 2.0 * s / (3.0 * (double)na);
  return s > est ? s : est;
}

void ng_model_modes_free(ng_model_modes *mm) {
  if (!mm)
    return;
  free(mm->cost_weight);
  free(mm->wout);
  free(mm->csign);
  free(mm->Cy);
  free(mm->lam);
  free(mm->wt);
  free(mm->col);
  free(mm->V);
  free(mm->LU);
  free(mm->ipiv);
  free(mm->W);
  memset(mm, 0, sizeof *mm);
}

int ng_model_modes_init(ng_model_modes *mm, const ng_model *m, ng_error *err) {
  memset(mm, 0, sizeof *mm);
  size_t n = m->n, nd = m->nd;
  const ng_descriptor *d = m->d;
  size_t nw = 0;
  for (size_t i = 0; i < n; i++)
    if (d->states[i].cost_weight != 0.0)
      nw++;
  mm->nw = nw;
  mm->cost_weight = ng_calloc(n, sizeof(double));
  mm->wout = ng_calloc(nw, sizeof(size_t));
  mm->csign = ng_calloc(nw, sizeof(double));
  mm->Cy = ng_calloc2(nw, nd, sizeof(double));
  mm->lam = ng_calloc(nd, sizeof(double complex));
  mm->wt = ng_calloc(nd, sizeof(double));
  mm->col = ng_calloc(nd, sizeof(size_t));
  mm->V = ng_calloc2(nd, nd, sizeof(double complex));
  mm->LU = ng_calloc2(nd, nd, sizeof(double complex));
  mm->ipiv = ng_calloc(nd, sizeof(int32_t));
  mm->W = ng_calloc2(nw, nd, sizeof(double complex));
  double *work = ng_calloc2(nd, 2 * nd + 2, sizeof(double));
  ng_model_work mw;
  int rc = ng_model_work_init(&mw, m, err);
  if (rc != NG_OK) {
    free(work);
    ng_model_modes_free(mm);
    return rc;
  }
  if (!mm->cost_weight || !mm->wout || !mm->csign || !mm->Cy || !mm->lam || !mm->wt || !mm->col ||
      !mm->V || !mm->LU || !mm->ipiv || !mm->W || !work) {
    rc = ng_error_set(err, NG_ENOMEM, "", "out of memory for the modes of %zu states", n);
    goto fail;
  }
  mm->ready = true;
  nw = 0;
  for (size_t i = 0; i < n; i++) {
    double c = d->states[i].cost_weight;
    mm->cost_weight[i] = c;
    if (c == 0.0)
      continue;
    mm->wout[nw] = i;
    mm->csign[nw] = c > 0.0 ? 1.0 : -1.0;
    double *cy = mm->Cy + nw * nd;
    if (d->E[i] != 0.0) {
      cy[m->slot[i]] = c;
    } else if (nd > 0) {
      /* H_i = -e_a^T A_aa^-1 A_ad: z = A_aa^-T e_a, then -z^T A_ad over the algebraic rows */
      memset(mw.b, 0, m->na * sizeof *mw.b);
      mw.b[m->slot[i]] = 1.0;
      aa_solve(m, UMFPACK_At, &mw);
      for (size_t a = 0; a < m->na; a++) {
        double za = mw.y[a];
        if (za == 0.0)
          continue;
        size_t r = m->alg[a];
        for (size_t q = d->A.rowptr[r]; q < d->A.rowptr[r + 1]; q++)
          if (d->E[d->A.col[q]] != 0.0)
            cy[m->slot[d->A.col[q]]] -= za * d->A.val[q];
      }
      for (size_t k = 0; k < nd; k++)
        cy[k] *= c;
    }
    nw++;
  }
  if (nd == 0) {
    mm->usable = true;
    goto done;
  }
  double *a = work, *vr = work + nd * nd, *wr = vr + nd * nd, *wi = wr + nd;
  memcpy(a, m->F, nd * nd * sizeof *a);
  lapack_int info = LAPACKE_dgeev(LAPACK_ROW_MAJOR, 'N', 'V', (lapack_int)nd, a, (lapack_int)nd, wr,
                                  wi, NULL, 1, vr, (lapack_int)nd);
  if (info != 0) { /* no modes: the evaluators integrate by exponentials instead */
    mm->rho = mm->omega = ng_linalg_norm1(nd, nd, m->F);
    goto done;
  }
  size_t nm = 0;
  for (size_t j = 0; j < nd; j++) {
    double r = hypot(wr[j], wi[j]);
    if (r > mm->rho)
      mm->rho = r;
    if (fabs(wi[j]) > mm->omega)
      mm->omega = fabs(wi[j]);
    if (wi[j] == 0.0) {
      for (size_t i = 0; i < nd; i++)
        mm->V[i * nd + j] = vr[i * nd + j];
      mm->lam[nm] = wr[j];
      mm->wt[nm] = 1.0;
      mm->col[nm++] = j;
    } else if (j + 1 < nd) {
      for (size_t i = 0; i < nd; i++) {
        double complex v = vr[i * nd + j] + I * vr[i * nd + j + 1];
        mm->V[i * nd + j] = v;
        mm->V[i * nd + j + 1] = conj(v);
      }
      mm->lam[nm] = wr[j] + I * wi[j];
      mm->wt[nm] = 2.0;
      mm->col[nm++] = j;
      j++;
    }
  }
  mm->nm = nm;
  /* column-major, so that the damage code's solves need no transposition */
  for (size_t i = 0; i < nd; i++)
    for (size_t j = 0; j < nd; j++)
      mm->LU[j * nd + i] = mm->V[i * nd + j];
  double anorm = 0.0;
  for (size_t j = 0; j < nd; j++) {
    double s = 0.0;
    for (size_t i = 0; i < nd; i++)
      s += cabs(mm->V[i * nd + j]);
    if (s > anorm)
      anorm = s;
  }
  double rcond = 0.0;
  if (LAPACKE_zgetrf(LAPACK_COL_MAJOR, (lapack_int)nd, (lapack_int)nd, mm->LU, (lapack_int)nd,
                     (lapack_int *)mm->ipiv) == 0 &&
      LAPACKE_zgecon(LAPACK_COL_MAJOR, '1', (lapack_int)nd, mm->LU, (lapack_int)nd, anorm,
                     &rcond) == 0 &&
      rcond >= NG_MODEL_EIG_RCOND_MIN) {
    /* W = Cy V as one complex product (BLAS zgemm) on a complex copy of Cy */
    double complex *cy = ng_calloc2(mm->nw ? mm->nw : 1, nd, sizeof *cy);
    if (!cy) {
      rc = ng_error_set(err, NG_ENOMEM, "", "out of memory for the modes of %zu states", n);
      goto fail;
    }
    for (size_t k = 0; k < mm->nw * nd; k++)
      cy[k] = mm->Cy[k];
    const double complex one = 1.0, zero = 0.0;
    if (mm->nw > 0)
      cblas_zgemm(CblasRowMajor, CblasNoTrans, CblasNoTrans, (int)mm->nw, (int)nd, (int)nd, &one,
                  cy, (int)nd, mm->V, (int)nd, &zero, mm->W, (int)nd);
    free(cy);
    mm->usable = true;
  }
  goto done;
fail:
  ng_model_modes_free(mm);
done:
  free(work);
  ng_model_work_free(&mw);
  return rc;
}

/* Below this many units (about 30 ms) the estimate takes the factor of A_aa as dense. */
#define NG_MODEL_ANALYSIS_SMALL_UNITS 1e7

/* What the LU of A_aa will hold and cost, from AMD's ordering of its symmetrised pattern, for
 * the estimate below: false when it cannot be had (out of memory, or a block of more than
 * INT32_MAX entries), the caller then assuming a dense factor. AMD orders the pattern of
 * A_aa + A_aa^T, which A_aa^T gives as well as A_aa: the algebraic rows of d's compressed rows,
 * renumbered, are A_aa^T in compressed columns, so they are handed to AMD in one pass as they
 * stand (columns ascend in each row and slot is increasing, so AMD needs no sorted copy), and
 * AMD's own symmetrisation is the only gather of the block; no values, no transposition. */
static bool lu_estimate(const ng_descriptor *d, size_t na, double *lu_nnz, double *lu_flops) {
  int32_t *slot = ng_calloc(d->n, sizeof *slot), *p = ng_calloc(na + 1, sizeof *p);
  int32_t *ix = NULL, *perm = NULL;
  bool ok = false;
  size_t bound = 0; /* entries of the algebraic rows: at least those of A_aa */
  for (size_t i = 0, a = 0; slot && i < d->n; i++)
    if (d->E[i] == 0.0) {
      slot[i] = (int32_t)a++;
      bound += d->A.rowptr[i + 1] - d->A.rowptr[i];
    }
  if (slot && p && bound <= (size_t)INT32_MAX && (ix = ng_calloc(bound, sizeof *ix)) &&
      (perm = ng_calloc(na, sizeof *perm))) {
    int32_t k = 0;
    for (size_t i = 0, a = 0; i < d->n; i++) {
      if (d->E[i] != 0.0)
        continue;
      for (size_t q = d->A.rowptr[i]; q < d->A.rowptr[i + 1]; q++)
        if (d->E[d->A.col[q]] == 0.0)
          ix[k++] = slot[d->A.col[q]];
      p[++a] = k;
    }
    /* AMD's counts for the symmetrised pattern: where the LU keeps diagonal pivots, L and U
     * each hold about the Cholesky factor's entries (224716 counted for 231286 in the 8085-state
     * benchmark, 20938 for 23026 in the large example) */
    double info[AMD_INFO];
    if (amd_order((int)na, (const int *)p, (const int *)ix, (int *)perm, NULL, info) >= AMD_OK) {
      *lu_nnz = 2.0 * info[AMD_LNZ] + (double)na;
      *lu_flops = info[AMD_NDIV] + 2.0 * info[AMD_NMULTSUBS_LU];
      ok = isfinite(*lu_nnz) && isfinite(*lu_flops);
    }
  }
  free(slot);
  free(p);
  free(ix);
  free(perm);
  return ok;
}

double ng_model_analysis_estimate_s(const ng_descriptor *d) {
  double nd = 0.0, na = 0.0, nw = 0.0;
  for (size_t i = 0; i < d->n; i++) {
    if (d->E[i] != 0.0)
      nd += 1.0;
    else
      na += 1.0;
    nw += d->states[i].cost_weight != 0.0;
  }
  double nnz = d->A.rowptr ? (double)d->A.rowptr[d->n] : 0.0;
  double dense = NG_MODEL_ANALYSIS_DENSE * nd * nd * nd + nw * nd * nd / 40.0;
  /* first as if the factor were dense: when that is small already, no symbolic analysis */
  double lu_nnz = na * na, lu_flops = 2.0 / 3.0 * na * na * na;
  double units = dense + lu_flops + (nd + nw + 8.0) * (2.0 * lu_nnz + na + nnz);
  if (units > NG_MODEL_ANALYSIS_SMALL_UNITS && na > 0.0 && na <= (double)INT32_MAX &&
      lu_estimate(d, (size_t)na, &lu_nnz, &lu_flops))
    units = fmin(units, dense + lu_flops + (nd + nw + 8.0) * (2.0 * lu_nnz + na + nnz));
  return NG_MODEL_ANALYSIS_S_PER_UNIT * units;
}

void ng_model_free(ng_model *m) {
  if (!m)
    return;
  ng_model_modes_free(&m->modes);
  free(m->diff);
  free(m->alg);
  free(m->slot);
  free(m->F);
  free(m->aa_p);
  free(m->aa_i);
  free(m->aa_x);
  if (m->aa_lu)
    umfpack_di_free_numeric(&m->aa_lu);
  memset(m, 0, sizeof *m);
}

/* The spectral abscissa of the nd x nd matrix F (copied) by LAPACKE_dgeev. */
static int spectral_abscissa(const double *F, size_t nd, double *out, ng_error *err) {
  *out = -INFINITY;
  if (nd == 0)
    return NG_OK;
  double *work = ng_calloc2(nd, nd + 2, sizeof(double));
  if (!work)
    return ng_error_set(err, NG_ENOMEM, "", "out of memory for the eigenvalues");
  double *a = work, *wr = work + nd * nd, *wi = wr + nd;
  memcpy(a, F, nd * nd * sizeof *a);
  lapack_int info = LAPACKE_dgeev(LAPACK_ROW_MAJOR, 'N', 'N', (lapack_int)nd, a, (lapack_int)nd, wr,
                                  wi, NULL, 1, NULL, 1);
  int rc = NG_OK;
  if (info != 0)
    rc = ng_error_set(err, NG_ENUMERIC, "",
                      "the eigenvalues of the reduced system did not converge (dgeev info %d)",
                      (int)info);
  for (size_t k = 0; k < nd && rc == NG_OK; k++)
    if (wr[k] > *out)
      *out = wr[k];
  free(work);
  return rc;
}

/* The block A_aa of d (the na algebraic states alg, slot[i] the position of state i in alg or
 * in the differential states) in compressed columns, rows ascending in each column as UMFPACK
 * requires, into *pp (na + 1), *pi and *px (the caller frees them, also on error). NG_ENOMEM, or
 * NG_ETOOBIG for more than INT32_MAX entries. */
static int gather_block(const ng_descriptor *d, const size_t *alg, const size_t *slot, size_t na,
                        int32_t **pp, int32_t **pi, double **px, ng_error *err) {
  size_t nnz = 0;
  for (size_t a = 0; a < na; a++) {
    size_t r = alg[a];
    for (size_t q = d->A.rowptr[r]; q < d->A.rowptr[r + 1]; q++)
      nnz += d->E[d->A.col[q]] == 0.0;
  }
  if (nnz > (size_t)INT32_MAX)
    return ng_error_set(err, NG_ETOOBIG, "", "the algebraic block has too many entries (%zu)", nnz);
  int32_t *p = *pp = ng_calloc(na + 1, sizeof *p);
  int32_t *ix = *pi = ng_calloc(nnz, sizeof *ix);
  double *x = *px = ng_calloc(nnz, sizeof *x);
  if (!p || !ix || !x)
    return ng_error_set(err, NG_ENOMEM, "", "out of memory for the algebraic block");
  for (size_t a = 0; a < na; a++) {
    size_t r = alg[a];
    for (size_t q = d->A.rowptr[r]; q < d->A.rowptr[r + 1]; q++)
      if (d->E[d->A.col[q]] == 0.0)
        p[slot[d->A.col[q]] + 1]++;
  }
  for (size_t b = 0; b < na; b++)
    p[b + 1] += p[b];
  /* next free position of each column, in ix's space: filled row by row, so rows ascend */
  int32_t *next = ng_calloc(na, sizeof *next);
  if (!next)
    return ng_error_set(err, NG_ENOMEM, "", "out of memory for the algebraic block");
  memcpy(next, p, na * sizeof *next);
  for (size_t a = 0; a < na; a++) {
    size_t r = alg[a];
    for (size_t q = d->A.rowptr[r]; q < d->A.rowptr[r + 1]; q++)
      if (d->E[d->A.col[q]] == 0.0) {
        size_t b = slot[d->A.col[q]];
        ix[next[b]] = (int32_t)a;
        x[next[b]++] = d->A.val[q];
      }
  }
  free(next);
  return NG_OK;
}

/* A_aa of d into m's compressed columns. */
static int gather_aa(ng_model *m, const ng_descriptor *d, ng_error *err) {
  return gather_block(d, m->alg, m->slot, m->na, &m->aa_p, &m->aa_i, &m->aa_x, err);
}

/* Factors A_aa (m->aa_*) into m->aa_lu and sets m->rcond (0 for a singular or non-finite
 * factorisation). NG_ENOMEM when UMFPACK runs out of memory. */
static int factor_aa(ng_model *m, ng_model_work *w, ng_error *err) {
  size_t na = m->na;
  void *symbolic = NULL;
  double info[UMFPACK_INFO];
  int st = umfpack_di_symbolic((int)na, (int)na, (const int *)m->aa_p, (const int *)m->aa_i,
                               m->aa_x, &symbolic, NULL, info);
  if (st == UMFPACK_OK)
    st = umfpack_di_numeric((const int *)m->aa_p, (const int *)m->aa_i, m->aa_x, symbolic,
                            &m->aa_lu, NULL, info);
  umfpack_di_free_symbolic(&symbolic);
  if (st == UMFPACK_OK || st == UMFPACK_WARNING_singular_matrix)
    m->lu_nnz = (size_t)(info[UMFPACK_LNZ] + info[UMFPACK_UNZ]);
  if (st == UMFPACK_ERROR_out_of_memory)
    return ng_error_set(err, NG_ENOMEM, "", "out of memory factoring the algebraic block");
  m->rcond = 0.0;
  if (st != UMFPACK_OK) /* singular (a warning), or an empty column the symbolic step refused */
    return NG_OK;
  double anorm = 0.0;
  for (size_t b = 0; b < na; b++) {
    double s = 0.0;
    for (int32_t q = m->aa_p[b]; q < m->aa_p[b + 1]; q++)
      s += fabs(m->aa_x[q]);
    anorm = fmax(anorm, s);
  }
  double inv = aa_inv_norm1(m, w);
  if (anorm > 0.0 && isfinite(inv) && inv > 0.0)
    m->rcond = 1.0 / (anorm * inv);
  return NG_OK;
}

/* F = E_d^-1 (A_dd - A_da A_aa^-1 A_ad), row k from z = A_aa^-T A_da[k, :]^T as
 * A_dd[k, :] - z^T A_ad. */
static void reduce_rows(ng_model *m, const ng_descriptor *d, ng_model_work *w) {
  size_t nd = m->nd, na = m->na;
  for (size_t k = 0; k < nd; k++) {
    size_t r = m->diff[k];
    double *f = m->F + k * nd;
    bool coupled = false;
    memset(w->b, 0, na * sizeof *w->b);
    for (size_t q = d->A.rowptr[r]; q < d->A.rowptr[r + 1]; q++) {
      size_t j = d->A.col[q];
      if (d->E[j] != 0.0) {
        f[m->slot[j]] = d->A.val[q];
      } else {
        w->b[m->slot[j]] = d->A.val[q];
        coupled = true;
      }
    }
    if (coupled) {
      aa_solve(m, UMFPACK_At, w);
      for (size_t a = 0; a < na; a++) {
        double za = w->y[a];
        if (za == 0.0)
          continue;
        size_t ra = m->alg[a];
        for (size_t q = d->A.rowptr[ra]; q < d->A.rowptr[ra + 1]; q++)
          if (d->E[d->A.col[q]] != 0.0)
            f[m->slot[d->A.col[q]]] -= za * d->A.val[q];
      }
    }
    double inv = 1.0 / d->E[r];
    for (size_t l = 0; l < nd; l++)
      f[l] *= inv;
  }
}

int ng_model_init(ng_model *m, const ng_descriptor *d, ng_error *err) {
  memset(m, 0, sizeof *m);
  int rc = ng_descriptor_validate(d, err);
  if (rc != NG_OK)
    return rc;
  size_t n = d->n, nd = 0, na = 0;
  if (n > (size_t)INT32_MAX)
    return ng_error_set(err, NG_ETOOBIG, "", "a model of %zu states is too large", n);
  for (size_t i = 0; i < n; i++) {
    if (d->E[i] != 0.0)
      nd++;
    else
      na++;
  }
  m->d = d;
  m->n = n;
  m->nd = nd;
  m->na = na;
  m->diff = ng_calloc(nd, sizeof(size_t));
  m->alg = ng_calloc(na, sizeof(size_t));
  m->slot = ng_calloc(n, sizeof(size_t));
  m->F = ng_calloc2(nd, nd, sizeof(double));
  ng_model_work w;
  memset(&w, 0, sizeof w);
  if (!m->diff || !m->alg || !m->slot || !m->F) {
    rc = ng_error_set(err, NG_ENOMEM, "", "out of memory for a model of %zu states", n);
    goto done;
  }
  nd = na = 0;
  for (size_t i = 0; i < n; i++) {
    if (d->E[i] != 0.0) {
      m->slot[i] = nd;
      m->diff[nd++] = i;
    } else {
      m->slot[i] = na;
      m->alg[na++] = i;
    }
  }
  if ((rc = ng_model_work_init(&w, m, err)) != NG_OK)
    goto done;
  m->rcond = 1.0;
  if (na > 0) {
    if ((rc = gather_aa(m, d, err)) != NG_OK || (rc = factor_aa(m, &w, err)) != NG_OK)
      goto done;
    if (!(m->rcond >= NG_MODEL_RCOND_MIN)) {
      rc = ng_error_set(err, NG_ESINGULAR, "/E",
                        "the algebraic block A_aa of the %zu states with E = 0 is singular "
                        "(reciprocal condition %.3g < %g): the model is not of index 1; give a "
                        "state of the dependent equations a non-zero E or fix its equation",
                        na, m->rcond, NG_MODEL_RCOND_MIN);
      goto done;
    }
  }
  reduce_rows(m, d, &w);
  for (size_t k = 0; k < nd * nd; k++)
    if (!isfinite(m->F[k])) {
      rc = ng_error_set(err, NG_ENUMERIC, "/E", "the reduced system has non-finite entries");
      goto done;
    }
  if ((rc = ng_model_modes_init(&m->modes, m, err)) != NG_OK)
    goto done;
  /* The modes hold every eigenvalue (one of each conjugate pair, of the same real part) when
   * their decomposition converged; only when it did not are the eigenvalues computed alone. */
  if (nd == 0 || m->modes.nm > 0) {
    m->spectral_abscissa = -INFINITY;
    for (size_t j = 0; j < m->modes.nm; j++)
      m->spectral_abscissa = fmax(m->spectral_abscissa, creal(m->modes.lam[j]));
  } else if ((rc = spectral_abscissa(m->F, nd, &m->spectral_abscissa, err)) != NG_OK) {
    goto done;
  }
  m->stable = m->spectral_abscissa <= ng_stability_tolerance(m->F, nd);
done:
  ng_model_work_free(&w);
  if (rc != NG_OK)
    ng_model_free(m);
  return rc;
}
