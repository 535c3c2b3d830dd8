/* body.c: request bodies as they stream in: Content-Encoding lists, the size limit on the bytes
 * received and decoded, and gzip/deflate decoding with zlib. */
#include "body.h"

#include <limits.h>
#include <stdarg.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>

#include <zlib.h>

/* The first allocation of a body; it doubles from there up to the limit. */
#define FIRST_CAP 4096

static const struct {
  const char *name;
  ng_coding coding;
} known_codings[] = {
    {"identity", NG_CODING_IDENTITY},
    {"gzip", NG_CODING_GZIP},
    {"x-gzip", NG_CODING_GZIP}, /* RFC 9110 §8.4.1.3: to be taken as gzip */
    {"deflate", NG_CODING_DEFLATE},
};

static const char *coding_name(ng_coding c) {
  return c == NG_CODING_GZIP ? "gzip" : c == NG_CODING_DEFLATE ? "deflate" : "identity";
}

void ng_body_coding_init(ng_body_coding *c) {
  memset(c, 0, sizeof *c);
  c->first = NG_CODING_IDENTITY;
}

/* The coding named by the n bytes at s (not NUL-terminated), NG_CODING_UNSUPPORTED if unknown. */
static ng_coding coding_of(const char *s, size_t n) {
  for (size_t i = 0; i < sizeof known_codings / sizeof known_codings[0]; i++)
    if (strlen(known_codings[i].name) == n && strncasecmp(s, known_codings[i].name, n) == 0)
      return known_codings[i].coding;
  return NG_CODING_UNSUPPORTED;
}

void ng_body_coding_add(ng_body_coding *c, const char *value) {
  const char *p = value;
  while (*p) {
    while (*p == ' ' || *p == '\t' || *p == ',')
      p++;
    const char *start = p;
    while (*p && *p != ',')
      p++;
    const char *end = p;
    while (end > start && (end[-1] == ' ' || end[-1] == '\t'))
      end--;
    size_t n = (size_t)(end - start);
    if (n == 0)
      continue;
    ng_coding k = coding_of(start, n);
    if (k == NG_CODING_IDENTITY)
      continue;
    if (c->count++ == 0)
      c->first = k;
    if (k == NG_CODING_UNSUPPORTED && !c->unsupported) {
      c->unsupported = true;
      size_t i = 0;
      for (; i < n && i + 1 < sizeof c->shown; i++) {
        unsigned char ch = (unsigned char)start[i];
        c->shown[i] = ch >= 0x20 && ch < 0x7f && ch != '"' && ch != '\\' ? (char)ch : '?';
      }
      c->shown[i] = '\0';
    }
  }
}

ng_coding ng_body_coding_result(const ng_body_coding *c) {
  if (c->unsupported || c->count > 1)
    return NG_CODING_UNSUPPORTED;
  return c->first;
}

void ng_body_coding_detail(const ng_body_coding *c, char *buf, size_t size) {
  if (c->unsupported)
    snprintf(buf, size,
             "the content coding '%s' is not supported; send the body as it is, or gzip or "
             "deflate (zlib)",
             c->shown);
  else
    snprintf(buf, size,
             "the body names %zu content codings; this server undoes one: gzip or deflate (zlib)",
             c->count);
}

/* Frees the inflater, if any. */
static void stop_inflating(ng_body *b) {
  if (b->z) {
    inflateEnd(b->z);
    free(b->z);
    b->z = NULL;
  }
}

/* Records the first refusal with its detail and frees what the body holds; returns the status
 * that stays. */
#if defined(__GNUC__)
__attribute__((format(printf, 3, 4)))
#endif
static ng_body_status
refuse(ng_body *b, ng_body_status status, const char *fmt, ...) {
  if (b->status == NG_BODY_OK) {
    b->status = status;
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(b->detail, sizeof b->detail, fmt, ap);
    va_end(ap);
  }
  stop_inflating(b);
  free(b->data);
  b->data = NULL;
  b->len = b->cap = 0;
  return b->status;
}

bool ng_body_init(ng_body *b, ng_coding coding, size_t limit) {
  memset(b, 0, sizeof *b);
  b->coding = coding;
  /* Room for one decoded byte past the limit (to see it passed) and the NUL. */
  b->limit = limit < SIZE_MAX - 2 ? limit : SIZE_MAX - 2;
  if (coding == NG_CODING_IDENTITY)
    return true;
  if (coding != NG_CODING_GZIP && coding != NG_CODING_DEFLATE)
    return false;
  b->z = calloc(1, sizeof *b->z);
  if (!b->z)
    return false;
  /* 16 + MAX_WBITS: the gzip wrapper only; MAX_WBITS: the zlib wrapper only. */
  if (inflateInit2(b->z, coding == NG_CODING_GZIP ? 16 + MAX_WBITS : MAX_WBITS) != Z_OK) {
    free(b->z);
    b->z = NULL;
    return false;
  }
  return true;
}

