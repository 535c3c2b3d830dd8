/* framing.c: checks of Content-Length, Transfer-Encoding and Host before a body is read. */
#include "framing.h"

#include <stdio.h>
#include <string.h>
#include <strings.h>

void ng_framing_init(ng_framing *f) {
  memset(f, 0, sizeof *f);
}

/* Adds the codings of one Transfer-Encoding value: a comma-separated list, optional white space
 * around each element, empty elements skipped (RFC 9110 §5.6.1). */
static void add_codings(ng_framing *f, const char *value) {
  const char *p = value;
  while (*p) {
    while (*p == ' ' || *p == '\t' || *p == ',')
      p++;
    if (!*p)
      break;
    const char *start = p;
    while (*p && *p != ',')
      p++;
    const char *end = p;
    while (end > start && (end[-1] == ' ' || end[-1] == '\t'))
      end--;
    bool chunked = (size_t)(end - start) == 7 && strncasecmp(start, "chunked", 7) == 0;
    if (f->chunked_last)
      f->chunked_early = true; /* something follows a chunked */
    f->chunked_last = chunked;
    f->codings++;
  }
}

static void show(char *dst, size_t size, const char *src) {
  size_t i = 0;
  for (; src[i] && i + 1 < size; i++) {
    unsigned char c = (unsigned char)src[i];
    dst[i] = c >= 0x20 && c < 0x7f && c != '"' && c != '\\' ? (char)c : '?';
  }
  dst[i] = '\0';
}

void ng_framing_add(ng_framing *f, const char *name, const char *value) {
  if (!name || !value)
    return;
  if (strcasecmp(name, "Content-Length") == 0) {
    f->content_lengths++;
  } else if (strcasecmp(name, "Host") == 0) {
    f->hosts++;
  } else if (strcasecmp(name, "Transfer-Encoding") == 0) {
    if (!f->transfer_encodings)
      show(f->shown, sizeof f->shown, value);
    f->transfer_encodings++;
    add_codings(f, value);
  }
}

int ng_framing_check(const ng_framing *f, bool http11, char *detail, size_t size) {
  if (http11 && f->hosts == 0) {
    snprintf(detail, size, "an HTTP/1.1 request needs a Host header (RFC 9112 section 3.2)");
    return 400;
  }
  if (f->hosts > 1) {
    snprintf(detail, size, "the request has %zu Host headers; one is allowed", f->hosts);
    return 400;
  }
  return ng_framing_check_length(f, http11, detail, size);
}

int ng_framing_check_length(const ng_framing *f, bool http11, char *detail, size_t size) {
  if (f->content_lengths > 1) {
    snprintf(detail, size, "the request has %zu Content-Length headers; one is allowed",
             f->content_lengths);
    return 400;
  }
  if (!f->transfer_encodings)
    return 0;
  if (f->content_lengths) {
    snprintf(detail, size,
             "the request has both Content-Length and Transfer-Encoding; send one of them");
    return 400;
  }
  if (!http11) {
    snprintf(detail, size, "Transfer-Encoding is not defined for HTTP/1.0; use Content-Length");
    return 400;
  }
  if (f->codings == 1 && f->chunked_last)
    return 0;
  if (f->chunked_early || f->codings == 0) {
    snprintf(detail, size, "Transfer-Encoding '%s': chunked must be named once, as the last coding",
             f->shown);
    return 400;
  }
  snprintf(detail, size,
           "Transfer-Encoding '%s' is not supported: send the body with Content-Length or "
           "'Transfer-Encoding: chunked' (Content-Encoding: gzip compresses it)",
           f->shown);
  return 501;
}
