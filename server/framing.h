/* framing.h: the message framing of a request's head (RFC 9112 §6): its Content-Length,
 * Transfer-Encoding and Host fields, checked before any of the body is read, so that a request
 * whose length two parsers could read differently is refused rather than guessed at. */
#ifndef NG_SERVER_FRAMING_H
#define NG_SERVER_FRAMING_H

#include <stdbool.h>
#include <stddef.h>

/* What the framing fields of one request say, gathered one field at a time. */
typedef struct ng_framing {
  size_t content_lengths;    /* Content-Length fields */
  size_t transfer_encodings; /* Transfer-Encoding fields */
  size_t hosts;              /* Host fields */
  size_t codings;            /* transfer codings named over every Transfer-Encoding field */
  bool chunked_last;         /* the last transfer coding named is "chunked" */
  bool chunked_early;        /* "chunked" is named before another coding */
  char shown[48];            /* the Transfer-Encoding value as given: printable ASCII, cut */
} ng_framing;

/* Starts with no field seen. */
void ng_framing_init(ng_framing *f);

/* Adds one header field (name compared without regard to case; other fields are ignored). The
 * strings are not kept. */
void ng_framing_add(ng_framing *f, const char *name, const char *value);

/* Judges the head of a request of HTTP version http11 (1.1, else 1.0). Returns 0 when the
 * framing is sound, else the status to answer before closing the connection, with a one-line
 * reason in detail (size bytes, NUL-terminated): 400 for a repeated Content-Length, a length
 * together with a transfer coding, chunked not last or repeated, a transfer coding in HTTP/1.0,
 * no Host in HTTP/1.1 or more than one Host; 501 for a transfer coding other than chunked. */
int ng_framing_check(const ng_framing *f, bool http11, char *detail, size_t size);

/* ng_framing_check without the Host rules: only what decides where the body ends. */
int ng_framing_check_length(const ng_framing *f, bool http11, char *detail, size_t size);

#endif
