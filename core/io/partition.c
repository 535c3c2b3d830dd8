/* partition.c: graph partitioning by METIS on a CSR graph built with checked sizes. */
#include "io/partition.h"

#include <math.h>
#include <stdbool.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <metis.h>

#include "base/alloc.h"

void ng_partition_params_init(ng_partition_params *p) {
  p->seed = 1;
  p->imbalance = 1.03;
}

/* An undirected edge with u < v and its weight. */
typedef struct wedge {
  idx_t u, v, w;
} wedge;

static int wedge_cmp(const void *a, const void *b) {
  const wedge *x = a, *y = b;
  if (x->u != y->u)
    return x->u < y->u ? -1 : 1;
  if (x->v != y->v)
    return x->v < y->v ? -1 : 1;
  return 0;
}

/* The graph METIS is given: CSR adjacency (each edge in both lists) with weights. */
typedef struct csr {
  idx_t n;
  wedge *e; /* the distinct edges, sorted */
  size_t m;
  idx_t *xadj, *adjncy, *adjwgt;
} csr;

static void csr_free(csr *g) {
  free(g->e);
  free(g->xadj);
  free(g->adjncy);
  free(g->adjwgt);
}

/* Checks the edges and collects the distinct ones (self-loops dropped, repeats merged). */
static int collect_edges(csr *g, const size_t *edges, size_t n_edges, const long *weights,
                         ng_error *err) {
  char ptr[48];
  g->e = ng_calloc(n_edges, sizeof *g->e);
  if (!g->e)
    return ng_error_set(err, NG_ENOMEM, "", "out of memory for %zu edges", n_edges);
  long long total = 0; /* twice the weight, as METIS sums it over both adjacency lists */
  size_t m = 0;
  for (size_t k = 0; k < n_edges; k++) {
    size_t a = edges[2 * k], b = edges[2 * k + 1];
    if (a >= (size_t)g->n || b >= (size_t)g->n) {
      snprintf(ptr, sizeof ptr, "/edges/%zu", k);
      return ng_error_set(err, NG_EINVAL, ptr,
                          "edge %zu (%zu, %zu) has an end beyond the %ld vertices", k, a, b,
                          (long)g->n);
    }
    long w = weights ? weights[k] : 1;
    if (w < 1) {
      snprintf(ptr, sizeof ptr, "/weights/%zu", k);
      return ng_error_set(err, NG_EINVAL, ptr, "edge weight %ld is below 1", w);
    }
    if (w > IDX_MAX / 2 || (total += 2 * (long long)w) > IDX_MAX)
      return ng_error_set(err, NG_ETOOBIG, "/weights", "twice the total edge weight exceeds %lld",
                          (long long)IDX_MAX);
    if (a == b)
      continue;
    g->e[m].u = (idx_t)(a < b ? a : b);
    g->e[m].v = (idx_t)(a < b ? b : a);
    g->e[m].w = (idx_t)w;
    m++;
  }
  qsort(g->e, m, sizeof *g->e, wedge_cmp);
  size_t d = 0; /* merge repeats; the sums stay within the total checked above */
  for (size_t k = 0; k < m; k++) {
    if (d > 0 && g->e[d - 1].u == g->e[k].u && g->e[d - 1].v == g->e[k].v)
      g->e[d - 1].w += g->e[k].w;
    else
      g->e[d++] = g->e[k];
  }
  g->m = d;
  if (g->m > (size_t)IDX_MAX / 2)
    return ng_error_set(err, NG_ETOOBIG, "/edges", "%zu distinct edges: twice that exceeds %lld",
                        g->m, (long long)IDX_MAX);
  return NG_OK;
}

/* Builds the adjacency lists of the collected edges. */
static int build_csr(csr *g, ng_error *err) {
  size_t n = (size_t)g->n, nnz = 2 * g->m;
  g->xadj = ng_calloc(n + 1, sizeof *g->xadj);
  g->adjncy = ng_calloc(nnz, sizeof *g->adjncy);
  g->adjwgt = ng_calloc(nnz, sizeof *g->adjwgt);
  if (!g->xadj || !g->adjncy || !g->adjwgt)
    return ng_error_set(err, NG_ENOMEM, "", "out of memory for a graph of %zu edges", g->m);
  for (size_t k = 0; k < g->m; k++) {
    g->xadj[g->e[k].u + 1]++;
    g->xadj[g->e[k].v + 1]++;
  }
  for (size_t i = 0; i < n; i++)
    g->xadj[i + 1] += g->xadj[i];
  /* fill each list from its start, using xadj[i] as the cursor, then shift back */
  for (size_t k = 0; k < g->m; k++) {
    const wedge *e = &g->e[k];
    idx_t a = g->xadj[e->u]++, b = g->xadj[e->v]++;
    g->adjncy[a] = e->v;
    g->adjwgt[a] = e->w;
    g->adjncy[b] = e->u;
    g->adjwgt[b] = e->w;
  }
  for (size_t i = n; i > 0; i--)
    g->xadj[i] = g->xadj[i - 1];
  g->xadj[0] = 0;
  return NG_OK;
}

