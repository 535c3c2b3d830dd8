/* descriptor.h: the linear descriptor model E x' = A x + b v that every network is reduced to. */
#ifndef NG_DESCRIPTOR_H
#define NG_DESCRIPTOR_H

#include <stdbool.h>
#include <stddef.h>

#include "base/error.h"

#define NG_NAME_MAX 64

typedef enum ng_infra { NG_INFRA_POWER = 0, NG_INFRA_GAS = 1, NG_INFRA_WATER = 2 } ng_infra;

/* One state of the model. subsystem indexes ng_descriptor.subsystems. */
typedef struct ng_state {
  char name[NG_NAME_MAX];
  size_t subsystem;
  ng_infra infra;
  double cost_weight; /* c_i: weight of |x_i| (or x_i) in the power-cost deviation */
  bool attackable;
} ng_state;

/* A subsystem: the defender's unit of monitoring. */
typedef struct ng_subsystem {
  char name[NG_NAME_MAX];
  ng_infra infra;
} ng_subsystem;

/* A sparse n x n matrix in compressed sparse rows: row i holds the entries
 * col[rowptr[i] .. rowptr[i + 1] - 1], columns strictly ascending, values val (never an exact 0).
 * Memory 8 (n + 1) + 16 nnz bytes. */
typedef struct ng_sparse {
  size_t nnz;
  size_t cap;     /* room while filled by ng_descriptor_push_A, else 0 */
  size_t *rowptr; /* n + 1 */
  size_t *col;    /* nnz */
  double *val;    /* nnz */
} ng_sparse;

/* Entries (i, j, v) collected in any order, duplicates summed when they become a matrix
 * (ng_descriptor_set_A), in the order they were added, so a sum is bitwise the one of adding them
 * into a dense array in that order. An allocation failure while adding is remembered (failed) and
 * reported by ng_descriptor_set_A, so that assembly code adds without checking each entry. */
typedef struct ng_triplets {
  size_t len, cap;
  size_t *row, *col;
  double *val;
  bool failed;
} ng_triplets;

/* The model. E is diagonal (length n); A is sparse (CSR). All arrays owned. Memory
 * (sizeof(ng_state) + 16) n + 16 nnz(A) bytes (112 n + 16 nnz) besides the subsystems. */
typedef struct ng_descriptor {
  size_t n;
  size_t n_subsystems;
  ng_state *states;         /* n */
  ng_subsystem *subsystems; /* n_subsystems */
  double *E;                /* n */
  ng_sparse A;              /* n x n */
} ng_descriptor;

/* Allocates a zeroed model with n states and n_subsystems subsystems (A has no entries). Returns
 * NG_OK, or NG_ENOMEM; on error d is left empty and safe to free. */
int ng_descriptor_alloc(ng_descriptor *d, size_t n, size_t n_subsystems, ng_error *err);

/* Releases the arrays of d and empties it. Safe on an empty or zeroed descriptor. */
void ng_descriptor_free(ng_descriptor *d);

/* Deep copy of src into dst (dst must be empty). NG_OK or NG_ENOMEM. */
int ng_descriptor_copy(ng_descriptor *dst, const ng_descriptor *src, ng_error *err);

/* An empty list; ng_triplets_free releases it (safe on an empty one). */
void ng_triplets_init(ng_triplets *t);
void ng_triplets_free(ng_triplets *t);

/* Appends (i, j, v), growing the list geometrically; on allocation failure sets t->failed and
 * drops the entry. */
void ng_triplets_add(ng_triplets *t, size_t i, size_t j, double v);

/* Replaces d->A by the matrix of t: entries sorted by row then column (a stable counting sort,
 * O(nnz + n)), duplicates summed in the order added, sums that are exactly 0 dropped (NaN kept,
 * for ng_descriptor_validate to report). NG_EINVAL for an index >= d->n, NG_ENOMEM when t failed
 * or on allocation failure; d->A is then unchanged. */
int ng_descriptor_set_A(ng_descriptor *d, const ng_triplets *t, ng_error *err);

/* Replaces d->A by the non-zero entries of the dense row-major n x n array A (tests, small
 * models). Errors as ng_descriptor_set_A. */
int ng_descriptor_set_A_dense(ng_descriptor *d, const double *A, ng_error *err);

/* Filling d->A row by row without a triplet list (16 bytes per entry in all): reserve room for
 * cap entries (d->A is emptied; NG_ENOMEM leaves it unchanged), push each non-zero entry in
 * row-major order (rows ascending, columns ascending within a row; at most cap of them, extra
 * ones are dropped), then finish, which completes the row starts. */
int ng_descriptor_reserve_A(ng_descriptor *d, size_t cap, ng_error *err);
void ng_descriptor_push_A(ng_descriptor *d, size_t i, size_t j, double v);
void ng_descriptor_finish_A(ng_descriptor *d);

/* A(i, j) (0 where no entry is stored), by bisection in row i. i, j < d->n. */
double ng_descriptor_A_at(const ng_descriptor *d, size_t i, size_t j);

/* Name of an infrastructure ("power", "gas", "water"). */
const char *ng_infra_name(ng_infra infra);

#endif
