/* expm.c: matrix exponential by scaling and squaring with Pade approximants (Higham 2005). */
#include "model/expm.h"

#include <lapacke.h>
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "base/alloc.h"
#include "base/linalg.h"

/* theta_m of Higham (2005), table 2.3: the largest 1-norm for which the [m/m] Pade approximant
 * meets unit roundoff in backward error. */
static const double theta[5] = {1.495585217958292e-2, 2.539398330063230e-1, 9.504178996162932e-1,
                                2.097847961257068e0, 5.371920351148152e0};
static const int degree[5] = {3, 5, 7, 9, 13};

static const double b3[4] = {120.0, 60.0, 12.0, 1.0};
static const double b5[6] = {30240.0, 15120.0, 3360.0, 420.0, 30.0, 1.0};
static const double b7[8] = {17297280.0, 8648640.0, 1995840.0, 277200.0,
                             25200.0,    1512.0,    56.0,      1.0};
static const double b9[10] = {17643225600.0, 8821612800.0, 2075673600.0, 302702400.0, 30270240.0,
                              2162160.0,     110880.0,     3960.0,       90.0,        1.0};
static const double b13[14] = {64764752532480000.0,
                               32382376266240000.0,
                               7771770303897600.0,
                               1187353796428800.0,
                               129060195264000.0,
                               10559470521600.0,
                               670442572800.0,
                               33522128640.0,
                               1323241920.0,
                               40840800.0,
                               960960.0,
                               16380.0,
                               182.0,
                               1.0};

/* Builds U (odd part) and V (even part) of the degree-m Pade approximant of A (n x n) into U, V,
 * using the scratch matrices P (5 * n * n: A^2, A^4, A^6, A^8 and one more). */
static void pade_uv(const double *A, size_t n, int m, double *U, double *V, double *P) {
  size_t nn = n * n;
  double *A2 = P, *A4 = P + nn, *A6 = P + 2 * nn, *T = P + 4 * nn;
  ng_linalg_matmul(n, n, n, A, A, A2);
  if (m == 13) {
    ng_linalg_matmul(n, n, n, A2, A2, A4);
    ng_linalg_matmul(n, n, n, A4, A2, A6);
    const double *b = b13;
    for (size_t k = 0; k < nn; k++)
      T[k] = b[13] * A6[k] + b[11] * A4[k] + b[9] * A2[k];
    ng_linalg_matmul(n, n, n, A6, T, U);
    for (size_t k = 0; k < nn; k++)
      U[k] += b[7] * A6[k] + b[5] * A4[k] + b[3] * A2[k];
    for (size_t i = 0; i < n; i++)
      U[i * n + i] += b[1];
    memcpy(T, U, nn * sizeof *T);
    ng_linalg_matmul(n, n, n, A, T, U);
    for (size_t k = 0; k < nn; k++)
      T[k] = b[12] * A6[k] + b[10] * A4[k] + b[8] * A2[k];
    ng_linalg_matmul(n, n, n, A6, T, V);
    for (size_t k = 0; k < nn; k++)
      V[k] += b[6] * A6[k] + b[4] * A4[k] + b[2] * A2[k];
    for (size_t i = 0; i < n; i++)
      V[i * n + i] += b[0];
    return;
  }
  const double *b = m == 3 ? b3 : m == 5 ? b5 : m == 7 ? b7 : b9;
  double *A8 = P + 3 * nn;
  if (m >= 5)
    ng_linalg_matmul(n, n, n, A2, A2, A4);
  if (m >= 7)
    ng_linalg_matmul(n, n, n, A4, A2, A6);
  if (m >= 9)
    ng_linalg_matmul(n, n, n, A4, A4, A8);
  memset(T, 0, nn * sizeof *T);
  memset(V, 0, nn * sizeof *V);
  for (size_t i = 0; i < n; i++) {
    T[i * n + i] = b[1];
    V[i * n + i] = b[0];
  }
  int half = m / 2; /* m = 2 half + 1 */
  for (int j = 1; j <= half; j++) {
    const double *Pj = j == 1 ? A2 : j == 2 ? A4 : j == 3 ? A6 : A8;
    double bo = b[2 * j + 1], be = b[2 * j];
    for (size_t k = 0; k < nn; k++) {
      T[k] += bo * Pj[k];
      V[k] += be * Pj[k];
    }
  }
  ng_linalg_matmul(n, n, n, A, T, U);
}

