/* alloc.h: allocation with the size arithmetic checked, one helper for all of nashgrid. */
#ifndef NG_ALLOC_H
#define NG_ALLOC_H

#include <stdbool.h>
#include <stddef.h>

/* *out = a * b; false (and *out untouched) when the product overflows size_t. */
bool ng_size_mul(size_t a, size_t b, size_t *out);

/* *out = a * b * c (a count of elements times their size, say); false (and *out untouched) when
 * the product overflows size_t. */
bool ng_size_mul3(size_t a, size_t b, size_t c, size_t *out);

/* *out = a + b; false (and *out untouched) when the sum overflows size_t. */
bool ng_size_add(size_t a, size_t b, size_t *out);

/* Zeroed storage for count elements of size bytes; never NULL for a zero count (one element is
 * allocated instead, so callers need no special case), NULL when count * size overflows or the
 * allocation fails. Free with free(). */
void *ng_calloc(size_t count, size_t size);

/* ng_calloc for a rows x cols matrix (or any two-factor count) of size-byte elements: NULL when
 * rows * cols * size overflows or the allocation fails, one element for a zero count. */
void *ng_calloc2(size_t rows, size_t cols, size_t size);

#endif
