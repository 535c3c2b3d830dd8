/* text.h: what every reader of network files shares: warnings with their line, and strict
 * number parsing of tokens that are not NUL-terminated. */
#ifndef NG_IO_TEXT_H
#define NG_IO_TEXT_H

#include <stdbool.h>
#include <stddef.h>

#define NG_IO_WARNING_MAX 256

/* A remark on an input that did not stop the reading (an unknown table ignored, a default
 * taken), with the 1-based line it concerns (0: the file as a whole). */
typedef struct ng_io_warning {
  long line;
  char message[NG_IO_WARNING_MAX];
} ng_io_warning;

/* A growing list of warnings; zero-initialise, free with ng_io_warnings_free. */
typedef struct ng_io_warnings {
  ng_io_warning *items;
  size_t n, cap;
} ng_io_warnings;

/* Appends a printf-style warning. Returns false when out of memory (the warning is lost; the
 * list stays valid). At most NG_IO_WARNINGS_KEPT are kept: later ones are counted in `dropped`
 * of the last entry's message instead, so hostile input cannot grow the list without bound. */
bool ng_io_warn(ng_io_warnings *w, long line, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 3, 4)))
#endif
    ;

#define NG_IO_WARNINGS_KEPT 1000

void ng_io_warnings_free(ng_io_warnings *w);

/* Parses the whole token s[0..len) as a finite decimal number (strtod syntax without hex,
 * infinities or NaN; leading and trailing blanks are not accepted). False when it is not one. */
bool ng_io_parse_double(const char *s, size_t len, double *out);

/* Parses the whole token as a decimal integer in [LONG_MIN, LONG_MAX] (an optional sign and
 * digits; "3.0" is accepted as 3 since MATPOWER writes integers as reals, "3.5" is not). */
bool ng_io_parse_long(const char *s, size_t len, long *out);

#endif
