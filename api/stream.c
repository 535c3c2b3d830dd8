/* stream.c: answers read piece by piece (api/stream.h). */
#include "api/stream.h"

#include <stdint.h>
#include <stdlib.h>

size_t ng_api_stream_read(ng_api_stream *s, char *buf, size_t max) {
  return s->read(s, buf, max);
}

void ng_api_stream_free(ng_api_stream *s) {
  if (s)
    s->destroy(s);
}

char *ng_api_stream_drain(ng_api_stream *s, size_t *len) {
  size_t cap = 4096, n = 0;
  char *text = malloc(cap);
  if (!text)
    goto fail;
  for (;;) {
    if (cap - n < 1025) {
      if (cap > SIZE_MAX / 2)
        goto fail;
      char *grown = realloc(text, cap * 2);
      if (!grown)
        goto fail;
      text = grown;
      cap *= 2;
    }
    size_t got = ng_api_stream_read(s, text + n, cap - n - 1);
    if (!got)
      break;
    n += got;
  }
  text[n] = '\0';
  ng_api_stream_free(s);
  if (len)
    *len = n;
  return text;
fail:
  free(text);
  ng_api_stream_free(s);
  return NULL;
}
