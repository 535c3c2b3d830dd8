/* stability.c: the stability class of a reduced model and the states of its marginal modes. */
#include "model/stability.h"

#include <lapacke.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "base/alloc.h"

double ng_stability_tolerance(const double *F, size_t nd) {
  double norm = 0.0;
  for (size_t j = 0; j < nd; j++) {
    double col = 0.0;
    for (size_t i = 0; i < nd; i++)
      col += fabs(F[i * nd + j]);
    norm = fmax(norm, col);
  }
  return NG_STABILITY_REL_TOL * norm;
}

const char *ng_stability_name(ng_stability_class c) {
  switch (c) {
  case NG_STABILITY_STABLE:
    return "stable";
  case NG_STABILITY_MARGINAL:
    return "marginal";
  case NG_STABILITY_UNSTABLE:
    return "unstable";
  }
  return "unknown";
}

void ng_stability_free(ng_stability *s) {
  for (size_t k = 0; k < s->n_modes; k++)
    free(s->modes[k].states);
  memset(s, 0, sizeof *s);
}

/* The states moved by the eigenvector (vr + i vi over the differential states) of a mode: x =
 * H v over all n states (its real and imaginary parts by ng_model_output), kept where |x_i| >=
 * NG_STABILITY_STATE_FRACTION max |x|. mag and xr, xi hold n values, v nd. */
static int mode_states(const ng_model *m, const double *vr, const double *vi, size_t stride,
                       ng_marginal_mode *mode, double *mag, double *v, double *xr, double *xi,
                       ng_model_work *w) {
  size_t n = m->n, nd = m->nd;
  for (size_t k = 0; k < nd; k++)
    v[k] = vr[k * stride];
  ng_model_output(m, v, NULL, xr, w);
  if (vi) {
    for (size_t k = 0; k < nd; k++)
      v[k] = vi[k * stride];
    ng_model_output(m, v, NULL, xi, w);
  }
  double top = 0.0;
  for (size_t i = 0; i < n; i++) {
    mag[i] = hypot(xr[i], vi ? xi[i] : 0.0);
    top = fmax(top, mag[i]);
  }
  size_t count = 0;
  for (size_t i = 0; i < n; i++)
    count += top > 0.0 && mag[i] >= NG_STABILITY_STATE_FRACTION * top;
  mode->states = ng_calloc(count ? count : 1, sizeof *mode->states);
  if (!mode->states)
    return NG_ENOMEM;
  for (size_t i = 0; i < n; i++)
    if (top > 0.0 && mag[i] >= NG_STABILITY_STATE_FRACTION * top)
      mode->states[mode->n_states++] = i;
  return NG_OK;
}

int ng_model_stability(const ng_model *m, ng_stability *out, ng_error *err) {
  memset(out, 0, sizeof *out);
  size_t nd = m->nd;
  if (nd == 0)
    return NG_OK;
  out->tolerance = ng_stability_tolerance(m->F, nd);
  double a = m->spectral_abscissa;
  out->cls = a > out->tolerance     ? NG_STABILITY_UNSTABLE
             : a >= -out->tolerance ? NG_STABILITY_MARGINAL
                                    : NG_STABILITY_STABLE;
  if (out->cls != NG_STABILITY_MARGINAL)
    return NG_OK;
  double *work = ng_calloc2(nd, 2 * nd + 2, sizeof(double));
  double *mag = ng_calloc2(m->n, 3, sizeof *mag), *v = ng_calloc(nd, sizeof *v);
  ng_model_work mw;
  int rc = ng_model_work_init(&mw, m, NULL);
  if (!work || !mag || !v || rc != NG_OK) {
    rc = ng_error_set(err, NG_ENOMEM, "", "out of memory for the marginal modes");
    goto done;
  }
  double *A = work, *V = work + nd * nd, *wr = V + nd * nd, *wi = wr + nd;
  memcpy(A, m->F, nd * nd * sizeof *A);
  lapack_int info = LAPACKE_dgeev(LAPACK_ROW_MAJOR, 'N', 'V', (lapack_int)nd, A, (lapack_int)nd, wr,
                                  wi, NULL, 1, V, (lapack_int)nd);
  if (info != 0) {
    rc = ng_error_set(err, NG_ENUMERIC, "",
                      "the eigenvectors of the reduced system did not converge (dgeev info %d)",
                      (int)info);
    goto done;
  }
  /* dgeev stores a conjugate pair k, k+1 as columns re = V[:, k], im = V[:, k+1]. */
  for (size_t k = 0; k < nd && rc == NG_OK; k++) {
    bool pair = wi[k] != 0.0 && k + 1 < nd;
    if (fabs(wr[k]) <= out->tolerance) {
      out->n_marginal++;
      if (out->n_modes < NG_STABILITY_MAX_MODES) {
        ng_marginal_mode *mode = &out->modes[out->n_modes++];
        mode->re = wr[k];
        mode->im = pair ? fabs(wi[k]) : 0.0;
        if (mode_states(m, V + k, pair ? V + k + 1 : NULL, nd, mode, mag, v, mag + m->n,
                        mag + 2 * m->n, &mw) != NG_OK)
          rc = ng_error_set(err, NG_ENOMEM, "", "out of memory for the marginal modes");
      }
    }
    if (pair)
      k++;
  }
done:
  free(work);
  free(mag);
  free(v);
  ng_model_work_free(&mw);
  if (rc != NG_OK)
    ng_stability_free(out);
  return rc;
}
