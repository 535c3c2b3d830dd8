/* linalg.h: small dense row-major helpers private to nashgrid's numerics (not a public contract).
 */
#ifndef NG_LINALG_H
#define NG_LINALG_H

#include <stddef.h>

/* C = A B for row-major A (m x k), B (k x p), C (m x p). C must not alias A or B. */
void ng_linalg_matmul(size_t m, size_t k, size_t p, const double *A, const double *B, double *C);

/* y = A x for row-major A (m x k). y must not alias x. */
void ng_linalg_matvec(size_t m, size_t k, const double *A, const double *x, double *y);

/* The induced 1-norm (maximum absolute column sum) of the row-major m x k matrix A. */
double ng_linalg_norm1(size_t m, size_t k, const double *A);

#endif
