/* error.h: nashgrid's error codes and the ng_error that carries code, JSON pointer and message. */
#ifndef NG_ERROR_H
#define NG_ERROR_H

#include <stddef.h>

/* Error codes are negative; NG_OK is zero. ng_strerror() names each. */
enum {
  NG_OK = 0,
  NG_EINVAL = -1,      /* invalid input: a size, a number, a name */
  NG_ENOMEM = -2,      /* allocation failed or a size would overflow */
  NG_ESINGULAR = -3,   /* a matrix that must be invertible is (numerically) singular */
  NG_ETOOBIG = -4,     /* the problem exceeds a configured limit */
  NG_ENUMERIC = -5,    /* a numerical method failed (LAPACK, GLPK, no convergence) */
  NG_ETIMEOUT = -6,    /* the deadline passed before an answer was found */
  NG_ENOTFOUND = -7,   /* an unknown name or id */
  NG_EUNSUPPORTED = -8 /* a valid request this method cannot answer */
};

#define NG_POINTER_MAX 256
#define NG_MESSAGE_MAX 512

/* An error report. The pointer is a JSON pointer (RFC 6901) relative to the object the failing
 * function was given ("/A/2/3" for a descriptor's A entry), empty when no field is to blame. */
typedef struct ng_error {
  int code;
  char pointer[NG_POINTER_MAX];
  long line; /* 1-based line of a text input (a network file) to blame; 0 when none */
  char message[NG_MESSAGE_MAX];
} ng_error;

/* Clears an error to NG_OK. */
void ng_error_init(ng_error *err);

/* Sets code, pointer (may be NULL) and printf-style message, unless an error is already set: the
 * first error wins. err may be NULL. Returns code, so `return ng_error_set(...)` reads well. */
int ng_error_set(ng_error *err, int code, const char *pointer, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 4, 5)))
#endif
    ;

/* As ng_error_set, and records the 1-based line of a text input that is to blame (readers of
 * network files: the pointer then names the file's member of the request, "" in core/io). */
int ng_error_set_line(ng_error *err, int code, const char *pointer, long line, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 5, 6)))
#endif
    ;

/* Prepends prefix to the pointer of a set error ("/network/descriptor" + "/A/2/3"). */
void ng_error_prefix(ng_error *err, const char *prefix);

/* A short constant name for an error code ("invalid input"). */
const char *ng_strerror(int code);

#endif
