/* error.c: the first-error-wins error report shared by every nashgrid module. */
#include "base/error.h"

#include <stdarg.h>
#include <stdio.h>
#include <string.h>

void ng_error_init(ng_error *err) {
  if (!err)
    return;
  err->code = NG_OK;
  err->pointer[0] = '\0';
  err->message[0] = '\0';
}

int ng_error_set(ng_error *err, int code, const char *pointer, const char *fmt, ...) {
  if (!err || err->code != NG_OK)
    return code;
  err->code = code;
  snprintf(err->pointer, sizeof err->pointer, "%s", pointer ? pointer : "");
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(err->message, sizeof err->message, fmt, ap);
  va_end(ap);
  return code;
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
