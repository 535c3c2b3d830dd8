/* error.c: the first-error-wins error report shared by every nashgrid module. */
#include "base/error.h"

#include <stdarg.h>
#include <stdio.h>
#include <string.h>

void ng_error_init(ng_error *err) {
  if (!err)
    return;
  err->code = NG_OK;
  err->base = NG_BASE_INPUT;
  err->pointer[0] = '\0';
  err->line = 0;
  err->message[0] = '\0';
}

/* Fills an unset err; the first error wins. */
#if defined(__GNUC__)
__attribute__((format(printf, 6, 0)))
#endif
static void
set_v(ng_error *err, int code, ng_error_base base, const char *pointer, long line, const char *fmt,
      va_list ap) {
  if (!err || err->code != NG_OK)
    return;
  err->code = code;
  err->base = base;
  snprintf(err->pointer, sizeof err->pointer, "%s", pointer ? pointer : "");
  err->line = line;
  vsnprintf(err->message, sizeof err->message, fmt, ap);
}

int ng_error_set(ng_error *err, int code, const char *pointer, const char *fmt, ...) {
  va_list ap;
  va_start(ap, fmt);
  set_v(err, code, NG_BASE_INPUT, pointer, 0, fmt, ap);
  va_end(ap);
  return code;
}

int ng_error_set_at(ng_error *err, int code, ng_error_base base, const char *pointer,
                    const char *fmt, ...) {
  va_list ap;
  va_start(ap, fmt);
  set_v(err, code, base, pointer, 0, fmt, ap);
  va_end(ap);
  return code;
}

int ng_error_timeout(ng_error *err, const char *fmt, ...) {
  va_list ap;
  va_start(ap, fmt);
  set_v(err, NG_ETIMEOUT, NG_BASE_DEADLINE, "", 0, fmt, ap);
  va_end(ap);
  return NG_ETIMEOUT;
}

int ng_error_set_line(ng_error *err, int code, const char *pointer, long line, const char *fmt,
                      ...) {
  va_list ap;
  va_start(ap, fmt);
  set_v(err, code, NG_BASE_INPUT, pointer, line, fmt, ap);
  va_end(ap);
  return code;
}

int ng_error_forward(ng_error *err, const ng_error *from, ng_error_base base, const char *pointer) {
  if (err && err->code == NG_OK && err != from) {
    err->code = from->code;
    err->base = base;
    snprintf(err->pointer, sizeof err->pointer, "%s", pointer ? pointer : from->pointer);
    err->line = from->line;
    memcpy(err->message, from->message, sizeof err->message);
  }
  return from->code;
}

int ng_error_copy(ng_error *err, const ng_error *from) {
  return ng_error_forward(err, from, from->base, NULL);
}

void ng_error_prefix(ng_error *err, const char *prefix) {
  if (!err || err->code == NG_OK || !prefix || !*prefix)
    return;
  char joined[NG_POINTER_MAX];
  snprintf(joined, sizeof joined, "%s%s", prefix, err->pointer);
  memcpy(err->pointer, joined, sizeof joined);
}

const char *ng_strerror(int code) {
  switch (code) {
  case NG_OK:
    return "ok";
  case NG_EINVAL:
    return "invalid input";
  case NG_ENOMEM:
    return "out of memory";
  case NG_ESINGULAR:
    return "singular matrix";
  case NG_ETOOBIG:
    return "problem too large";
  case NG_ENUMERIC:
    return "numerical failure";
  case NG_ETIMEOUT:
    return "deadline exceeded";
  case NG_ENOTFOUND:
    return "not found";
  case NG_EUNSUPPORTED:
    return "unsupported";
  default:
    return "unknown error";
  }
}
