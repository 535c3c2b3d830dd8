/* head.h: the judge of each request's head as it arrives, before libmicrohttpd reads it: the
 * request line's form and HTTP version, the target's and the head's size, each field line's form,
 * the syntax of Content-Length and the framing of the body. libmicrohttpd 0.9.75 answers these
 * faults itself (HTML, and twice the header block for a bad Content-Length), so the daemon's front
 * door (door.h) answers them first, as problem+json. */
#ifndef NG_SERVER_HEAD_H
#define NG_SERVER_HEAD_H

#include <stdbool.h>
#include <stddef.h>

/* The largest head (request line and every field line) and target accepted: larger ones answer
 * 431 and 414. */
#define NG_HEAD_MAX_BYTES ((size_t)16384)
#define NG_TARGET_MAX_BYTES ((size_t)8192)

/* What the judge found. */
typedef enum {
  NG_HEAD_INCOMPLETE = -1, /* sound so far: more bytes are needed */
  NG_HEAD_SOUND = 0        /* complete and sound; anything else is the status to answer */
} ng_head_verdict;

typedef struct ng_head {
  bool line_complete; /* the request line is in: method and target are filled */
  char method[16];    /* printable ASCII, cut */
  char target[128];   /* printable ASCII, cut: for the log line and the route label */
  size_t head_len;    /* bytes of the head with its empty line, once complete */
  /* Once complete and sound: how the body is framed (RFC 9112 §6.3). */
  bool http10;               /* the version is HTTP/1.0 */
  bool head_method;          /* the method is HEAD: its answer has no body */
  bool chunked;              /* Transfer-Encoding: chunked (the one coding framing.h accepts) */
  unsigned long long length; /* else the Content-Length, 0 without one */
  char detail[200];          /* the reason of a refusal, one line */
} ng_head;

/* Judges the first len bytes of a connection (buf need not be NUL-terminated; leading empty
 * lines are skipped as RFC 9112 §2.2 allows). Returns NG_HEAD_INCOMPLETE while the head may still
 * be sound, NG_HEAD_SOUND once it is complete and sound, else the status to answer: 400 for a
 * malformed request line, field line (no colon, white space before it, a folded line, a control
 * byte) or Content-Length (not 1*DIGIT), for a framing framing.h refuses (a repeated
 * Content-Length, a length with a transfer coding, chunked not alone), 501 for a transfer coding
 * other than chunked, 413 for a Content-Length past 2^63, 414 for a target
 * over NG_TARGET_MAX_BYTES, 431 for a head over NG_HEAD_MAX_BYTES, 505 for a version other than
 * HTTP/1.x. h is filled in every case (detail when refused). Reads at most len bytes. Host is
 * not judged here: the access handler answers its faults (framing.h). */
int ng_head_judge(const char *buf, size_t len, ng_head *h);

#endif
