/* flow.h: scanners of the two byte streams the front door relays (door.h) between a client and
 * libmicrohttpd: the chunked body of a request as the client sends it (RFC 9112 §7.1), and the
 * answers libmicrohttpd sends back (RFC 9112 §4-§7). With them the door knows where each request
 * ends, so that it judges every head of a kept-alive connection itself, and how many of the
 * requests it passed on have had their final answer, so that a refusal it writes follows them.
 *
 * Both are pure state machines: no allocation, no I/O, constant memory, and any split of the same
 * bytes into successive calls gives the same result. */
#ifndef NG_SERVER_FLOW_H
#define NG_SERVER_FLOW_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

/* What a scan found. */
enum {
  NG_FLOW_MORE = -1, /* every byte given belongs to the body, which goes on */
  NG_FLOW_END = 0    /* the body ended; anything else is the status to answer (400) */
};

/* The largest chunk-size line (size, extensions and CRLF) and trailer section (every trailer
 * field line and the final empty line) accepted in a request; more is a 400. */
#define NG_CHUNK_LINE_MAX ((size_t)4096)
#define NG_TRAILER_MAX ((size_t)16384)

/* A chunked request body. Accepted, and so passed on to libmicrohttpd, is only what libmicrohttpd
 * 0.9.75 reads the same way: each chunk-size line is 1 to 15 HEXDIG, then optionally ';' and
 * extension bytes (visible ASCII, space, tab), then CRLF; each chunk's data is followed by
 * exactly CRLF; the last chunk (size 0) is followed by trailer field lines (as head.h judges a
 * field line: a token, ':', a value without control bytes other than tab), each ending CRLF, and
 * an empty line CRLF. Anything else is refused with a detail saying what was expected. */
typedef struct ng_chunks {
  int state;        /* private */
  uint64_t left;    /* private: the chunk size as its digits come, then its data bytes left */
  size_t line;      /* private: bytes of the current chunk-size or trailer line */
  size_t digits;    /* private: hex digits of the current chunk size */
  size_t trailer;   /* private: bytes of the trailer section so far */
  size_t held;      /* see ng_chunks_held */
  char detail[160]; /* the reason of a refusal, one line */
} ng_chunks;

void ng_chunks_init(ng_chunks *c);

/* Scans the next len bytes of a chunked body (buf need not be NUL-terminated). Sets *used to the
 * number of bytes scanned and returns:
 *   NG_FLOW_MORE: *used == len, all of them the body's, which goes on;
 *   NG_FLOW_END: the body ended after *used <= len bytes (the rest is the next request's);
 *   400: the body is malformed; c->detail says how (for example "a chunk's data must be followed
 *        by CRLF", "the chunk size 'xyz' is not hexadecimal", "a chunk-size line is longer than
 *        4096 bytes"). *used is then meaningless, and further calls keep returning 400.
 * Reads at most len bytes. */
int ng_chunks_scan(ng_chunks *c, const char *buf, size_t len, size_t *used);

/* How many of the bytes scanned so far, counted back from the last one scanned, belong to an
 * element that is not complete yet (a chunk-size line, the CRLF after a chunk's data, a trailer
 * line): the door holds those back until the element is complete and sound. Chunk data is never
 * held. At most max(NG_CHUNK_LINE_MAX, NG_TRAILER_MAX). 0 after NG_FLOW_END. */
size_t ng_chunks_held(const ng_chunks *c);

/* The most requests passed on whose final answers have not all been seen. */
#define NG_REPLIES_MAX 64

/* The answers on one connection, as libmicrohttpd writes them: a status line and header fields up
 * to an empty line, then a body framed by Transfer-Encoding: chunked (its chunks and trailers), by
 * Content-Length, or, with neither, by the close of the connection. Answers to HEAD, and 1xx, 204
 * and 304 answers, have no body; a 1xx answer (100 Continue) is interim: the final answer of the
 * same request follows it. Answers are matched to requests in order. */
typedef struct ng_replies {
  unsigned long done; /* final answers whose last byte has been scanned */
  bool broken;        /* bytes that are no HTTP/1.1 answer were seen; the rest is ignored */
  /* private: */
  uint64_t heads;   /* bit i: the i-th pending request (oldest is bit 0) was HEAD */
  unsigned pending; /* requests passed on, not yet answered */
  int state;
  int status;
  uint64_t left;
  bool chunked, has_length, line_over;
  size_t line;
  char text[256]; /* the current line of a head or chunk size, cut */
} ng_replies;

void ng_replies_init(ng_replies *r);

/* A request was passed on; head says its method is HEAD. Returns false (nothing changed) when
 * NG_REPLIES_MAX are already pending. */
bool ng_replies_expect(ng_replies *r, bool head);

/* How many requests passed on have not had their final answer. */
unsigned ng_replies_pending(const ng_replies *r);

/* Whether an answer has begun (a byte of its status line scanned) and not ended. */
bool ng_replies_busy(const ng_replies *r);

/* Scans the next len bytes of answers; every byte is taken. Each final answer that ends
 * increments r->done and retires the oldest pending request; an answer with no request pending
 * (the daemon's own answer to a body that came too slowly, say) counts as the answer to a request
 * that was not HEAD. A status line that is not "HTTP/1.x NNN ...", a head line over 256 bytes
 * that names Content-Length or Transfer-Encoding, a Content-Length that is not digits, or a
 * malformed chunk size sets r->broken, after which nothing more is counted. */
void ng_replies_scan(ng_replies *r, const char *buf, size_t len);

/* The connection closed after the bytes scanned: an answer framed by the close ends (counted);
 * one cut short does not. */
void ng_replies_close(ng_replies *r);

/* The value of a hexadecimal digit (either case), or -1. */
int ng_flow_hex(unsigned char c);

#endif
