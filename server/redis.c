/* redis.c: redis:// URLs, hiredis connections with timeouts and backoff, subscribed connections,
 * reply decoding. */
#include "redis.h"

#include <ctype.h>
#include <errno.h>
#include <math.h>
#include <poll.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/time.h>

#include "base/clock.h"

#define BACKOFF_MIN_S 0.1
#define BACKOFF_MAX_S 2.0

/* Copies s[0..n) into dst (size cap) when it fits; false otherwise. */
static bool copy_part(char *dst, size_t cap, const char *s, size_t n) {
  if (n >= cap)
    return false;
  memcpy(dst, s, n);
  dst[n] = '\0';
  return true;
}

/* Parses a decimal integer of digits only, s[0..n), in [lo, hi]. */
static bool parse_uint(const char *s, size_t n, unsigned long lo, unsigned long hi,
                       unsigned long *out) {
  if (n == 0 || n > 10)
    return false;
  unsigned long v = 0;
  for (size_t i = 0; i < n; i++) {
    if (s[i] < '0' || s[i] > '9')
      return false;
    v = v * 10 + (unsigned long)(s[i] - '0');
  }
  if (v < lo || v > hi)
    return false;
  *out = v;
  return true;
}

bool ng_redis_url_parse(const char *url, ng_redis_url *out, char *err, size_t errsize) {
  memset(out, 0, sizeof *out);
  out->port = 6379;
  static const char scheme[] = "redis://";
  if (!url || strncmp(url, scheme, sizeof scheme - 1) != 0) {
    snprintf(err, errsize, "expected a URL redis://HOST[:PORT][/DB]");
    return false;
  }
  const char *p = url + sizeof scheme - 1;
  size_t rest = strlen(p);
  if (rest > 1024) {
    snprintf(err, errsize, "the URL is longer than 1024 bytes");
    return false;
  }
  /* The authority ends at the first '/'; userinfo at its last '@'. */
  const char *slash = strchr(p, '/');
  const char *end = slash ? slash : p + rest;
  const char *at = NULL;
  for (const char *q = p; q < end; q++)
    if (*q == '@')
      at = q;
  if (at) {
    const char *colon = memchr(p, ':', (size_t)(at - p));
    const char *pw = colon ? colon + 1 : p;
    if (!(colon ? copy_part(out->user, sizeof out->user, p, (size_t)(colon - p)) : true) ||
        !copy_part(out->password, sizeof out->password, pw, (size_t)(at - pw))) {
      snprintf(err, errsize, "the user or password is too long");
      return false;
    }
    p = at + 1;
  }
  const char *host = p, *host_end;
  if (*p == '[') {
    const char *close = memchr(p, ']', (size_t)(end - p));
    if (!close) {
      snprintf(err, errsize, "an IPv6 host must end with ']'");
      return false;
    }
    host = p + 1;
    host_end = close;
    p = close + 1;
    for (const char *q = host; q < host_end; q++)
      if (!isxdigit((unsigned char)*q) && *q != ':' && *q != '.') {
        snprintf(err, errsize, "'%c' cannot appear in an IPv6 host", *q);
        return false;
      }
  } else {
    while (p < end && *p != ':')
      p++;
    host_end = p;
    for (const char *q = host; q < host_end; q++)
      if (!isalnum((unsigned char)*q) && *q != '.' && *q != '-' && *q != '_') {
        snprintf(err, errsize, "'%c' cannot appear in a host name", *q);
        return false;
      }
  }
  if (host_end == host ||
      !copy_part(out->host, sizeof out->host, host, (size_t)(host_end - host))) {
    snprintf(err, errsize, "the host is empty or longer than %zu bytes", sizeof out->host - 1);
    return false;
  }
  if (p < end) {
    unsigned long port;
    if (*p != ':' || !parse_uint(p + 1, (size_t)(end - p - 1), 1, 65535, &port)) {
      snprintf(err, errsize, "the port must be an integer in [1, 65535]");
      return false;
    }
    out->port = (unsigned)port;
  }
  if (slash && slash[1]) {
    const char *db = slash + 1;
    size_t n = strlen(db);
    if (db[n - 1] == '/')
      n--;
    unsigned long v;
    if (!parse_uint(db, n, 0, 1000000, &v)) {
      snprintf(err, errsize, "the database after '/' must be an integer in [0, 1000000]");
      return false;
    }
    out->db = (unsigned)v;
  }
  return true;
}

void ng_redis_init(ng_redis *r, const ng_redis_url *url, double timeout_s) {
  memset(r, 0, sizeof *r);
  r->url = *url;
  r->timeout_s = timeout_s;
  r->backoff_s = BACKOFF_MIN_S;
}

static struct timeval tv_of(double s) {
  struct timeval tv;
  tv.tv_sec = (time_t)s;
  tv.tv_usec = (suseconds_t)((s - (double)tv.tv_sec) * 1e6);
  return tv;
}

