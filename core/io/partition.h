/* partition.h: a graph split into a given number of parts of balanced size with few cut edges
 * (METIS), e.g. to cut a network file into monitoring subsystems. */
#ifndef NG_IO_PARTITION_H
#define NG_IO_PARTITION_H

#include <stddef.h>

#include "base/error.h"

/* Options of ng_partition_graph; fill with ng_partition_params_init. */
typedef struct ng_partition_params {
  int seed;         /* METIS's random seed: the same graph and seed give the same parts */
  double imbalance; /* the largest part may hold imbalance x n / parts vertices, in [1.001, 2] */
} ng_partition_params;

/* Defaults: seed 1, imbalance 1.03 (METIS's k-way default). */
void ng_partition_params_init(ng_partition_params *p);

/* Splits the undirected graph of n vertices and n_edges edges (edges[2k], edges[2k + 1]: the
 * 0-based ends of edge k; weights[k] >= 1 its weight, or weights NULL for all 1) into n_parts
 * parts, minimising the total weight of the edges between parts (the edge cut) subject to the
 * balance of params (NULL: defaults). Fills part[i] in [0, n_parts) for every vertex and, when
 * cut is not NULL, *cut with the edge cut of that answer.
 *
 * Self-loops are ignored (they are never cut) and repeated edges count with their summed
 * weight. The graph need not be connected. n_parts == 1 puts every vertex in part 0 and
 * n_parts == n every vertex i in part i (the only balanced answers); otherwise METIS's k-way
 * method runs, and recursive bisection as well when n_parts <= 8 (where it often cuts less) or
 * k-way fails or leaves a part empty (as it does when n_parts is close to n); of the two, the
 * answer that fills every part with the smaller cut is kept. METIS is a heuristic: the cut is
 * small, not proven minimal; with parts that cannot all be of the same size, or a tight imbalance,
 * a part may exceed the balance. Deterministic for a given input and seed; reentrant (METIS keeps
 * its state per thread).
 *
 * Errors, pointers relative to the caller's parameters: NG_EINVAL "/parts" for n_parts == 0 or
 * n_parts > n, "/edges/k" for an end >= n, "/weights/k" for a weight < 1, "/imbalance" outside
 * its range; NG_ETOOBIG when n, twice the number of distinct edges or twice the total weight
 * exceeds METIS's index type (INT32_MAX); NG_ENUMERIC when METIS fails; NG_ENOMEM. On error part
 * is left unspecified. */
int ng_partition_graph(size_t n, const size_t *edges, size_t n_edges, const long *weights,
                       size_t n_parts, const ng_partition_params *params, size_t *part,
                       long long *cut, ng_error *err);

#endif
