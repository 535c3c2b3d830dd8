/* model.h: validation and index-1 reduction of a descriptor model (docs/design.md §2.2). */
#ifndef NG_MODEL_H
#define NG_MODEL_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#include "base/error.h"
#include "model/descriptor.h"

/* Smallest reciprocal condition number of A_aa accepted as index 1. */
#define NG_MODEL_RCOND_MIN 1e-12
/* Smallest reciprocal condition number of the eigenvector matrix V of F for which the damage
 * integrals use the modal form (error about eps / rcond(V), about 1e-11 relative at the limit). */
#define NG_MODEL_EIG_RCOND_MIN 1e-7

/* The modal form of F and the weighted outputs y_i = c_i x_i (c_i != 0) = Cy x_d + Dy u, computed
 * once in ng_model_init for the damage integrals (core/damage.c) and only read afterwards, so one
 * model may serve any number of concurrent readers. Complex arrays hold (re, im) pairs as C11
 * double _Complex. usable: F = V diag(lambda) V^-1 with rcond(V) >= NG_MODEL_EIG_RCOND_MIN (also
 * when nd == 0); otherwise the damage code uses its Van Loan fallback. Dy u (the jump of the
 * outputs under an input) is not stored: it is c_i (J u)_i of ng_model_input. Memory
 * 32 nd^2 (V and its LU, complex) + 24 nw nd (Cy, and W complex) + 8 n + 16 nw + 36 nd bytes;
 * while it is made also 16 nd^2 + 16 nd (dgeev's copy of F and eigenvectors). */
typedef struct ng_model_modes {
  bool ready;           /* filled by ng_model_modes_init */
  bool usable;          /* the modal form may be used */
  double *cost_weight;  /* n: the cost weights the outputs were formed with */
  size_t nw;            /* weighted outputs: states with a non-zero cost weight */
  size_t *wout;         /* nw: their state indices, ascending */
  double *csign;        /* nw: sign of c_i (c_i |x_i| = sign(c_i) |c_i x_i|) */
  double *Cy;           /* nw x nd: c_i H_i */
  double rho;           /* spectral radius of F (its 1-norm when dgeev failed) */
  double omega;         /* largest |Im lambda| */
  size_t nm;            /* modes kept: each real eigenvalue, one of each conjugate pair */
  double _Complex *lam; /* nm eigenvalues */
  double *wt;           /* nm: 1 for a real mode, 2 for a pair */
  size_t *col;          /* nm: column of V */
  double _Complex *V;   /* nd x nd eigenvectors (columns) */
  double _Complex *LU;  /* nd x nd: LU factors of V (LAPACK zgetrf), column-major */
  int32_t *ipiv;        /* nd: its pivots (lapack_int, LP64 LAPACK) */
  double _Complex *W;   /* nw x nd: Cy V */
} ng_model_modes;

/* The analysed model. With x_d the differential and x_a the algebraic states:
 *   x_d' = F x_d + G u,   x = H x_d + J u,
 * u the attack input (length n: the constant added to each state's equation). J is non-zero only on
 * algebraic rows: algebraic states jump at t = 0+ when an attack starts or stops.
 * Only F is dense. G, H and J are applied, never stored. With E_d the differential part of E and
 * A_dd, A_da, A_ad, A_aa the blocks of the descriptor's sparse A:
 *   G u = E_d^-1 (u_d - A_da A_aa^-1 u_a),
 *   H x_d = (x_d on differential rows, -A_aa^-1 A_ad x_d on algebraic rows),
 *   J u = (0 on differential rows, -A_aa^-1 u_a on algebraic rows),
 * each by one solve with the sparse LU factors of A_aa kept in the model (UMFPACK: row scaling,
 * threshold partial pivoting, refinement; ng_model_input, ng_model_output).
 * Memory in bytes: 8 nd^2 (F) + 16 n (diff, alg, slot) + 12 nnz(A_aa) + 4 na (A_aa's columns) +
 * UMFPACK's factors (about 12 per entry of L + U; a few times nnz(A_aa) for networks) + the modes
 * above (32 nd^2 + 24 nw nd + O(n)). With the descriptor (112 n + 16 nnz(A)) an analysed model
 * takes about 40 nd^2 + 24 nw nd + 16 nnz(A) + 12 nnz(L + U) + 150 n, and up to 16 nd^2 more
 * while ng_model_init runs: nothing is O(n^2) except through nd (it was 8 n^2 for A, 8 n^2 for
 * J, 16 n nd for G and H, 8 nw n for Dy, and 16 na^2 of scratch). */
