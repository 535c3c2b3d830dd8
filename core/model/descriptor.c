/* descriptor.c: allocation and copying of the descriptor model. */
#include "model/descriptor.h"

#include <stdlib.h>
#include <string.h>

#include "base/alloc.h"

int ng_descriptor_alloc(ng_descriptor *d, size_t n, size_t n_subsystems, ng_error *err) {
  memset(d, 0, sizeof *d);
  size_t bytes;
  if (n == 0 || !ng_size_mul3(n, n, sizeof(double), &bytes))
    return ng_error_set(err, n == 0 ? NG_EINVAL : NG_ENOMEM, "", "a model of %zu states", n);
  d->states = ng_calloc(n, sizeof *d->states);
  d->subsystems = ng_calloc(n_subsystems, sizeof *d->subsystems);
  d->E = ng_calloc(n, sizeof *d->E);
  d->A = ng_calloc2(n, n, sizeof *d->A);
  if (!d->states || !d->subsystems || !d->E || !d->A) {
    ng_descriptor_free(d);
    return ng_error_set(err, NG_ENOMEM, "", "out of memory for a model of %zu states", n);
  }
  d->n = n;
  d->n_subsystems = n_subsystems;
  return NG_OK;
}

void ng_descriptor_free(ng_descriptor *d) {
  if (!d)
    return;
  free(d->states);
  free(d->subsystems);
  free(d->E);
  free(d->A);
  memset(d, 0, sizeof *d);
}

int ng_descriptor_copy(ng_descriptor *dst, const ng_descriptor *src, ng_error *err) {
  int rc = ng_descriptor_alloc(dst, src->n, src->n_subsystems, err);
  if (rc != NG_OK)
    return rc;
  memcpy(dst->states, src->states, src->n * sizeof *src->states);
  memcpy(dst->subsystems, src->subsystems, src->n_subsystems * sizeof *src->subsystems);
  memcpy(dst->E, src->E, src->n * sizeof *src->E);
  memcpy(dst->A, src->A, src->n * src->n * sizeof *src->A);
  return NG_OK;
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