/* Runs one METIS method: its return code, and *complete when no part is left empty. */
static int run_metis(csr *g, idx_t nparts, idx_t *options, bool recursive, idx_t *mpart,
                     bool *complete) {
  idx_t n = g->n, ncon = 1, objval = 0;
  int rc = recursive
               ? METIS_PartGraphRecursive(&n, &ncon, g->xadj, g->adjncy, NULL, NULL, g->adjwgt,
                                          &nparts, NULL, NULL, options, &objval, mpart)
               : METIS_PartGraphKway(&n, &ncon, g->xadj, g->adjncy, NULL, NULL, g->adjwgt, &nparts,
                                     NULL, NULL, options, &objval, mpart);
  *complete = false;
  if (rc != METIS_OK)
    return rc;
  bool *used = ng_calloc((size_t)nparts, sizeof *used);
  if (!used)
    return METIS_ERROR_MEMORY;
  idx_t n_used = 0;
  bool in_range = true;
  for (idx_t i = 0; i < n; i++) {
    if (mpart[i] < 0 || mpart[i] >= nparts) {
      in_range = false;
      break;
    }
    if (!used[mpart[i]]) {
      used[mpart[i]] = true;
      n_used++;
    }
  }
  free(used);
  if (!in_range)
    return METIS_ERROR;
  *complete = n_used == nparts;
  return METIS_OK;
}

/* The weight of the collected edges between parts. */
static long long cut_weight(const csr *g, const idx_t *mpart) {
  long long c = 0;
  for (size_t k = 0; k < g->m; k++)
    c += mpart[g->e[k].u] != mpart[g->e[k].v] ? g->e[k].w : 0;
  return c;
}

/* Up to this many parts recursive bisection runs beside k-way (METIS's manual recommends it for
 * few parts, and on small graphs it often cuts less). */
#define RECURSIVE_ALSO_UP_TO 8

/* The METIS answer for 2 <= nparts < n into mpart: k-way; recursive bisection as well when
 * nparts is small or k-way fails or leaves a part empty; of the answers that fill every part
 * (or, when none does, of those METIS returned) the one of smaller cut, k-way on a tie. */
static int partition_metis(csr *g, idx_t nparts, const ng_partition_params *p, idx_t *mpart,
                           ng_error *err) {
  idx_t options[METIS_NOPTIONS];
  METIS_SetDefaultOptions(options);
  options[METIS_OPTION_NUMBERING] = 0;
  options[METIS_OPTION_SEED] = (idx_t)p->seed;
  options[METIS_OPTION_UFACTOR] = (idx_t)lround((p->imbalance - 1.0) * 1000.0);
  bool kway_complete;
  int rc_kway = run_metis(g, nparts, options, false, mpart, &kway_complete);
  if (rc_kway == METIS_ERROR_MEMORY)
    return ng_error_set(err, NG_ENOMEM, "", "METIS ran out of memory");
  bool kway_ok = rc_kway == METIS_OK;
  if (kway_ok && kway_complete && nparts > RECURSIVE_ALSO_UP_TO)
    return NG_OK;
  idx_t *rec = ng_calloc((size_t)g->n, sizeof *rec);
  if (!rec)
    return ng_error_set(err, NG_ENOMEM, "", "out of memory for %ld vertices", (long)g->n);
  bool rec_complete;
  int rc_rec = run_metis(g, nparts, options, true, rec, &rec_complete);
  int rc = NG_OK;
  if (rc_rec == METIS_ERROR_MEMORY) {
    rc = ng_error_set(err, NG_ENOMEM, "", "METIS ran out of memory");
  } else if (!kway_ok && rc_rec != METIS_OK) {
    rc = ng_error_set(err, NG_ENUMERIC, "", "METIS failed: k-way returned %d, recursive %d",
                      rc_kway, rc_rec);
  } else if (rc_rec == METIS_OK) {
    bool take = !kway_ok || (rec_complete && !kway_complete) ||
                (rec_complete == kway_complete && cut_weight(g, rec) < cut_weight(g, mpart));
    if (take)
      memcpy(mpart, rec, (size_t)g->n * sizeof *rec);
  }
  free(rec);
  return rc;
}

int ng_partition_graph(size_t n, const size_t *edges, size_t n_edges, const long *weights,
                       size_t n_parts, const ng_partition_params *params, size_t *part,
                       long long *cut, ng_error *err) {
  ng_partition_params defaults;
  ng_partition_params_init(&defaults);
  const ng_partition_params *p = params ? params : &defaults;
  if (n_parts == 0 || n_parts > n)
    return ng_error_set(err, NG_EINVAL, "/parts",
                        "%zu parts for %zu vertices: at least 1, at "
                        "most one a vertex",
                        n_parts, n);
  if (!(p->imbalance >= 1.001 && p->imbalance <= 2.0))
    return ng_error_set(err, NG_EINVAL, "/imbalance", "imbalance %g is outside [1.001, 2]",
                        p->imbalance);
  if (n > (size_t)IDX_MAX)
    return ng_error_set(err, NG_ETOOBIG, "", "%zu vertices exceed METIS's %lld", n,
                        (long long)IDX_MAX);
  csr g = {(idx_t)n, NULL, 0, NULL, NULL, NULL};
  idx_t *mpart = NULL;
  int rc = collect_edges(&g, edges, n_edges, weights, err);
  if (rc)
    goto done;
  mpart = ng_calloc(n, sizeof *mpart);
  if (!mpart) {
    rc = ng_error_set(err, NG_ENOMEM, "", "out of memory for %zu vertices", n);
    goto done;
  }
  if (n_parts == 1 || n_parts == n) {
    for (size_t i = 0; i < n; i++)
      mpart[i] = n_parts == 1 ? 0 : (idx_t)i;
  } else if ((rc = build_csr(&g, err)) ||
             (rc = partition_metis(&g, (idx_t)n_parts, p, mpart, err))) {
    goto done;
  }
  for (size_t i = 0; i < n; i++)
    part[i] = (size_t)mpart[i];
  if (cut)
    *cut = cut_weight(&g, mpart);
done:
  free(mpart);
  csr_free(&g);
  return rc;
}
