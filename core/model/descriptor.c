/* descriptor.c: allocation and copying of the descriptor model, and its sparse A. */
#include "model/descriptor.h"

#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "base/alloc.h"

int ng_descriptor_alloc(ng_descriptor *d, size_t n, size_t n_subsystems, ng_error *err) {
  memset(d, 0, sizeof *d);
  if (n == 0 || n == SIZE_MAX)
    return ng_error_set(err, n == 0 ? NG_EINVAL : NG_ENOMEM, "", "a model of %zu states", n);
  d->states = ng_calloc(n, sizeof *d->states);
  d->subsystems = ng_calloc(n_subsystems, sizeof *d->subsystems);
  d->E = ng_calloc(n, sizeof *d->E);
  d->A.rowptr = ng_calloc(n + 1, sizeof *d->A.rowptr);
  d->A.col = ng_calloc(1, sizeof *d->A.col);
  d->A.val = ng_calloc(1, sizeof *d->A.val);
  if (!d->states || !d->subsystems || !d->E || !d->A.rowptr || !d->A.col || !d->A.val) {
    ng_descriptor_free(d);
    return ng_error_set(err, NG_ENOMEM, "", "out of memory for a model of %zu states", n);
  }
  d->n = n;
  d->n_subsystems = n_subsystems;
  return NG_OK;
}

static void sparse_free(ng_sparse *a) {
  free(a->rowptr);
  free(a->col);
  free(a->val);
  memset(a, 0, sizeof *a);
}

void ng_descriptor_free(ng_descriptor *d) {
  if (!d)
    return;
  free(d->states);
  free(d->subsystems);
  free(d->E);
  sparse_free(&d->A);
  memset(d, 0, sizeof *d);
}

int ng_descriptor_copy(ng_descriptor *dst, const ng_descriptor *src, ng_error *err) {
  int rc = ng_descriptor_alloc(dst, src->n, src->n_subsystems, err);
  if (rc != NG_OK)
    return rc;
  memcpy(dst->states, src->states, src->n * sizeof *src->states);
  memcpy(dst->subsystems, src->subsystems, src->n_subsystems * sizeof *src->subsystems);
  memcpy(dst->E, src->E, src->n * sizeof *src->E);
  size_t nnz = src->A.nnz;
  size_t *col = ng_calloc(nnz, sizeof *col);
  double *val = ng_calloc(nnz, sizeof *val);
  if (!col || !val) {
    free(col);
    free(val);
    ng_descriptor_free(dst);
    return ng_error_set(err, NG_ENOMEM, "", "out of memory for a model of %zu states", src->n);
  }
  memcpy(dst->A.rowptr, src->A.rowptr, (src->n + 1) * sizeof *src->A.rowptr);
  memcpy(col, src->A.col, nnz * sizeof *col);
  memcpy(val, src->A.val, nnz * sizeof *val);
  free(dst->A.col);
  free(dst->A.val);
  dst->A.col = col;
  dst->A.val = val;
  dst->A.nnz = nnz;
  return NG_OK;
}

void ng_triplets_init(ng_triplets *t) {
  memset(t, 0, sizeof *t);
}

void ng_triplets_free(ng_triplets *t) {
  free(t->row);
  free(t->col);
  free(t->val);
  memset(t, 0, sizeof *t);
}

void ng_triplets_add(ng_triplets *t, size_t i, size_t j, double v) {
  if (t->failed)
    return;
  if (t->len == t->cap) {
    size_t cap = t->cap ? t->cap : 64, bytes;
    if (!ng_size_mul(cap, 2, &cap) || !ng_size_mul3(cap, 2, sizeof(size_t), &bytes)) {
      t->failed = true;
      return;
    }
    size_t *row = realloc(t->row, cap * sizeof *row);
    if (row)
      t->row = row;
    size_t *col = row ? realloc(t->col, cap * sizeof *col) : NULL;
    if (col)
      t->col = col;
    double *val = col ? realloc(t->val, cap * sizeof *val) : NULL;
    if (!val) {
      t->failed = true;
      return;
    }
    t->val = val;
    t->cap = cap;
  }
  t->row[t->len] = i;
  t->col[t->len] = j;
  t->val[t->len] = v;
  t->len++;
}

