/* model.h: validation and index-1 reduction of a descriptor model (DESIGN 2.1). */
#ifndef NG_MODEL_H
#define NG_MODEL_H

#include <stdbool.h>
#include <stddef.h>

#include "descriptor.h"
#include "error.h"

/* Smallest reciprocal condition number of A_aa accepted as index 1. */
#define NG_MODEL_RCOND_MIN 1e-12

/* The analysed model. With x_d the differential and x_a the algebraic states:
 *   x_d' = F x_d + G u,   x = H x_d + J u,
 * u the attack input (length n: the constant added to each state's equation). J is non-zero only on
 * algebraic rows: algebraic states jump at t = 0+ when an attack starts or stops. */
typedef struct ng_model {
  const ng_descriptor *d; /* borrowed: must outlive the model */
  size_t n, nd, na;
  size_t *diff;             /* nd indices of differential states, ascending */
  size_t *alg;              /* na indices of algebraic states, ascending */
  size_t *slot;             /* n: position of state i in diff or alg */
  double *F;                /* nd x nd */
  double *G;                /* nd x n */
  double *H;                /* n x nd */
  double *J;                /* n x n */
  double rcond;             /* reciprocal condition number of A_aa (1 when na == 0) */
  double spectral_abscissa; /* max real part of the eigenvalues of F (-inf when nd == 0) */
  bool stable;              /* spectral_abscissa < 0 */
} ng_model;

/* Checks d: n > 0, subsystem indices in range, names non-empty and unique, E and A finite, cost
 * weights finite. Errors carry pointers "/states/3/name", "/E/2", "/A/1/4". */
int ng_descriptor_validate(const ng_descriptor *d, ng_error *err);

/* Validates d and reduces it to m. Refuses (NG_ESINGULAR, pointer "/E") a singular A_aa or one
 * with rcond < NG_MODEL_RCOND_MIN; computes the spectral abscissa with LAPACKE (dgeev) and reports,
 * never refuses, an unstable reduced system. On error m is empty and safe to free. */
int ng_model_init(ng_model *m, const ng_descriptor *d, ng_error *err);

void ng_model_free(ng_model *m);

#endif