int ng_expm(const double *A, size_t n, double *out, ng_error *err) {
  if (n == 0)
    return NG_OK;
  size_t bytes;
  if (n > (size_t)INT32_MAX || !ng_size_mul3(n, n, sizeof(double), &bytes))
    return ng_error_set(err, NG_ENOMEM, "", "a %zu x %zu matrix exponential is too large", n, n);
  size_t nn = n * n;
  for (size_t k = 0; k < nn; k++)
    if (!isfinite(A[k]))
      return ng_error_set(err, NG_EINVAL, "", "matrix entry (%zu, %zu) is not finite", k / n,
                          k % n);
  double *work = ng_calloc2(9, nn, sizeof(double));
  lapack_int *ipiv = ng_calloc(n, sizeof(lapack_int));
  double *dscale = ng_calloc(n, sizeof(double));
  int rc = NG_OK;
  if (!work || !ipiv || !dscale) {
    rc = ng_error_set(err, NG_ENOMEM, "", "out of memory for a %zu x %zu exponential", n, n);
    goto done;
  }
  double *As = work, *U = work + nn, *V = work + 2 * nn, *P = work + 3 * nn; /* P: 5 nn */
  double *N = work + 8 * nn;
  /* Diagonal balancing (dgebal, scaling only, powers of 2: exact) when it lowers the norm:
   * exp(A) = D exp(D^-1 A D) D^-1; it removes the overscaling of badly scaled matrices. */
  double *Bal = P; /* scratch until As is formed */
  lapack_int ilo = 1, ihi = (lapack_int)n;
  memcpy(Bal, A, nn * sizeof *Bal);
  const double *Ause = A;
  double norm = ng_linalg_norm1(n, n, A);
  int balanced = 0;
  if (n > 1 && LAPACKE_dgebal(LAPACK_ROW_MAJOR, 'S', (lapack_int)n, Bal, (lapack_int)n, &ilo, &ihi,
                              dscale) == 0) {
    double bn = ng_linalg_norm1(n, n, Bal);
    if (bn < 0.5 * norm) {
      norm = bn;
      Ause = Bal;
      balanced = 1;
    }
  }
  int m = 13, s = 0;
  for (int i = 0; i < 4; i++)
    if (norm <= theta[i]) {
      m = degree[i];
      break;
    }
  if (m == 13 && norm > theta[4]) {
    s = (int)ceil(log2(norm / theta[4]));
    if (s < 0)
      s = 0;
  }
  double scale = ldexp(1.0, -s);
  for (size_t k = 0; k < nn; k++)
    As[k] = Ause[k] * scale;
  pade_uv(As, n, m, U, V, P);
  /* (V - U) R = (V + U) */
  for (size_t k = 0; k < nn; k++) {
    double u = U[k], v = V[k];
    P[k] = v - u;
    N[k] = v + u;
  }
  lapack_int info = LAPACKE_dgesv(LAPACK_ROW_MAJOR, (lapack_int)n, (lapack_int)n, P, (lapack_int)n,
                                  ipiv, N, (lapack_int)n);
  if (info != 0) {
    rc = ng_error_set(err, NG_ENUMERIC, "", "the Pade denominator solve failed (info %d)",
                      (int)info);
    goto done;
  }
  double *R = N, *S = U;
  for (int i = 0; i < s; i++) {
    ng_linalg_matmul(n, n, n, R, R, S);
    double *t = R;
    R = S;
    S = t;
  }
  for (size_t k = 0; k < nn; k++) {
    if (!isfinite(R[k])) {
      rc = ng_error_set(err, NG_ENUMERIC, "", "the exponential overflows (1-norm %g)", norm);
      break;
    }
    out[k] = R[k];
  }
  if (balanced && rc == NG_OK)
    for (size_t i = 0; i < n; i++)
      for (size_t j = 0; j < n; j++)
        out[i * n + j] *= dscale[i] / dscale[j];
done:
  free(work);
  free(ipiv);
  free(dscale);
  return rc;
}

int ng_expm_step(const double *F, const double *g, size_t n, double h, double *Phi, double *gam,
                 ng_error *err) {
  if (!isfinite(h))
    return ng_error_set(err, NG_EINVAL, "", "the step %g is not finite", h);
  size_t N = n + 1;
  double *M = ng_calloc2(N, N, 2 * sizeof(double));
  if (!M)
    return ng_error_set(err, NG_ENOMEM, "", "out of memory for a %zu-state step", n);
  double *X = M + N * N;
  for (size_t i = 0; i < n; i++) {
    for (size_t j = 0; j < n; j++)
      M[i * N + j] = F[i * n + j] * h;
    M[i * N + n] = g ? g[i] * h : 0.0;
  }
  int rc = ng_expm(M, N, X, err);
  if (rc == NG_OK) {
    for (size_t i = 0; i < n; i++) {
      memcpy(Phi + i * n, X + i * N, n * sizeof *Phi);
      if (gam)
        gam[i] = X[i * N + n];
    }
  }
  free(M);
  return rc;
}