/* Drops the context after a failure and sets the backoff before the next try. */
static void failed(ng_redis *r, const char *why) {
  if (r->ctx) {
    redisFree(r->ctx);
    r->ctx = NULL;
  }
  snprintf(r->err, sizeof r->err, "%s", why);
  r->retry_at = ng_clock_s() + r->backoff_s;
  r->backoff_s = r->backoff_s * 2 > BACKOFF_MAX_S ? BACKOFF_MAX_S : r->backoff_s * 2;
}

/* A command on a fresh context during connecting: true when it did not fail. */
static bool setup_command(ng_redis *r, int argc, const char **argv) {
  redisReply *reply = redisCommandArgv(r->ctx, argc, argv, NULL);
  bool ok = reply && reply->type != REDIS_REPLY_ERROR;
  if (!ok) {
    char why[160];
    snprintf(why, sizeof why, "%s failed: %s", argv[0],
             reply && reply->str ? reply->str : (r->ctx->errstr[0] ? r->ctx->errstr : "no reply"));
    failed(r, why);
  }
  freeReplyObject(reply);
  return ok;
}

/* Connects when not connected and the backoff allows. True when a context is ready. */
static bool ensure(ng_redis *r) {
  if (r->ctx)
    return true;
  if (ng_clock_s() < r->retry_at)
    return false;
  r->ctx = redisConnectWithTimeout(r->url.host, (int)r->url.port, tv_of(r->timeout_s));
  if (!r->ctx || r->ctx->err) {
    char why[200];
    snprintf(why, sizeof why, "cannot connect to %.100s:%u: %.40s", r->url.host, r->url.port,
             r->ctx ? r->ctx->errstr : "out of memory");
    failed(r, why);
    return false;
  }
  if (redisSetTimeout(r->ctx, tv_of(r->timeout_s)) != REDIS_OK) {
    failed(r, "cannot set the command timeout");
    return false;
  }
  if (r->url.password[0]) {
    const char *auth[] = {"AUTH", r->url.user, r->url.password};
    bool ok = r->url.user[0] ? setup_command(r, 3, auth)
                             : setup_command(r, 2, (const char *[]){"AUTH", r->url.password});
    if (!ok)
      return false;
  }
  if (r->url.db) {
    char db[16];
    snprintf(db, sizeof db, "%u", r->url.db);
    if (!setup_command(r, 2, (const char *[]){"SELECT", db}))
      return false;
  }
  r->backoff_s = BACKOFF_MIN_S;
  r->err[0] = '\0';
  return true;
}

redisReply *ng_redis_command(ng_redis *r, int argc, const char **argv, const size_t *lens) {
  if (!ensure(r))
    return NULL;
  redisReply *reply = redisCommandArgv(r->ctx, argc, argv, lens);
  if (!reply) {
    char why[160];
    snprintf(why, sizeof why, "%s: %s", argv[0], r->ctx->errstr[0] ? r->ctx->errstr : "no reply");
    failed(r, why);
  }
  return reply;
}

bool ng_redis_pipeline(ng_redis *r, size_t n, const int *argcs, const char *const *const *argvs,
                       const size_t *const *lens, redisReply **replies) {
  for (size_t i = 0; i < n; i++)
    replies[i] = NULL;
  if (!ensure(r))
    return false;
  for (size_t i = 0; i < n; i++)
    if (redisAppendCommandArgv(r->ctx, argcs[i], (const char **)argvs[i], lens ? lens[i] : NULL) !=
        REDIS_OK) {
      failed(r, "out of memory");
      return false;
    }
  for (size_t i = 0; i < n; i++) {
    void *reply = NULL;
    if (redisGetReply(r->ctx, &reply) != REDIS_OK || !reply) {
      for (size_t k = 0; k < i; k++) {
        freeReplyObject(replies[k]);
        replies[k] = NULL;
      }
      char why[160];
      snprintf(why, sizeof why, "pipeline: %s", r->ctx->errstr[0] ? r->ctx->errstr : "no reply");
      failed(r, why);
      return false;
    }
    replies[i] = reply;
  }
  return true;
}

bool ng_redis_connected(const ng_redis *r) {
  return r->ctx != NULL;
}

void ng_redis_close(ng_redis *r) {
  if (r->ctx)
    redisFree(r->ctx);
  r->ctx = NULL;
}

void ng_redis_fail(ng_redis *r, const char *why) {
  failed(r, why);
}

bool ng_redis_subscribe(ng_redis *r, const char *channel) {
  /* A server that connects but refuses the subscription (an ACL without the channel) backs off
   * as one that refuses the connection, not at the first step after every connect. */
  double backoff_s = r->backoff_s;
  bool fresh = !r->ctx;
  if (!ensure(r))
    return false;
  redisReply *reply = redisCommandArgv(r->ctx, 2, (const char *[]){"SUBSCRIBE", channel}, NULL);
  bool ok = ng_redis_push_decode(reply, NULL, NULL, NULL) == NG_REDIS_PUSH_SUBSCRIBE;
  if (!ok) {
    char why[160];
    snprintf(why, sizeof why, "SUBSCRIBE: %s",
             reply && reply->type == REDIS_REPLY_ERROR && reply->str
                 ? reply->str
                 : (r->ctx->errstr[0] ? r->ctx->errstr : "no confirmation"));
    if (fresh)
      r->backoff_s = backoff_s;
    failed(r, why);
  }
  freeReplyObject(reply);
  return ok;
}

