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

/* The model. E is diagonal (length n); A is dense, row-major, n x n. All arrays owned. */
typedef struct ng_descriptor {
  size_t n;
  size_t n_subsystems;
  ng_state *states;         /* n */
  ng_subsystem *subsystems; /* n_subsystems */
  double *E;                /* n */
  double *A;                /* n * n, A[i * n + j] */
} ng_descriptor;

/* Allocates a zeroed model with n states and n_subsystems subsystems. Returns NG_OK, or NG_ENOMEM
 * (also when n * n overflows); on error d is left empty and safe to free. */
int ng_descriptor_alloc(ng_descriptor *d, size_t n, size_t n_subsystems, ng_error *err);

/* Releases the arrays of d and empties it. Safe on an empty or zeroed descriptor. */
void ng_descriptor_free(ng_descriptor *d);

/* Deep copy of src into dst (dst must be empty). NG_OK or NG_ENOMEM. */
int ng_descriptor_copy(ng_descriptor *dst, const ng_descriptor *src, ng_error *err);

/* Name of an infrastructure ("power", "gas", "water"). */
const char *ng_infra_name(ng_infra infra);

#endif
