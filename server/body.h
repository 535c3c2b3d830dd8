/* body.h: a request body read as it streams in: its Content-Encoding, the size limit on the bytes
 * received and on the bytes decoded, and gzip/deflate decoding (zlib). */
#ifndef NG_SERVER_BODY_H
#define NG_SERVER_BODY_H

#include <stdbool.h>
#include <stddef.h>

/* The Accept-Encoding value an answer to an unsupported coding carries (RFC 9110 §15.5.16). */
#define NG_BODY_ACCEPT_ENCODING "gzip, deflate"

/* The content codings a request body may carry (RFC 9110 §8.4.1). */
typedef enum {
  NG_CODING_IDENTITY, /* none, or only "identity" */
  NG_CODING_GZIP,     /* "gzip" or "x-gzip": RFC 1952, one or more members */
  NG_CODING_DEFLATE,  /* "deflate": the zlib format of RFC 1950 (not a raw deflate stream) */
  NG_CODING_UNSUPPORTED
} ng_coding;

/* What the Content-Encoding fields of a request name, gathered one field value at a time (a
 * request may repeat the field; its values form one comma-separated list, RFC 9110 §5.3). */
typedef struct ng_body_coding {
  size_t count;     /* codings named, "identity" not counted */
  ng_coding first;  /* the first coding named; NG_CODING_IDENTITY while count is 0 */
  char shown[40];   /* the first unsupported coding as given: printable ASCII, cut to fit */
  bool unsupported; /* some coding named is neither gzip, x-gzip, deflate nor identity */
} ng_body_coding;

/* Starts an empty list: no coding, the body taken as it is. */
void ng_body_coding_init(ng_body_coding *c);

/* Adds the codings of one Content-Encoding field value (a comma-separated list, names compared
 * without regard to case, empty elements skipped). value is not kept. */
void ng_body_coding_add(ng_body_coding *c, const char *value);

/* The one coding to undo: NG_CODING_IDENTITY, GZIP or DEFLATE; NG_CODING_UNSUPPORTED when a
 * coding is unknown or more than one is named (this server undoes at most one). */
ng_coding ng_body_coding_result(const ng_body_coding *c);

/* The detail of the 415 answering an unsupported result, into buf (size bytes, NUL-terminated,
 * printable ASCII). */
void ng_body_coding_detail(const ng_body_coding *c, char *buf, size_t size);

/* Where a body stands; the first refusal stays. */
typedef enum {
  NG_BODY_OK,        /* read so far, within the limit */
  NG_BODY_TOO_LARGE, /* more than limit bytes received or decoded: answer 413 */
  NG_BODY_CORRUPT,   /* not a valid stream of its coding, or truncated: answer 400 */
  NG_BODY_NO_MEMORY  /* an allocation failed: drop the connection */
} ng_body_status;

/* A body being read. Callers read data, len, received, status and detail; the rest is the
 * reader's. A zeroed ng_body may be freed. */
typedef struct ng_body {
  char *data;      /* the decoded bytes so far, NUL-terminated; NULL while empty or refused */
  size_t len;      /* decoded bytes in data */
  size_t received; /* bytes received as sent (compressed), those after a refusal included */
  ng_body_status status;
  char detail[160]; /* the reason of a refusal, for the problem's detail; "" while NG_BODY_OK */
  /* The reader's. */
  size_t limit, cap;
  ng_coding coding;
  struct z_stream_s *z; /* the inflater while decoding; NULL for identity or once done */
  bool ended;           /* the compressed stream (the last gzip member) is complete */
} ng_body;

/* Prepares b to read a body in coding (identity, gzip or deflate) of at most limit bytes, both as
 * received and decoded. Returns false when coding is unsupported or the inflater cannot be
 * allocated (b can then still be freed). */
bool ng_body_init(ng_body *b, ng_coding coding, size_t limit);

/* Takes the next n bytes as received and decodes them into data. Decoding stops at the first
 * refusal: the decoded bytes and the inflater are freed at once (a body that decompresses past
 * the limit is not inflated further), and later bytes are only counted in received. Returns the
 * status after these bytes. */
ng_body_status ng_body_append(ng_body *b, const char *bytes, size_t n);

/* Ends the body once the request has been received: a compressed stream that has not reached its
 * end is refused as truncated (NG_BODY_CORRUPT). Frees the inflater; returns the final status. */
ng_body_status ng_body_finish(ng_body *b);

/* Frees the decoded bytes and the inflater; b is zeroed. */
void ng_body_free(ng_body *b);

#endif