typedef struct ng_model {
  const ng_descriptor *d; /* borrowed: must outlive the model */
  size_t n, nd, na;
  size_t *diff;             /* nd indices of differential states, ascending */
  size_t *alg;              /* na indices of algebraic states, ascending */
  size_t *slot;             /* n: position of state i in diff or alg */
  double *F;                /* nd x nd */
  int32_t *aa_p, *aa_i;     /* A_aa in compressed columns: na + 1 column starts, row indices */
  double *aa_x;             /* its values */
  void *aa_lu;              /* UMFPACK numeric factors of A_aa (NULL when na == 0) */
  size_t lu_nnz;            /* entries of their L + U (0 when na == 0) */
  double rcond;             /* reciprocal condition number of A_aa (1 when na == 0) */
  double spectral_abscissa; /* max real part of the eigenvalues of F (-inf when nd == 0) */
  /* No mode grows: spectral_abscissa <= the model's tolerance (model/stability.h), so also true
   * for a marginal model (an exact zero eigenvalue, whatever the sign of its rounding). */
  bool stable;
  ng_model_modes modes; /* the modal form for the damage integrals */
} ng_model;

/* Scratch of the solves with A_aa: each thread that applies a model uses its own. Memory
 * 8 n + 84 na bytes. */
typedef struct ng_model_work {
  int32_t *wi;      /* na: UMFPACK's integer workspace */
  double *w;        /* 5 na: its refinement workspace */
  double *b;        /* na: right-hand side */
  double *y;        /* na: solution */
  double *u;        /* n: a unit input */
  double *r;        /* na: residual, then its correction */
  long double *acc; /* na: the residual's accumulators */
} ng_model_work;

/* Allocates the scratch for m (analysed). NG_OK or NG_ENOMEM (then w empty). */
int ng_model_work_init(ng_model_work *w, const ng_model *m, ng_error *err);
void ng_model_work_free(ng_model_work *w);

/* g = G u (nd) and, when ju is not NULL, ju = J u (n, zero on differential rows) for the input u
 * (n) of the analysed model m: one solve with A_aa when u has an algebraic entry, O(nnz(A) +
 * nnz(L + U)). Cannot fail on an analysed model (A_aa was factored and found regular). */
void ng_model_input(const ng_model *m, const double *u, double *g, double *ju, ng_model_work *w);

/* ng_model_input for u = mag e_j: state j attacked alone (a column of G and J). */
void ng_model_input_state(const ng_model *m, size_t j, double mag, double *g, double *ju,
                          ng_model_work *w);

/* x = H x_d + J u (n) for the reduced state xd (nd) and the input u (n, or NULL for none): the
 * differential states copied, the algebraic ones by one solve with A_aa. */
void ng_model_output(const ng_model *m, const double *xd, const double *u, double *x,
                     ng_model_work *w);

/* Checks d: n > 0, subsystem indices in range, names non-empty and unique, E and A finite, cost
 * weights finite. Errors carry pointers "/states/3/name", "/E/2", "/A/1/4". */
int ng_descriptor_validate(const ng_descriptor *d, ng_error *err);

