/* text.c: warnings and strict number parsing for the readers of network files. */
#include "io/text.h"

#include <errno.h>
#include <limits.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

bool ng_io_warn(ng_io_warnings *w, long line, const char *fmt, ...) {
  if (w->n >= NG_IO_WARNINGS_KEPT) {
    snprintf(w->items[w->n - 1].message, NG_IO_WARNING_MAX,
             "further warnings were dropped (more than %d)", NG_IO_WARNINGS_KEPT - 1);
    w->items[w->n - 1].line = 0;
    return true;
  }
  if (w->n == w->cap) {
    size_t cap = w->cap ? 2 * w->cap : 16;
    ng_io_warning *items = realloc(w->items, cap * sizeof *items);
    if (!items)
      return false;
    w->items = items;
    w->cap = cap;
  }
  ng_io_warning *it = &w->items[w->n++];
  it->line = line;
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(it->message, sizeof it->message, fmt, ap);
  va_end(ap);
  return true;
}

void ng_io_warnings_free(ng_io_warnings *w) {
  free(w->items);
  memset(w, 0, sizeof *w);
}

/* Copies a token of at most 63 characters into buf, NUL-terminated; false when longer or empty
 * (no finite double needs more digits to be read to the nearest value in practice: longer
 * tokens are refused rather than truncated). */
static bool copy_token(const char *s, size_t len, char *buf, size_t size) {
  if (len == 0 || len >= size)
    return false;
  memcpy(buf, s, len);
  buf[len] = '\0';
  return true;
}

bool ng_io_parse_double(const char *s, size_t len, double *out) {
  char buf[64];
  if (!copy_token(s, len, buf, sizeof buf))
    return false;
  for (size_t i = 0; i < len; i++) {
    char c = buf[i];
    if (!((c >= '0' && c <= '9') || c == '.' || c == '-' || c == '+' || c == 'e' || c == 'E'))
      return false;
  }
  char *end;
  errno = 0;
  double v = strtod(buf, &end);
  if (end != buf + len || !isfinite(v) || (errno == ERANGE && fabs(v) > 1.0))
    return false;
  *out = v;
  return true;
}

bool ng_io_parse_long(const char *s, size_t len, long *out) {
  double v;
  if (!ng_io_parse_double(s, len, &v) || v != floor(v) || v < (double)LONG_MIN ||
      v >= (double)LONG_MAX)
    return false;
  *out = (long)v;
  return true;
}
