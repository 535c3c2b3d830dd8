/* stream.h: an answer produced as it is sent instead of buffered whole. An endpoint asked for one
 * (ng_api_config.stream) may answer 200 with *cfg->stream set and out->body NULL; the server then
 * reads the text piece by piece into the connection's buffer (server/http.c), so a large answer
 * costs the numbers it is made of, not its text and a JSON tree of it. */
#ifndef NG_API_STREAM_H
#define NG_API_STREAM_H

#include <stddef.h>

typedef struct ng_api_stream ng_api_stream;

/* One implementation: read writes at most max bytes (max >= 1) of the text from where the last
 * call stopped and returns how many, 0 once the text is complete; destroy frees the stream. */
struct ng_api_stream {
  size_t (*read)(ng_api_stream *s, char *buf, size_t max);
  void (*destroy)(ng_api_stream *s);
  size_t memory_bytes; /* what the stream holds while alive, for the server's in-flight bound */
};

/* The next at most max bytes of s's text (0: complete). */
size_t ng_api_stream_read(ng_api_stream *s, char *buf, size_t max);

/* Frees s; NULL is ignored. */
void ng_api_stream_free(ng_api_stream *s);

/* The whole text of s as a malloc'ed NUL-terminated string (length in *len), s freed; NULL when
 * out of memory (s freed too). For tests and for callers that want the buffered answer. */
char *ng_api_stream_drain(ng_api_stream *s, size_t *len);

#endif