/* Validates d and reduces it to m: A_aa factored by UMFPACK, its 1-norm reciprocal condition
 * number estimated as LAPACK's dgecon does (Hager and Higham's estimator of ||A_aa^-1||_1 from
 * solves); F = E_d^-1 (A_dd - A_da A_aa^-1 A_ad) row by row, each row one transposed solve, so
 * that no n x n or na x nd array is formed. Every solve ends with a refinement step on residuals
 * in long double, so F, G, H, J and Cy are accurate to a few eps of their largest entries while
 * eps cond(A_aa) << 1 (test_sparse_reduction: within 6e-16 of a dense LAPACKE reduction refined
 * the same way on case118 + gaslib-40-E + Net3, where cond(A_aa) is about 1e8). Refuses
 * (NG_ESINGULAR, pointer "/E") a singular A_aa or one with rcond < NG_MODEL_RCOND_MIN; computes the
 * spectral abscissa with LAPACKE (dgeev) and reports, never refuses, an unstable reduced system. On
 * error m is empty and safe to free. */
int ng_model_init(ng_model *m, const ng_descriptor *d, ng_error *err);

void ng_model_free(ng_model *m);

/* Seconds per unit of the analysis cost model below, single-threaded OpenBLAS on the 2-core
 * development machine while busy (a 1000-state eigen decomposition with eigenvectors took 1.0 s
 * under load 3; idle, about a third less): deliberately the pessimistic end. */
#define NG_MODEL_ANALYSIS_S_PER_UNIT 3.3e-9

/* Units per nd^3 of the dense part of the analysis: the eigen decomposition of F with its
 * eigenvectors and the complex LU of the eigenvector matrix. */
#define NG_MODEL_ANALYSIS_DENSE 0.6

/* The estimated wall time in seconds of ng_model_init on descriptor d, before starting it, with
 * nd the states with E != 0, na = n - nd, nw the states with a cost weight and nnz the entries
 * of A: the dense work on F (one eigen decomposition, the complex LU of its eigenvectors,
 * W = Cy V) and the sparse reduction (the LU of A_aa, then one refined transposed solve for each
 * row of F and each weighted output, each pass also reading the algebraic rows of A), as
 * NG_MODEL_ANALYSIS_S_PER_UNIT * (NG_MODEL_ANALYSIS_DENSE nd^3 + nw nd^2 / 40 + flops(LU) +
 * (nd + nw + 8) (2 nnz(LU) + na + nnz)). nnz(LU) and flops(LU) are those of AMD's ordering of
 * A_aa's symmetrised pattern, read once from the algebraic rows of A as they stand (1.2 to 2 ms
 * at 8085 states; the LU of these blocks keeps diagonal pivots, and on the 8085-state benchmark
 * AMD's count was within 3% of the factor's), or those of a dense factor when the dense count is
 * small already (under 1e7 units) or AMD cannot run. On the 2-core machine under load 6 to 8: 2.9 s
 * estimated for the large example (2.0 to 4.9 s measured), 11.7 s for the 8085-state benchmark (8
 * to 11 s measured); idle, the analysis takes about half as long. Callers compare it with their
 * time budget before an analysis that cannot be interrupted. Never fails; 0 for n = 0. */
double ng_model_analysis_estimate_s(const ng_descriptor *d);

/* Computes the modal form and weighted outputs of an analysed model m (F, the factors of A_aa
 * and m->d set) into mm: Cy by one transposed solve per weighted algebraic state, eigenvectors by
 * LAPACKE_dgeev, V factored by zgetrf and its condition estimated by zgecon, W by one BLAS product.
 * A failed or badly conditioned decomposition is not an error: it leaves mm->usable false.
 * NG_ENOMEM on allocation failure, mm then empty. ng_model_init calls it; free with
 * ng_model_modes_free (ng_model_free does for m->modes). */
int ng_model_modes_init(ng_model_modes *mm, const ng_model *m, ng_error *err);
void ng_model_modes_free(ng_model_modes *mm);

#endif
