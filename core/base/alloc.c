/* alloc.c: allocation with the size arithmetic checked. */
#include "base/alloc.h"

#include <stdint.h>
#include <stdlib.h>

bool ng_size_mul(size_t a, size_t b, size_t *out) {
  if (a != 0 && b > SIZE_MAX / a)
    return false;
  *out = a * b;
  return true;
}

bool ng_size_mul3(size_t a, size_t b, size_t c, size_t *out) {
  size_t ab;
  return ng_size_mul(a, b, &ab) && ng_size_mul(ab, c, out);
}

bool ng_size_add(size_t a, size_t b, size_t *out) {
  if (b > SIZE_MAX - a)
    return false;
  *out = a + b;
  return true;
}

void *ng_calloc(size_t count, size_t size) {
  size_t bytes;
  if (!ng_size_mul(count, size, &bytes))
    return NULL;
  return calloc(count ? count : 1, size ? size : 1);
}

void *ng_calloc2(size_t rows, size_t cols, size_t size) {
  size_t count;
  if (!ng_size_mul(rows, cols, &count))
    return NULL;
  return ng_calloc(count, size);
}
