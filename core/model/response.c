/* response.c: exact sampled responses of the reduced model to an attack switched on and off. */
#include "model/response.h"

#include <float.h>
#include <math.h>
#include <stdbool.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "base/alloc.h"
#include "base/linalg.h"
#include "model/expm.h"

int ng_response_sample(const ng_model *m, const double *u, double t_on_s, double t_off_s,
                       const double *t_s, size_t nt, double *x, ng_error *err) {
  char ptr[NG_POINTER_MAX];
  size_t n = m->n, nd = m->nd;
  for (size_t j = 0; j < n; j++)
    if (!isfinite(u[j])) {
      snprintf(ptr, sizeof ptr, "/u/%zu", j);
      return ng_error_set(err, NG_EINVAL, ptr, "the attack input of state %zu is not finite", j);
    }
  if (!isfinite(t_on_s) || t_on_s < 0.0)
    return ng_error_set(err, NG_EINVAL, "/t_on_s", "the attack start %g must be finite and >= 0",
                        t_on_s);
  if (isnan(t_off_s) || t_off_s < t_on_s)
    return ng_error_set(err, NG_EINVAL, "/t_off_s", "the attack end %g must not precede its start",
                        t_off_s);
  for (size_t k = 0; k < nt; k++)
    if (!isfinite(t_s[k]) || t_s[k] < 0.0 || (k > 0 && t_s[k] < t_s[k - 1])) {
      snprintf(ptr, sizeof ptr, "/t_s/%zu", k);
      return ng_error_set(err, NG_EINVAL, ptr,
                          "sample time %g must be finite, >= 0 and not below the previous one",
                          t_s[k]);
    }
  /* g = G u; Phi and the step's Phi_h, gam_h; x_d at the end of the attack, at a
   * sample and after a step. */
  double *buf = ng_calloc2(2 * nd + 1, nd + 3, sizeof(double));
  ng_model_work w;
  if (ng_model_work_init(&w, m, err) != NG_OK) {
    free(buf);
    return NG_ENOMEM;
  }
  if (!buf) {
    ng_model_work_free(&w);
    return ng_error_set(err, NG_ENOMEM, "", "out of memory for a response of %zu states", n);
  }
  double *Phi = buf, *Phih = Phi + nd * nd, *g = Phih + nd * nd, *gamh = g + nd, *xoff = gamh + nd,
         *xd = xoff + nd, *xn = xd + nd;
  ng_model_input(m, u, g, NULL, &w);
  int rc = NG_OK;
  bool ends = isfinite(t_off_s);
  if (ends && nd > 0)
    rc = ng_expm_step(m->F, g, nd, t_off_s - t_on_s, Phi, xoff, err);
  /* Equal steps reuse one exponential: x_d(t + h) = Phi_h x_d(t) (+ gam_h while on). A chain of
   * steps starts at a fresh evaluation that follows two equal steps in one phase; it is followed
   * while the time it stands for, t0 + j h, is within STEP_TOL of the sample time, and for at most
   * STEP_CHAIN steps, so the result differs from evaluating every sample afresh only by rounding
   * (of the order of STEP_CHAIN ulps of the response for a stable system). */
  enum { PHASE_NONE, PHASE_ON, PHASE_OFF } prev = PHASE_NONE;
  const double STEP_TOL = 8.0 * DBL_EPSILON;
  const int STEP_CHAIN = 128;
  double t_prev = 0.0, dt_prev = -1.0, h = -1.0, t0 = 0.0;
  bool chain = false;
  int steps = 0; /* steps of the chain taken from t0 */
  for (size_t k = 0; k < nt && rc == NG_OK; k++) {
    double t = t_s[k];
    double *xk = x + k * n;
    if (t < t_on_s) {
      memset(xk, 0, n * sizeof *xk);
      prev = PHASE_NONE;
      chain = false;
      continue;
    }
    bool on = !ends || t < t_off_s;
    int phase = on ? PHASE_ON : PHASE_OFF;
    bool same = phase == (int)prev;
    if (nd > 0) {
      double dt = t - t_prev, tol = STEP_TOL * fabs(t);
      if (same && dt == 0.0) {
        /* the same time again: x_d is unchanged */
      } else if (same && chain && steps < STEP_CHAIN &&
                 fabs(t0 + (double)(steps + 1) * h - t) <= tol) {
        ng_linalg_matvec(nd, nd, Phih, xd, xn);
        if (on)
          for (size_t r = 0; r < nd; r++)
            xn[r] += gamh[r];
        memcpy(xd, xn, nd * sizeof *xd);
        steps++;
      } else {
        if (on) {
          rc = ng_expm_step(m->F, g, nd, t - t_on_s, Phi, xd, err);
        } else {
          rc = ng_expm_step(m->F, NULL, nd, t - t_off_s, Phi, NULL, err);
          if (rc == NG_OK)
            ng_linalg_matvec(nd, nd, Phi, xoff, xd);
        }
        chain = false;
        if (rc == NG_OK && same && dt > 0.0 && fabs(dt - dt_prev) <= tol) {
          if (dt != h)
            rc = ng_expm_step(m->F, g, nd, dt, Phih, gamh, err);
          h = rc == NG_OK ? dt : -1.0;
          chain = rc == NG_OK;
          t0 = t;
          steps = 0;
        }
      }
      dt_prev = same ? dt : -1.0;
    }
    if (rc != NG_OK)
      break;
    prev = phase;
    t_prev = t;
    /* x = H x_d (+ J u while on): one sparse solve for the algebraic states */
    ng_model_output(m, xd, on ? u : NULL, xk, &w);
  }
  free(buf);
  ng_model_work_free(&w);
  return rc;
}
