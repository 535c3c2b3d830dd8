/* response.c: exact sampled responses of the reduced model to an attack switched on and off. */
#include "response.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "expm.h"
#include "linalg.h"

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
  /* g = G u, ju = J u, Phi, gam, x_d at the end of the attack, x_d at a sample. */
  double *buf = ng_linalg_calloc(nd + 1, nd + 4, 1, sizeof(double));
  double *ju = ng_linalg_calloc(n, 1, 1, sizeof(double));
  if (!buf || !ju) {
    free(buf);
    free(ju);
    return ng_error_set(err, NG_ENOMEM, "", "out of memory for a response of %zu states", n);
  }
  double *Phi = buf, *g = Phi + nd * nd, *gam = g + nd, *xoff = gam + nd, *xd = xoff + nd;
  ng_linalg_matvec(nd, n, m->G, u, g);
  ng_linalg_matvec(n, n, m->J, u, ju);
  int rc = NG_OK;
  bool ends = isfinite(t_off_s);
  if (ends && nd > 0)
    rc = ng_expm_step(m->F, g, nd, t_off_s - t_on_s, Phi, xoff, err);
  for (size_t k = 0; k < nt && rc == NG_OK; k++) {
    double t = t_s[k];
    double *xk = x + k * n;
    if (t < t_on_s) {
      memset(xk, 0, n * sizeof *xk);
      continue;
    }
    bool on = !ends || t < t_off_s;
    if (nd > 0) {
      if (on) {
        rc = ng_expm_step(m->F, g, nd, t - t_on_s, Phi, xd, err);
      } else {
        rc = ng_expm_step(m->F, NULL, nd, t - t_off_s, Phi, NULL, err);
        if (rc == NG_OK)
          ng_linalg_matvec(nd, nd, Phi, xoff, xd);
      }
    }
    if (rc != NG_OK)
      break;
    ng_linalg_matvec(n, nd, m->H, xd, xk);
    if (on)
      for (size_t i = 0; i < n; i++)
        xk[i] += ju[i];
  }
  free(buf);
  free(ju);
  return rc;
}
