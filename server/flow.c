/* flow.c: the two scanners of the bytes the front door relays (flow.h): a chunked request body
 * (RFC 9112 §7.1) and the answers libmicrohttpd writes back (RFC 9112 §4-§7). */
#include "flow.h"

#include <stdio.h>
#include <string.h>
#include <strings.h>

/* tchar of RFC 9110 §5.6.2. */
static bool is_tchar(unsigned char c) {
  if ((c >= '0' && c <= '9') || (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z'))
    return true;
  return c && strchr("!#$%&'*+-.^_`|~", c) != NULL;
}

int ng_flow_hex(unsigned char c) {
  if (c >= '0' && c <= '9')
    return c - '0';
  if (c >= 'a' && c <= 'f')
    return c - 'a' + 10;
  if (c >= 'A' && c <= 'F')
    return c - 'A' + 10;
  return -1;
}

/* A byte as it may be quoted in a detail: printable ASCII, else '?'. */
static char shown(unsigned char c) {
  return c >= 0x20 && c < 0x7f && c != '"' && c != '\\' && c != '\'' ? (char)c : '?';
}

/* ---- the chunked request body ---- */

/* Where the scanner stands: each state names the byte it expects next. */
enum {
  CH_SIZE,     /* the first hex digit of a chunk-size line */
  CH_DIGITS,   /* more hex digits, ';' or CR */
  CH_EXT,      /* extension bytes or CR */
  CH_SIZE_LF,  /* the LF ending a chunk-size line */
  CH_DATA,     /* chunk data (left bytes) */
  CH_DATA_CR,  /* the CR after a chunk's data */
  CH_DATA_LF,  /* the LF after a chunk's data */
  CH_FIELD,    /* the first byte of a trailer field line, or the CR of the final empty line */
  CH_NAME,     /* more of a trailer field name, or its ':' */
  CH_VALUE,    /* a trailer field value, or its CR */
  CH_FIELD_LF, /* the LF ending a trailer field line */
  CH_FINAL_LF, /* the LF of the final empty line */
  CH_END,      /* the body ended */
  CH_REFUSED   /* the body is malformed */
};

void ng_chunks_init(ng_chunks *c) {
  memset(c, 0, sizeof *c);
  c->state = CH_SIZE;
}

static int chunks_refuse(ng_chunks *c, const char *what) {
  snprintf(c->detail, sizeof c->detail, "%s", what);
  c->state = CH_REFUSED;
  c->held = 0;
  return 400;
}

/* Bytes of the incomplete element the scanner is in (flow.h, ng_chunks_held). */
static size_t chunks_pending_bytes(const ng_chunks *c) {
  switch (c->state) {
  case CH_SIZE:
  case CH_DIGITS:
  case CH_EXT:
  case CH_SIZE_LF:
  case CH_FIELD:
  case CH_NAME:
  case CH_VALUE:
  case CH_FIELD_LF:
  case CH_FINAL_LF:
    return c->line;
  case CH_DATA_LF:
    return 1; /* the CR */
  default:
    return 0;
  }
}

/* Takes one byte of a line (a chunk-size line or a trailer line). Returns 0, or 400 (refused). */
static int chunks_line_byte(ng_chunks *c, unsigned char b) {
  c->line++;
  if (c->state <= CH_SIZE_LF) {
    if (c->line > NG_CHUNK_LINE_MAX) {
      char what[80];
      snprintf(what, sizeof what, "a chunk-size line is longer than %zu bytes", NG_CHUNK_LINE_MAX);
      return chunks_refuse(c, what);
    }
  } else if (++c->trailer > NG_TRAILER_MAX) {
    char what[80];
    snprintf(what, sizeof what, "the trailer section is longer than %zu bytes", NG_TRAILER_MAX);
    return chunks_refuse(c, what);
  }
  char what[120];
  switch (c->state) {
  case CH_SIZE:
  case CH_DIGITS: {
    int v = ng_flow_hex(b);
    if (v >= 0) {
      if (c->digits == 15)
        return chunks_refuse(c, "the chunk size has more than 15 hexadecimal digits: it is "
                                "too large");
      c->left = c->left << 4 | (uint64_t)v;
      c->digits++;
      c->state = CH_DIGITS;
      return 0;
    }
    if (c->state == CH_SIZE) {
      snprintf(what, sizeof what,
               "a chunk-size line must start with the size in hexadecimal digits, not '%c'",
               shown(b));
      return chunks_refuse(c, what);
    }
    if (b == ';') {
      c->state = CH_EXT;
      return 0;
    }
    if (b == '\r') {
      c->state = CH_SIZE_LF;
      return 0;
    }
    if (b == '\n')
      return chunks_refuse(c, "a chunk-size line must end with CRLF, not a bare LF");
    if (b == ' ' || b == '\t')
      return chunks_refuse(c, "a chunk size must be followed directly by ';' or CRLF, "
                              "without white space");
    snprintf(what, sizeof what,
             "the chunk size is not hexadecimal: '%c' follows its digits where ';' or CRLF "
             "was expected",
             shown(b));
    return chunks_refuse(c, what);
  }
  case CH_EXT:
    if (b == '\r')
      c->state = CH_SIZE_LF;
    else if (b == '\n')
      return chunks_refuse(c, "a chunk-size line must end with CRLF, not a bare LF");
    else if (!((b >= 0x20 && b <= 0x7e) || b == '\t'))
      return chunks_refuse(c, "a chunk extension holds a byte other than visible ASCII, space "
                              "or tab");
    return 0;
  case CH_SIZE_LF:
    if (b != '\n')
      return chunks_refuse(c, "a chunk-size line must end with CRLF, not a bare CR");
    c->line = 0;
    c->digits = 0;
    if (c->left == 0) {
      c->state = CH_FIELD;
      c->trailer = 0;
    } else {
      c->state = CH_DATA;
    }
    return 0;
  case CH_FIELD:
    if (b == '\r') {
      c->state = CH_FINAL_LF;
      return 0;
    }
    if (b == ' ' || b == '\t')
      return chunks_refuse(c, "a trailer field line continues the one before it (obs-fold, "
                              "RFC 9112 section 5.2); send each field on one line");
    if (b == '\n')
      return chunks_refuse(c, "the trailer section must end with an empty line CRLF, not a "
                              "bare LF");
    if (!is_tchar(b))
      return chunks_refuse(c, "a trailer field line must read 'Name: value', with a token "
                              "for its name");
    c->state = CH_NAME;
    return 0;
  case CH_NAME:
    if (b == ':')
      c->state = CH_VALUE;
    else if (!is_tchar(b))
      return chunks_refuse(c, "a trailer field line must read 'Name: value', with a token "
                              "for its name and no white space before its colon");
    return 0;
  case CH_VALUE:
    if (b == '\r')
      c->state = CH_FIELD_LF;
    else if (b == '\n')
      return chunks_refuse(c, "a trailer field line must end with CRLF, not a bare LF");
    else if ((b < 0x20 && b != '\t') || b == 0x7f)
      return chunks_refuse(c, "a trailer field value holds a control byte");
    return 0;
  case CH_FIELD_LF:
    if (b != '\n')
      return chunks_refuse(c, "a trailer field line must end with CRLF, not a bare CR");
    c->line = 0;
    c->state = CH_FIELD;
    return 0;
  case CH_FINAL_LF:
    if (b != '\n')
      return chunks_refuse(c, "the trailer section must end with an empty line CRLF, not a "
                              "bare CR");
    c->line = 0;
    c->state = CH_END;
    return 0;
  default:
    return chunks_refuse(c, "the chunked body's scanner lost its place");
  }
}

int ng_chunks_scan(ng_chunks *c, const char *buf, size_t len, size_t *used) {
  *used = 0;
  if (c->state == CH_REFUSED)
    return 400;
  size_t p = 0;
  while (p < len && c->state != CH_END) {
    unsigned char b = (unsigned char)buf[p];
    switch (c->state) {
    case CH_DATA: {
      size_t n = len - p;
      if ((uint64_t)n > c->left)
        n = (size_t)c->left;
      p += n;
      c->left -= n;
      if (c->left == 0)
        c->state = CH_DATA_CR;
      break;
    }
    case CH_DATA_CR:
    case CH_DATA_LF:
      if (b != (c->state == CH_DATA_CR ? '\r' : '\n'))
        return chunks_refuse(c, "a chunk's data must be followed by CRLF");
      c->state = c->state == CH_DATA_CR ? CH_DATA_LF : CH_SIZE;
      p++;
      break;
    default:
      if (chunks_line_byte(c, b))
        return 400;
      p++;
      break;
    }
  }
  *used = p;
  c->held = chunks_pending_bytes(c);
  return c->state == CH_END ? NG_FLOW_END : NG_FLOW_MORE;
}

size_t ng_chunks_held(const ng_chunks *c) {
  return c->held;
}

/* ---- the answers ---- */

enum {
  RE_IDLE,     /* between answers: the next byte begins a status line */
  RE_STATUS,   /* the status line */
  RE_FIELD,    /* a field line of the head, or its empty line */
  RE_SIZE,     /* a chunk-size line */
  RE_DATA,     /* chunk data (left bytes) */
  RE_DATA_END, /* the line ending after a chunk's data */
  RE_TRAILER,  /* a trailer field line, or the empty line ending the answer */
  RE_BODY,     /* a Content-Length body (left bytes) */
  RE_CLOSE     /* a body that ends with the connection */
};

void ng_replies_init(ng_replies *r) {
  memset(r, 0, sizeof *r);
  r->state = RE_IDLE;
}

bool ng_replies_expect(ng_replies *r, bool head) {
  if (r->pending >= NG_REPLIES_MAX)
    return false;
  if (head)
    r->heads |= (uint64_t)1 << r->pending;
  r->pending++;
  return true;
}

unsigned ng_replies_pending(const ng_replies *r) {
  return r->pending;
}

bool ng_replies_busy(const ng_replies *r) {
  return r->state != RE_IDLE;
}

/* A final answer ended: it retires the oldest pending request, if any. */
static void replies_retire(ng_replies *r) {
  r->done++;
  if (r->pending) {
    r->pending--;
    r->heads >>= 1;
  }
  r->state = RE_IDLE;
}

/* Whether text[0, n) is an HTTP/1.x status line with a three-digit code; sets r->status. */
static bool replies_status_line(ng_replies *r, const char *t, size_t n) {
  if (n < 12 || memcmp(t, "HTTP/1.", 7) != 0 || t[7] < '0' || t[7] > '9' || t[8] != ' ')
    return false;
  if (t[9] < '1' || t[9] > '5' || t[10] < '0' || t[10] > '9' || t[11] < '0' || t[11] > '9')
    return false;
  if (n > 12 && t[12] != ' ')
    return false;
  r->status = (t[9] - '0') * 100 + (t[10] - '0') * 10 + (t[11] - '0');
  return true;
}

static bool is_ows(char c) {
  return c == ' ' || c == '\t';
}

/* Reads a head field line t[0, n) (cut when r->line_over): Content-Length and Transfer-Encoding
 * frame the body; other fields are ignored. Returns false when the line makes the framing
 * unknowable. */
static bool replies_field(ng_replies *r, const char *t, size_t n) {
  static const char cl[] = "content-length", te[] = "transfer-encoding";
  bool is_cl = n >= sizeof cl - 1 && strncasecmp(t, cl, sizeof cl - 1) == 0;
  bool is_te = n >= sizeof te - 1 && strncasecmp(t, te, sizeof te - 1) == 0;
  if (!is_cl && !is_te)
    return true;
  if (r->line_over)
    return false;
  size_t name = is_cl ? sizeof cl - 1 : sizeof te - 1;
  if (n == name || t[name] != ':')
    return true; /* another field whose name merely starts alike */
  const char *v = t + name + 1, *end = t + n;
  while (v < end && is_ows(*v))
    v++;
  while (end > v && is_ows(end[-1]))
    end--;
  if (is_cl) {
    if (v == end)
      return false;
    uint64_t value = 0;
    for (; v < end; v++) {
      if (*v < '0' || *v > '9' || value > (UINT64_MAX - 9) / 10)
        return false;
      value = value * 10 + (uint64_t)(*v - '0');
    }
    r->left = value;
    r->has_length = true;
    return true;
  }
  /* The last transfer coding decides whether the body is chunked. */
  const char *last = end;
  while (last > v && last[-1] != ',')
    last--;
  while (last < end && is_ows(*last))
    last++;
  r->chunked = end - last == 7 && strncasecmp(last, "chunked", 7) == 0;
  return true;
}

/* The head ended (its empty line scanned): the body's framing decides the next state. */
static void replies_head_end(ng_replies *r) {
  bool head = r->pending && (r->heads & 1);
  if (r->status < 200) {
    r->state = RE_IDLE; /* interim: the same request's final answer follows */
  } else if (head || r->status == 204 || r->status == 304) {
    replies_retire(r);
  } else if (r->chunked) {
    r->state = RE_SIZE;
  } else if (r->has_length) {
    if (r->left == 0)
      replies_retire(r);
    else
      r->state = RE_BODY;
  } else {
    r->state = RE_CLOSE;
  }
}

/* Reads a chunk-size line t[0, n): 1 to 15 hex digits, then optional white space and extensions.
 * Returns false when malformed. */
static bool replies_size(ng_replies *r, const char *t, size_t n) {
  size_t i = 0;
  uint64_t size = 0;
  for (; i < n && ng_flow_hex((unsigned char)t[i]) >= 0; i++) {
    if (i == 15)
      return false;
    size = size << 4 | (uint64_t)ng_flow_hex((unsigned char)t[i]);
  }
  if (i == 0)
    return false;
  while (i < n && is_ows(t[i]))
    i++;
  if (i < n && t[i] != ';')
    return false;
  r->left = size;
  r->state = size ? RE_DATA : RE_TRAILER;
  return true;
}

/* A whole line ended (its LF scanned): text holds its first bytes, r->line its length without
 * the LF. */
static void replies_line(ng_replies *r) {
  size_t n = r->line < sizeof r->text ? r->line : sizeof r->text;
  if (!r->line_over && n && r->text[n - 1] == '\r')
    n--;
  const char *t = r->text;
  switch (r->state) {
  case RE_STATUS:
    if (!replies_status_line(r, t, n) || r->status == 101)
      r->broken = true; /* 101: what follows is another protocol */
    else
      r->state = RE_FIELD;
    break;
  case RE_FIELD:
    if (n == 0)
      replies_head_end(r);
    else if (!replies_field(r, t, n))
      r->broken = true;
    break;
  case RE_SIZE:
    if (!replies_size(r, t, n))
      r->broken = true;
    break;
  case RE_DATA_END:
    if (n)
      r->broken = true;
    else
      r->state = RE_SIZE;
    break;
  case RE_TRAILER:
    if (n == 0)
      replies_retire(r);
    break;
  default:
    r->broken = true;
    break;
  }
}

void ng_replies_scan(ng_replies *r, const char *buf, size_t len) {
  size_t p = 0;
  while (p < len && !r->broken) {
    switch (r->state) {
    case RE_CLOSE:
      p = len;
      break;
    case RE_BODY:
    case RE_DATA: {
      size_t n = len - p;
      if ((uint64_t)n > r->left)
        n = (size_t)r->left;
      p += n;
      r->left -= n;
      if (r->left == 0) {
        if (r->state == RE_BODY)
          replies_retire(r);
        else
          r->state = RE_DATA_END;
      }
      break;
    }
    case RE_IDLE:
      r->state = RE_STATUS;
      r->status = 0;
      r->left = 0;
      r->chunked = r->has_length = false;
      r->line = 0;
      r->line_over = false;
      break;
    default: {
      /* A line: its first bytes are kept, the rest only counted, up to its LF. */
      const char *lf = memchr(buf + p, '\n', len - p);
      size_t n = lf ? (size_t)(lf - (buf + p)) : len - p;
      if (r->line < sizeof r->text) {
        size_t room = sizeof r->text - r->line, k = n < room ? n : room;
        memcpy(r->text + r->line, buf + p, k);
      }
      r->line = r->line + n < r->line ? SIZE_MAX : r->line + n;
      if (r->line > sizeof r->text)
        r->line_over = true;
      p += n;
      if (lf) {
        p++;
        replies_line(r);
        r->line = 0;
        r->line_over = false;
      }
      break;
    }
    }
  }
}

void ng_replies_close(ng_replies *r) {
  if (!r->broken && r->state == RE_CLOSE)
    replies_retire(r);
}
