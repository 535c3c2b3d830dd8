/* ids.c: sorted (id, index) pairs with binary search. */
#include "io/ids.h"

#include <stdint.h>
#include <stdlib.h>

static int cmp_id(const void *a, const void *b) {
  const ng_io_id *x = a, *y = b;
  if (x->id != y->id)
    return (x->id > y->id) - (x->id < y->id);
  return (x->index > y->index) - (x->index < y->index);
}

void ng_io_ids_sort(ng_io_id *ids, size_t n) {
  if (n > 1)
    qsort(ids, n, sizeof *ids, cmp_id);
}

size_t ng_io_ids_repeat(const ng_io_id *ids, size_t n) {
  for (size_t k = 1; k < n; k++)
    if (ids[k].id == ids[k - 1].id)
      return k;
  return SIZE_MAX;
}

size_t ng_io_ids_find(const ng_io_id *ids, size_t n, long id) {
  size_t lo = 0, hi = n;
  while (lo < hi) {
    size_t mid = lo + (hi - lo) / 2;
    if (ids[mid].id == id)
      return ids[mid].index;
    if (ids[mid].id < id)
      lo = mid + 1;
    else
      hi = mid;
  }
  return SIZE_MAX;
}
