/* send.c: answers through a reader callback, counted and bounded (send.h). */
#include "send.h"

#include <stdatomic.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "base/alloc.h"

/* Bytes libmicrohttpd asks for per call: its write buffer takes them from here. */
#define BLOCK_BYTES ((size_t)32 << 10)

static size_t limit = SIZE_MAX;
static atomic_size_t held;
static atomic_ulong slow_readers;

void ng_send_init(size_t limit_bytes) {
  limit = limit_bytes;
  atomic_store(&held, 0);
}

size_t ng_send_in_flight(void) {
  return atomic_load(&held);
}

/* Takes n bytes of the bound; false (nothing taken) when they do not fit. */
static bool take(size_t n) {
  size_t now = atomic_load(&held);
  do {
    if (n > limit || now > limit - n)
      return false;
  } while (!atomic_compare_exchange_weak(&held, &now, now + n));
  return true;
}

typedef struct answer {
  char *buf; /* a buffered answer, or NULL */
  size_t len;
  ng_api_stream *stream; /* a streamed one, or NULL */
  size_t held;           /* bytes taken of the bound */
  ng_guard *guard;
  ng_guard_conn *conn;
} answer;

static ssize_t read_answer(void *cls, uint64_t pos, char *out, size_t max) {
  answer *a = cls;
  size_t n;
  if (a->stream) {
    n = ng_api_stream_read(a->stream, out, max);
    if (n == 0)
      return MHD_CONTENT_READER_END_OF_STREAM;
  } else {
    if (pos >= a->len)
      return MHD_CONTENT_READER_END_OF_STREAM;
    n = a->len - (size_t)pos < max ? a->len - (size_t)pos : max;
    memcpy(out, a->buf + pos, n);
  }
  if (a->conn)
    ng_guard_body(a->guard, a->conn, n);
  return (ssize_t)n;
}

static void free_answer(void *cls) {
  answer *a = cls;
  free(a->buf);
  ng_api_stream_free(a->stream);
  atomic_fetch_sub(&held, a->held);
  free(a);
}

static struct MHD_Response *make(answer *a, uint64_t size, bool *over) {
  *over = false;
  if (!take(a->held)) {
    *over = true;
    a->held = 0;
    free_answer(a);
    return NULL;
  }
  struct MHD_Response *r =
      MHD_create_response_from_callback(size, BLOCK_BYTES, read_answer, a, free_answer);
  if (!r)
    free_answer(a);
  return r;
}

struct MHD_Response *ng_send_buffer(char *buf, size_t len, ng_guard *g, ng_guard_conn *c,
                                    bool *over) {
  *over = false;
  answer *a = ng_calloc(1, sizeof *a);
  if (!a) {
    free(buf);
    return NULL;
  }
  *a = (answer){buf, len, NULL, len, g, c};
  return make(a, len, over);
}

struct MHD_Response *ng_send_stream(ng_api_stream *s, ng_guard *g, ng_guard_conn *c, bool *over) {
  *over = false;
  answer *a = ng_calloc(1, sizeof *a);
  if (!a) {
    ng_api_stream_free(s);
    return NULL;
  }
  *a = (answer){NULL, 0, s, s->memory_bytes, g, c};
  return make(a, MHD_SIZE_UNKNOWN, over);
}

void ng_send_count_slow_reader(void) {
  atomic_fetch_add(&slow_readers, 1);
}

bool ng_send_metrics(char **text, size_t *len) {
  char add[600];
  int n =
      snprintf(add, sizeof add,
               "# HELP nashgrid_answer_bytes_in_flight Memory held by large answers for their "
               "clients.\n"
               "# TYPE nashgrid_answer_bytes_in_flight gauge\n"
               "nashgrid_answer_bytes_in_flight %zu\n"
               "# HELP nashgrid_answer_bytes_limit The bound of that memory (--answer-memory).\n"
               "# TYPE nashgrid_answer_bytes_limit gauge\n"
               "nashgrid_answer_bytes_limit %zu\n"
               "# HELP nashgrid_slow_readers_total Connections closed because their answer was "
               "read slower than --min-send-rate.\n"
               "# TYPE nashgrid_slow_readers_total counter\n"
               "nashgrid_slow_readers_total %lu\n",
               ng_send_in_flight(), limit, atomic_load(&slow_readers));
  char *grown = n > 0 && (size_t)n < sizeof add ? realloc(*text, *len + (size_t)n + 1) : NULL;
  if (!grown) {
    free(*text);
    *text = NULL;
    return false;
  }
  memcpy(grown + *len, add, (size_t)n + 1);
  *text = grown;
  *len += (size_t)n;
  return true;
}