int ng_descriptor_set_A(ng_descriptor *d, const ng_triplets *t, ng_error *err) {
  size_t n = d->n, len = t->len;
  if (t->failed)
    return ng_error_set(err, NG_ENOMEM, "", "out of memory for the entries of A");
  for (size_t k = 0; k < len; k++)
    if (t->row[k] >= n || t->col[k] >= n)
      return ng_error_set(err, NG_EINVAL, "/A", "entry (%zu, %zu) of A is outside the %zu states",
                          t->row[k], t->col[k], n);
  /* Two stable counting passes: by column into perm, then by row into order. */
  size_t *cnt = ng_calloc(n + 1, sizeof *cnt);
  size_t *perm = ng_calloc(len, sizeof *perm), *order = ng_calloc(len, sizeof *order);
  size_t *rowptr = ng_calloc(n + 1, sizeof *rowptr);
  size_t *col = ng_calloc(len, sizeof *col);
  double *val = ng_calloc(len, sizeof *val);
  int rc = NG_OK;
  if (!cnt || !perm || !order || !rowptr || !col || !val) {
    rc = ng_error_set(err, NG_ENOMEM, "", "out of memory for the entries of A");
    goto done;
  }
  for (size_t k = 0; k < len; k++)
    cnt[t->col[k] + 1]++;
  for (size_t j = 0; j < n; j++)
    cnt[j + 1] += cnt[j];
  for (size_t k = 0; k < len; k++)
    perm[cnt[t->col[k]]++] = k;
  memset(cnt, 0, (n + 1) * sizeof *cnt);
  for (size_t k = 0; k < len; k++)
    cnt[t->row[k] + 1]++;
  for (size_t i = 0; i < n; i++)
    cnt[i + 1] += cnt[i];
  for (size_t q = 0; q < len; q++) {
    size_t k = perm[q];
    order[cnt[t->row[k]]++] = k;
  }
  /* order lists the entries by row, then column, then insertion: sum the runs */
  size_t nnz = 0, q = 0;
  for (size_t i = 0; i < n; i++) {
    rowptr[i] = nnz;
    while (q < len && t->row[order[q]] == i) {
      size_t j = t->col[order[q]];
      double s = 0.0;
      for (; q < len && t->row[order[q]] == i && t->col[order[q]] == j; q++)
        s += t->val[order[q]];
      if (s != 0.0 || isnan(s)) {
        col[nnz] = j;
        val[nnz++] = s;
      }
    }
  }
  rowptr[n] = nnz;
  free(d->A.rowptr);
  free(d->A.col);
  free(d->A.val);
  d->A.rowptr = rowptr;
  d->A.col = col;
  d->A.val = val;
  d->A.nnz = nnz;
  rowptr = NULL;
  col = NULL;
  val = NULL;
done:
  free(cnt);
  free(perm);
  free(order);
  free(rowptr);
  free(col);
  free(val);
  return rc;
}

int ng_descriptor_set_A_dense(ng_descriptor *d, const double *A, ng_error *err) {
  ng_triplets t;
  ng_triplets_init(&t);
  for (size_t i = 0; i < d->n; i++)
    for (size_t j = 0; j < d->n; j++)
      if (A[i * d->n + j] != 0.0)
        ng_triplets_add(&t, i, j, A[i * d->n + j]);
  int rc = ng_descriptor_set_A(d, &t, err);
  ng_triplets_free(&t);
  return rc;
}

int ng_descriptor_reserve_A(ng_descriptor *d, size_t cap, ng_error *err) {
  size_t *col = ng_calloc(cap, sizeof *col);
  double *val = ng_calloc(cap, sizeof *val);
  if (!col || !val) {
    free(col);
    free(val);
    return ng_error_set(err, NG_ENOMEM, "", "out of memory for %zu entries of A", cap);
  }
  free(d->A.col);
  free(d->A.val);
  d->A.col = col;
  d->A.val = val;
  d->A.nnz = 0;
  d->A.cap = cap;
  memset(d->A.rowptr, 0, (d->n + 1) * sizeof *d->A.rowptr);
  return NG_OK;
}

void ng_descriptor_push_A(ng_descriptor *d, size_t i, size_t j, double v) {
  if (d->A.nnz >= d->A.cap || i >= d->n)
    return;
  d->A.col[d->A.nnz] = j;
  d->A.val[d->A.nnz++] = v;
  d->A.rowptr[i + 1] = d->A.nnz;
}

void ng_descriptor_finish_A(ng_descriptor *d) {
  for (size_t i = 0; i < d->n; i++)
    if (d->A.rowptr[i + 1] < d->A.rowptr[i])
      d->A.rowptr[i + 1] = d->A.rowptr[i];
  d->A.cap = 0;
}

double ng_descriptor_A_at(const ng_descriptor *d, size_t i, size_t j) {
  size_t lo = d->A.rowptr[i], hi = d->A.rowptr[i + 1];
  while (lo < hi) {
    size_t mid = lo + (hi - lo) / 2;
    if (d->A.col[mid] == j)
      return d->A.val[mid];
    if (d->A.col[mid] < j)
      lo = mid + 1;
    else
      hi = mid;
  }
  return 0.0;
}

const char *ng_infra_name(ng_infra infra) {
  switch (infra) {
  case NG_INFRA_POWER:
    return "power";
  case NG_INFRA_GAS:
    return "gas";
  case NG_INFRA_WATER:
    return "water";
  }
  return "unknown";
}