/* The reader's next whole reply: 1 (*reply set), 0 none buffered, -1 a protocol error. */
static int buffered_reply(ng_redis *r, redisReply **reply) {
  void *got = NULL;
  if (redisGetReplyFromReader(r->ctx, &got) != REDIS_OK) {
    failed(r, r->ctx->errstr[0] ? r->ctx->errstr : "protocol error");
    return -1;
  }
  *reply = got;
  return got ? 1 : 0;
}

int ng_redis_receive(ng_redis *r, double wait_s, redisReply **reply) {
  *reply = NULL;
  if (!r->ctx)
    return -1;
  int got = buffered_reply(r, reply);
  if (got != 0)
    return got;
  struct pollfd p = {.fd = r->ctx->fd, .events = POLLIN};
  int ms = wait_s > 0 ? (int)(wait_s * 1e3) : 0;
  int n = poll(&p, 1, ms);
  if (n == 0 || (n < 0 && errno == EINTR))
    return 0;
  if (n < 0) {
    failed(r, "poll failed");
    return -1;
  }
  /* Readable (or hung up, which the read reports): one read, as much as it brings. */
  if (redisBufferRead(r->ctx) != REDIS_OK) {
    char why[160];
    snprintf(why, sizeof why, "subscription: %s",
             r->ctx->errstr[0] ? r->ctx->errstr : "read failed");
    failed(r, why);
    return -1;
  }
  return buffered_reply(r, reply);
}

bool ng_redis_send(ng_redis *r, int argc, const char **argv) {
  if (!r->ctx)
    return false;
  if (redisAppendCommandArgv(r->ctx, argc, argv, NULL) != REDIS_OK) {
    failed(r, "out of memory");
    return false;
  }
  /* Each write either sends bytes or fails (the socket has a send timeout): bounded. */
  int done = 0;
  while (!done)
    if (redisBufferWrite(r->ctx, &done) != REDIS_OK) {
      char why[160];
      snprintf(why, sizeof why, "%s: %s", argv[0],
               r->ctx->errstr[0] ? r->ctx->errstr : "write failed");
      failed(r, why);
      return false;
    }
  return true;
}

const redisReply *ng_redis_element(const redisReply *reply, size_t i) {
  if (!reply || reply->type != REDIS_REPLY_ARRAY || i >= reply->elements)
    return NULL;
  return reply->element[i];
}

const char *ng_redis_text(const redisReply *reply) {
  if (!reply || (reply->type != REDIS_REPLY_STRING && reply->type != REDIS_REPLY_STATUS))
    return NULL;
  return reply->str;
}

double ng_redis_number(const redisReply *reply, double fallback) {
  const char *s = ng_redis_text(reply);
  if (!s || !*s)
    return fallback;
  char *end;
  errno = 0;
  double v = strtod(s, &end);
  if (errno || *end || !isfinite(v))
    return fallback;
  return v;
}

bool ng_redis_error_is(const redisReply *reply, const char *code) {
  if (!reply || reply->type != REDIS_REPLY_ERROR || !reply->str)
    return false;
  size_t n = strlen(code);
  return strncmp(reply->str, code, n) == 0 && (reply->str[n] == ' ' || reply->str[n] == '\0');
}

/* Element i of push as a string (its bytes and length), or false. */
static bool push_string(const redisReply *push, size_t i, const char **s, size_t *len) {
  const redisReply *e = ng_redis_element(push, i);
  if (!e || e->type != REDIS_REPLY_STRING || !e->str)
    return false;
  *s = e->str;
  *len = e->len;
  return true;
}

ng_redis_push ng_redis_push_decode(const redisReply *reply, const char **channel, const char **data,
                                   size_t *data_len) {
  const char *kind, *a, *b;
  size_t kind_len, a_len, b_len;
  if (!push_string(reply, 0, &kind, &kind_len))
    return NG_REDIS_PUSH_OTHER;
  if (kind_len == 7 && memcmp(kind, "message", 7) == 0 && reply->elements == 3 &&
      push_string(reply, 1, &a, &a_len) && push_string(reply, 2, &b, &b_len)) {
    if (channel)
      *channel = a;
    if (data)
      *data = b;
    if (data_len)
      *data_len = b_len;
    return NG_REDIS_PUSH_MESSAGE;
  }
  if (kind_len == 9 && memcmp(kind, "subscribe", 9) == 0 && reply->elements == 3 &&
      push_string(reply, 1, &a, &a_len) && reply->element[2]->type == REDIS_REPLY_INTEGER) {
    if (channel)
      *channel = a;
    return NG_REDIS_PUSH_SUBSCRIBE;
  }
  if (kind_len == 4 && memcmp(kind, "pong", 4) == 0 && reply->elements == 2 &&
      push_string(reply, 1, &a, &a_len))
    return NG_REDIS_PUSH_PONG;
  return NG_REDIS_PUSH_OTHER;
}
