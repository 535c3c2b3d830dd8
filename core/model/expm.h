/* expm.h: the matrix exponential and the Van Loan block form for responses and their integrals. */
#ifndef NG_EXPM_H
#define NG_EXPM_H

#include <stddef.h>

#include "base/error.h"

/* out = exp(A) for the n x n row-major A, by scaling and squaring with Pade approximants of degree
 * 3..13 (Higham 2005), the Pade systems solved with LAPACKE. Accurate to a few ulps times the
 * condition of the exponential, also for non-normal and defective A. NG_EINVAL on non-finite A,
 * NG_ENUMERIC when a solve fails. out may not alias A. */
int ng_expm(const double *A, size_t n, double *out, ng_error *err);

/* Van Loan: for x' = F x + g over a step of h seconds, Phi = exp(F h) (n x n) and, when gam is not
 * NULL, gam = int_0^h exp(F s) ds g (n), both from one exponential of the block matrix
 * [[F, g], [0, 0]] h; so x(h) = Phi x(0) + gam. */
int ng_expm_step(const double *F, const double *g, size_t n, double h, double *Phi, double *gam,
                 ng_error *err);

#endif