/* Grows data to hold at least need bytes (need <= limit + 2), doubling from FIRST_CAP. */
static bool reserve(ng_body *b, size_t need) {
  if (need <= b->cap)
    return true;
  size_t most = b->limit + 2;
  size_t want = b->cap ? b->cap : FIRST_CAP;
  while (want < need)
    want = want <= most / 2 ? want * 2 : most;
  if (want > most)
    want = most;
  char *grown = realloc(b->data, want);
  if (!grown)
    return false;
  b->data = grown;
  b->cap = want;
  return true;
}

/* Inflates n received bytes into data, growing it as the output needs; refuses once the decoded
 * size passes the limit, on a corrupt stream, and on bytes after the end of a deflate stream. A
 * gzip stream may hold several members (RFC 1952 §2.2), decoded one after the other. */
static ng_body_status inflate_bytes(ng_body *b, const unsigned char *in, size_t n) {
  z_stream *z = b->z;
  const char *name = coding_name(b->coding);
  bool want_input = true;
  for (;;) {
    if (want_input) {
      if (n == 0)
        return NG_BODY_OK;
      uInt take = n > UINT_MAX ? UINT_MAX : (uInt)n;
      z->next_in = (Bytef *)(uintptr_t)in;
      z->avail_in = take;
      in += take;
      n -= take;
      want_input = false;
    }
    if (b->ended) {
      if (b->coding != NG_CODING_GZIP)
        return refuse(b, NG_BODY_CORRUPT,
                      "the deflate body has bytes after the end of its zlib stream");
      if (inflateReset(z) != Z_OK)
        return refuse(b, NG_BODY_CORRUPT, "the gzip body could not be decoded");
      b->ended = false;
    }
    if (!reserve(b, b->len + 2))
      return refuse(b, NG_BODY_NO_MEMORY, "out of memory");
    size_t room = b->cap - 1 - b->len;
    uInt out = room > UINT_MAX ? UINT_MAX : (uInt)room;
    z->next_out = (Bytef *)b->data + b->len;
    z->avail_out = out;
    int rc = inflate(z, Z_NO_FLUSH);
    b->len += out - z->avail_out;
    b->data[b->len] = '\0';
    if (b->len > b->limit)
      return refuse(b, NG_BODY_TOO_LARGE,
                    "the %s body decompresses to more than the limit of %zu bytes", name, b->limit);
    if (rc == Z_STREAM_END) {
      b->ended = true;
      want_input = z->avail_in == 0;
    } else if (rc == Z_OK || rc == Z_BUF_ERROR) {
      /* With room left in the output, inflate stopped for want of input; with none, it may hold
       * more output: the next round grows data and asks again. */
      if (z->avail_out > 0) {
        if (z->avail_in > 0)
          return refuse(b, NG_BODY_CORRUPT, "the %s body could not be decoded", name);
        want_input = true;
      }
    } else if (rc == Z_MEM_ERROR) {
      return refuse(b, NG_BODY_NO_MEMORY, "out of memory");
    } else if (rc == Z_NEED_DICT) {
      return refuse(b, NG_BODY_CORRUPT,
                    "the deflate body needs a preset dictionary, which this server does not have");
    } else {
      return refuse(b, NG_BODY_CORRUPT, "the %s body is not a valid %s stream: %s", name,
                    b->coding == NG_CODING_GZIP ? "gzip" : "zlib",
                    z->msg ? z->msg : "corrupt data");
    }
  }
}

ng_body_status ng_body_append(ng_body *b, const char *bytes, size_t n) {
  b->received = n > SIZE_MAX - b->received ? SIZE_MAX : b->received + n;
  if (b->status != NG_BODY_OK)
    return b->status;
  if (b->received > b->limit)
    return refuse(b, NG_BODY_TOO_LARGE, "the body exceeds the limit of %zu bytes", b->limit);
  if (n == 0)
    return NG_BODY_OK;
  if (b->coding != NG_CODING_IDENTITY)
    return inflate_bytes(b, (const unsigned char *)bytes, n);
  /* received == len + n <= limit here. */
  if (!reserve(b, b->len + n + 1))
    return refuse(b, NG_BODY_NO_MEMORY, "out of memory");
  memcpy(b->data + b->len, bytes, n);
  b->len += n;
  b->data[b->len] = '\0';
  return NG_BODY_OK;
}

ng_body_status ng_body_finish(ng_body *b) {
  if (b->status == NG_BODY_OK && b->coding != NG_CODING_IDENTITY && !b->ended)
    return refuse(b, NG_BODY_CORRUPT,
                  "the %s body is truncated: its %zu bytes end before the compressed stream does",
                  coding_name(b->coding), b->received);
  stop_inflating(b);
  return b->status;
}

void ng_body_free(ng_body *b) {
  stop_inflating(b);
  free(b->data);
  memset(b, 0, sizeof *b);
}
