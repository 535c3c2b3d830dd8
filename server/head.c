/* head.c: the request head judged from its first bytes (RFC 9112 §2-§6). */
#include "head.h"

#include <stdint.h>
#include <stdio.h>
#include <string.h>
#include <strings.h>

#include "framing.h"

/* tchar of RFC 9110 §5.6.2. */
static bool is_tchar(unsigned char c) {
  if ((c >= '0' && c <= '9') || (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z'))
    return true;
  return c && strchr("!#$%&'*+-.^_`|~", c) != NULL;
}

static void shown(char *dst, size_t size, const char *src, size_t n) {
  size_t i = 0;
  for (; i < n && i + 1 < size; i++) {
    unsigned char c = (unsigned char)src[i];
    dst[i] = c >= 0x20 && c < 0x7f && c != '"' && c != '\\' ? (char)c : '?';
  }
  dst[i] = '\0';
}

/* The end of the line starting at p (the index of its LF), or -1 when none is in [p, len). */
static long line_end(const char *buf, size_t p, size_t len) {
  const char *lf = memchr(buf + p, '\n', len - p);
  return lf ? (long)(lf - buf) : -1;
}

static int refuse(ng_head *h, int status, const char *what) {
  snprintf(h->detail, sizeof h->detail, "%s", what);
  return status;
}

/* Judges the request line buf[0, n) (without its line ending). */
static int judge_request_line(const char *buf, size_t n, ng_head *h) {
  const char *sp1 = memchr(buf, ' ', n);
  if (!sp1 || sp1 == buf)
    return refuse(h, 400, "the request line must read 'METHOD target HTTP/1.1'");
  size_t mlen = (size_t)(sp1 - buf);
  for (size_t i = 0; i < mlen; i++)
    if (!is_tchar((unsigned char)buf[i]))
      return refuse(h, 400, "the request method must be a token (RFC 9110 section 9)");
  shown(h->method, sizeof h->method, buf, mlen);
  const char *target = sp1 + 1, *end = buf + n;
  /* The version follows the last space, as libmicrohttpd reads it: a space inside the target is
   * then refused as such, not taken for a version. */
  const char *sp2 = end;
  while (sp2 > target && sp2[-1] != ' ')
    sp2--;
  sp2 = sp2 > target ? sp2 - 1 : NULL;
  size_t tlen = (size_t)((sp2 ? sp2 : end) - target);
  shown(h->target, sizeof h->target, target, tlen);
  h->line_complete = true;
  if (tlen > NG_TARGET_MAX_BYTES) {
    snprintf(h->detail, sizeof h->detail,
             "the request target has %zu bytes; this server accepts at most %zu", tlen,
             NG_TARGET_MAX_BYTES);
    return 414;
  }
  if (!sp2 || tlen == 0)
    return refuse(h, 400, "the request line must read 'METHOD target HTTP/1.1'");
  for (size_t i = 0; i < tlen; i++) {
    unsigned char c = (unsigned char)target[i];
    if (c <= 0x20 || c >= 0x7f)
      return refuse(h, 400, "the request target holds a byte that must be percent-encoded");
  }
  const char *v = sp2 + 1;
  size_t vlen = (size_t)(end - v);
  if (vlen < 5 || memcmp(v, "HTTP/", 5) != 0) {
    char got[24], detail[80];
    shown(got, sizeof got, v, vlen);
    snprintf(detail, sizeof detail, "'%s' is not HTTP; this server speaks HTTP/1.1", got);
    return refuse(h, 505, detail);
  }
  if (vlen != 8 || v[5] < '0' || v[5] > '9' || v[6] != '.' || v[7] < '0' || v[7] > '9')
    return refuse(h, 400, "the HTTP version must read HTTP/<digit>.<digit>");
  h->http10 = v[5] == '1' && v[7] == '0';
  h->head_method = mlen == 4 && memcmp(buf, "HEAD", 4) == 0;
  if (v[5] != '1') {
    char detail[80];
    snprintf(detail, sizeof detail, "HTTP/%c.%c is not supported; this server speaks HTTP/1.1",
             v[5], v[7]);
    return refuse(h, 505, detail);
  }
  return 0;
}

/* Judges a Content-Length value (optional white space around it already allowed). */
static int judge_length(const char *v, size_t n, ng_head *h) {
  h->length = 0;
  while (n && (*v == ' ' || *v == '\t'))
    v++, n--;
  while (n && (v[n - 1] == ' ' || v[n - 1] == '\t'))
    n--;
  uint64_t value = 0;
  bool over = false;
  for (size_t i = 0; i < n; i++) {
    if (v[i] < '0' || v[i] > '9') {
      char got[40], detail[120];
      shown(got, sizeof got, v, n);
      snprintf(detail, sizeof detail,
               "Content-Length '%s' is not a length: it must be decimal digits only", got);
      return refuse(h, 400, detail);
    }
    unsigned d = (unsigned)(v[i] - '0');
    if (value > (UINT64_MAX / 2 - d) / 10)
      over = true;
    else
      value = value * 10 + d;
  }
  if (n == 0)
    return refuse(h, 400, "Content-Length is empty: it must be decimal digits");
  if (over)
    return refuse(h, 413, "Content-Length is past 2^63 bytes");
  h->length = value;
  return 0;
}

/* Judges one field line buf[0, n) (without its line ending) and adds it to f. */
static int judge_field(const char *buf, size_t n, ng_head *h, ng_framing *f) {
  if (buf[0] == ' ' || buf[0] == '\t')
    return refuse(h, 400,
                  "a field line continues the one before it (obs-fold, RFC 9112 "
                  "section 5.2); send each field on one line");
  const char *colon = memchr(buf, ':', n);
  if (!colon || colon == buf)
    return refuse(h, 400, "a field line must read 'Name: value'");
  size_t nlen = (size_t)(colon - buf);
  for (size_t i = 0; i < nlen; i++)
    if (!is_tchar((unsigned char)buf[i]))
      return refuse(h, 400, "a field name must be a token, with no white space before its colon");
  const char *v = colon + 1;
  size_t vlen = n - nlen - 1;
  for (size_t i = 0; i < vlen; i++) {
    unsigned char c = (unsigned char)v[i];
    if ((c < 0x20 && c != '\t') || c == 0x7f)
      return refuse(h, 400, "a field value holds a control byte");
  }
  if (nlen == 14 && strncasecmp(buf, "Content-Length", 14) == 0) {
    ng_framing_add(f, "Content-Length", "");
    return judge_length(v, vlen, h);
  }
  if (nlen == 17 && strncasecmp(buf, "Transfer-Encoding", 17) == 0) {
    char value[512];
    while (vlen && (*v == ' ' || *v == '\t'))
      v++, vlen--;
    while (vlen && (v[vlen - 1] == ' ' || v[vlen - 1] == '\t'))
      vlen--;
    if (vlen >= sizeof value)
      return refuse(h, 501, "the Transfer-Encoding value is too long; send 'chunked' alone");
    memcpy(value, v, vlen);
    value[vlen] = '\0';
    ng_framing_add(f, "Transfer-Encoding", value);
  }
  return 0;
}

/* The length of the line [p, lf) without a CR before the LF; a CR elsewhere is refused by the
 * caller's checks (a control byte). */
static size_t content_len(const char *buf, size_t p, size_t lf) {
  return lf > p && buf[lf - 1] == '\r' ? lf - 1 - p : lf - p;
}

int ng_head_judge(const char *buf, size_t len, ng_head *h) {
  memset(h, 0, sizeof *h);
  size_t p = 0;
  /* At most a few empty lines before the request line. */
  for (int skipped = 0; skipped < 4 && p < len; skipped++) {
    if (buf[p] == '\n')
      p++;
    else if (buf[p] == '\r' && p + 1 < len && buf[p + 1] == '\n')
      p += 2;
    else
      break;
  }
  long lf = p < len ? line_end(buf, p, len) : -1;
  if (lf < 0) {
    /* The request line is still coming: a target too long is known before its end. */
    const char *sp1 = p < len ? memchr(buf + p, ' ', len - p) : NULL;
    if (sp1 && (size_t)(buf + len - sp1 - 1) > NG_TARGET_MAX_BYTES) {
      size_t tlen = (size_t)(buf + len - sp1 - 1);
      h->line_complete = true;
      shown(h->method, sizeof h->method, buf + p, (size_t)(sp1 - buf - (long)p));
      shown(h->target, sizeof h->target, sp1 + 1, tlen);
      snprintf(h->detail, sizeof h->detail,
               "the request target has more than %zu bytes; this server accepts at most %zu",
               NG_TARGET_MAX_BYTES, NG_TARGET_MAX_BYTES);
      return 414;
    }
    if (len - p > NG_TARGET_MAX_BYTES + 64)
      return refuse(h, 400, "the request line must read 'METHOD target HTTP/1.1'");
    return NG_HEAD_INCOMPLETE;
  }
  size_t n = content_len(buf, p, (size_t)lf);
  int status = judge_request_line(buf + p, n, h);
  ng_framing f;
  ng_framing_init(&f);
  if (status)
    return status;
  for (size_t i = 0; i < n; i++)
    if (buf[p + i] == '\r')
      return refuse(h, 400, "the request line holds a bare CR");
  p = (size_t)lf + 1;
  while (p < len) {
    lf = line_end(buf, p, len);
    if (lf < 0)
      break;
    n = content_len(buf, p, (size_t)lf);
    if (n == 0) {
      h->head_len = (size_t)lf + 1;
      if (h->head_len > NG_HEAD_MAX_BYTES)
        break;
      status = ng_framing_check_length(&f, !h->http10, h->detail, sizeof h->detail);
      if (status)
        return status;
      h->chunked = f.transfer_encodings > 0;
      if (h->chunked)
        h->length = 0;
      return NG_HEAD_SOUND;
    }
    status = judge_field(buf + p, n, h, &f);
    if (status)
      return status;
    p = (size_t)lf + 1;
    if (p > NG_HEAD_MAX_BYTES)
      break;
  }
  if (len > NG_HEAD_MAX_BYTES) {
    snprintf(h->detail, sizeof h->detail,
             "the request's head has more than %zu bytes; this server accepts at most %zu",
             NG_HEAD_MAX_BYTES, NG_HEAD_MAX_BYTES);
    return 431;
  }
  return NG_HEAD_INCOMPLETE;
}
