/* redis.h: a Redis connection for the job store (server/jobs_redis.c): redis:// URLs, a
 * hiredis context with connect and command timeouts that is re-established with backoff after a
 * failure, and the decoding of the replies the store reads. One ng_redis per thread (hiredis
 * contexts are not thread-safe), or one under the caller's mutex. */
#ifndef NG_SERVER_REDIS_H
#define NG_SERVER_REDIS_H

#include <stdbool.h>
#include <stddef.h>

#include <hiredis/hiredis.h>

/* A parsed redis:// URL. */
typedef struct ng_redis_url {
  char host[256];     /* a name, an IPv4 literal or an IPv6 literal (without its brackets) */
  unsigned port;      /* 1..65535; 6379 when the URL gives none */
  unsigned db;        /* the database SELECTed after connecting; 0 when the URL gives none */
  char user[128];     /* "" none (AUTH with the password alone) */
  char password[256]; /* "" none (no AUTH) */
} ng_redis_url;

/* Parses "redis://[[USER]:PASSWORD@]HOST[:PORT][/DB]" (HOST may be "[v6 literal]"; DB an
 * integer in [0, 1000000]; a trailing "/" is allowed). False with a one-line reason in err (size
 * errsize) for anything else: another scheme, an empty or over-long host, characters a host
 * cannot have, a port outside 1..65535, a DB that is not a plain integer, anything after it
 * (query strings included). Pure: no I/O. */
bool ng_redis_url_parse(const char *url, ng_redis_url *out, char *err, size_t errsize);

/* A connection: connected lazily by the first command, dropped on any transport error, and
 * retried no sooner than its backoff (0.1 s doubling to 2 s) allows. */
typedef struct ng_redis {
  ng_redis_url url;
  double timeout_s;  /* connect and command timeout (a blocking command must take less) */
  redisContext *ctx; /* NULL while disconnected */
  double retry_at;   /* ng_clock_s before which no connection is tried */
  double backoff_s;  /* the wait after the next failure */
  char err[200];     /* why the last command failed ("" none) */
} ng_redis;

/* Prepares r for url (copied) with timeout_s per connect and per command. Connects nothing. */
void ng_redis_init(ng_redis *r, const ng_redis_url *url, double timeout_s);

/* Runs one command of argc arguments (argv[i] of lens[i] bytes; lens NULL: NUL-terminated).
 * Returns the reply (free with freeReplyObject; an error reply is returned as such) or NULL when
 * the server cannot be reached now: not connected and still in backoff, the connection or
 * authentication failed, or the command timed out or the connection broke (the context is then
 * dropped, so the next call reconnects). r->err says why. */
redisReply *ng_redis_command(ng_redis *r, int argc, const char **argv, const size_t *lens);

/* Like ng_redis_command for n commands sent at once (pipelined): replies[i] for command i, all
 * NULL when the server cannot be reached (a partial pipeline is dropped whole). argcs[i],
 * argvs[i], lens[i] (lens or lens[i] NULL: NUL-terminated). True when replies were read. */
bool ng_redis_pipeline(ng_redis *r, size_t n, const int *argcs, const char *const *const *argvs,
                       const size_t *const *lens, redisReply **replies);

/* True while a context is open (the last command did not fail). */
bool ng_redis_connected(const ng_redis *r);

/* Closes the connection (harmless when closed). */
void ng_redis_close(ng_redis *r);

/* Drops the connection after a failure the caller found (a subscribed connection that stopped
 * answering), with the same backoff before the next connection as a failed command; why goes to
 * r->err. */
void ng_redis_fail(ng_redis *r, const char *why);

/* Subscribed connections (a thread of their own: a subscribed connection can send nothing but
 * (UN)SUBSCRIBE and PING). Connects when needed (the backoff applies), sends SUBSCRIBE channel
 * and reads its confirmation. True when subscribed; false when the server cannot be reached or
 * refused (the connection is then dropped and backs off; r->err says why). */
bool ng_redis_subscribe(ng_redis *r, const char *channel);

/* Waits at most wait_s seconds (ms resolution) for the next reply pushed on a subscribed
 * connection: 1 with it in *reply (free with freeReplyObject), 0 when none came in time, -1 when
 * the connection failed (dropped; r->err says why; it backs off as after a failed command). */
int ng_redis_receive(ng_redis *r, double wait_s, redisReply **reply);

/* Sends a command without reading its reply (PING on a subscribed connection, whose answer
 * comes through ng_redis_receive). False when not connected or the write failed (dropped). */
bool ng_redis_send(ng_redis *r, int argc, const char **argv);

/* Reply decoding (pure). The element i of an array reply (HMGET, XREADGROUP), or NULL when
 * reply is not an array or has no element i. */
const redisReply *ng_redis_element(const redisReply *reply, size_t i);

/* The value of a string reply as text (borrowed, NUL-terminated), or NULL for a reply that is
 * not a string or status (nil, integer, array, error, or NULL). */
const char *ng_redis_text(const redisReply *reply);

/* The value of a string reply holding a decimal number, or fallback when it is absent, not a
 * string or not a finite number in full. */
double ng_redis_number(const redisReply *reply, double fallback);

/* True when reply is an error reply whose message starts with code ("NOGROUP", "BUSYGROUP"). */
bool ng_redis_error_is(const redisReply *reply, const char *code);

/* What a subscribed connection received (RESP2 pushes are arrays whose first element names them).
 */
typedef enum ng_redis_push {
  NG_REDIS_PUSH_OTHER,     /* not a push this module reads (an error, a pattern message, junk) */
  NG_REDIS_PUSH_MESSAGE,   /* ["message", channel, data] */
  NG_REDIS_PUSH_SUBSCRIBE, /* ["subscribe", channel, count]: the confirmation of a SUBSCRIBE */
  NG_REDIS_PUSH_PONG       /* ["pong", data]: PING's answer on a subscribed connection */
} ng_redis_push;

/* Decodes a reply of a subscribed connection (pure). For a message, *channel and *data (borrowed
 * from reply, NUL-terminated; data may hold NULs, its length in *data_len) are set; for a
 * confirmation, *channel. Any other shape, wrong element types or counts included, is
 * NG_REDIS_PUSH_OTHER. channel, data and data_len may be NULL. */
ng_redis_push ng_redis_push_decode(const redisReply *reply, const char **channel, const char **data,
                                   size_t *data_len);

#endif
