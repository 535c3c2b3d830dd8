/* jobs_redis.c: the job store in Redis (see jobs_redis.h for the keys): Lua scripts for every
 * change a replica makes, consumer threads feeding the worker pool, a subscriber that wakes the
 * event streams of a job when a replica publishes its change, and a ticker that wakes them all
 * now and then in case a notification was lost. */
#include "jobs_redis.h"

#include <math.h>
#include <pthread.h>
#include <stdatomic.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/random.h>
#include <time.h>
#include <unistd.h>

#include <jansson.h>

#include "api/wire.h"
#include "base/clock.h"
#include "base/progress.h"
#include "jobview.h"
#include "log.h"
#include "redis.h"

#define K_INDEX "nashgrid:jobs"
#define K_FINISHED "nashgrid:finished"
#define K_BYTES "nashgrid:bytes"
#define K_SIZES "nashgrid:sizes"
#define K_QUEUE "nashgrid:queue"
#define K_JOB "nashgrid:job:"
#define GROUP "nashgrid"

#define COMMAND_TIMEOUT_S 1.5 /* a consumer's: longer than its blocking read */
/* The HTTP side's: its commands run on libmicrohttpd's polling thread, so a Redis that hangs
 * holds every request at most this long (then the connection backs off and requests answer 503
 * at once). */
#define FRONT_TIMEOUT_S 1.0
#define BLOCK_MS "500" /* a consumer's wait for a new entry */
#define PROGRESS_INTERVAL_S 0.2
/* Every script that changes a job a stream shows (its start, progress, end, cancellation or
 * hand-back) PUBLISHes the job's id on one channel per database, in the same script, so the
 * notification leaves Redis only once the change is there to be read (a script runs whole) and
 * no change is made without one. One shared channel, not one per job: each replica keeps one
 * subscription whatever it streams (no SUBSCRIBE and UNSUBSCRIBE per stream through the
 * subscribed connection's thread, no race between subscribing and the first read), Redis fans a
 * notification out to the replicas only, whatever the number of streams, and each replica wakes
 * the streams of that job from a table (WATCH_BUCKETS). The price is that every replica hears
 * every job's notifications, at most 1/PROGRESS_INTERVAL_S a second per running job, a few dozen
 * bytes each. The database is in the name because channels, unlike keys, are server-wide. */
#define CHANNEL_PREFIX "nashgrid:events:"
#define FALLBACK_S 1.0 /* while subscribed, every stream looks again this often all the same */
#define TICK_S 0.15    /* while not subscribed (Redis down, SUBSCRIBE refused), this often */
#define SUB_WAIT_S 0.1 /* the subscriber's wait for a message: its delay to see a stop */
#define SUB_PING_S 1.0 /* a subscription silent this long is PINGed (a dead peer is dropped) */
/* Waiting streams by a hash of their job's id: a notification wakes one bucket (a stream of
 * another job sharing it looks again, finds nothing new and waits again). A power of two. */
#define WATCH_BUCKETS 1024
#define IDLE_NAP_S 0.02         /* a consumer waiting for an idle worker */
#define DOWN_NAP_S 0.1          /* a consumer waiting for the server to come back */
#define DEAD_CONSUMER_S 3600.0  /* a consumer name unseen this long, holding nothing, is dropped */
#define FORGET_INTERVAL_S 300.0 /* how often the first consumer looks for them */

/* The pieces every script that makes room shares. KEYS[1..4]: index, finished, bytes, sizes. */
#define LUA_COMMON                                                                                 \
  "local P = '" K_JOB "'\n"                                                                        \
  "local function drop(id)\n"                                                                      \
  "  local b = redis.call('HGET', KEYS[4], id)\n"                                                  \
  "  if b then redis.call('DECRBY', KEYS[3], b) end\n"                                             \
  "  redis.call('HDEL', KEYS[4], id)\n"                                                            \
  "  redis.call('ZREM', KEYS[1], id)\n"                                                            \
  "  redis.call('ZREM', KEYS[2], id)\n"                                                            \
  "  redis.call('DEL', P .. id)\n"                                                                 \
  "end\n"                                                                                          \
  "local function prune(now, retention)\n"                                                         \
  "  local old = redis.call('ZRANGEBYSCORE', KEYS[2], '-inf', now - retention, 'LIMIT', 0, "       \
  "1000)\n"                                                                                        \
  "  for _, id in ipairs(old) do drop(id) end\n"                                                   \
  "end\n"                                                                                          \
  "local function room(more, bytes, maxjobs, maxbytes)\n"                                          \
  "  while redis.call('ZCARD', KEYS[1]) + more > maxjobs or\n"                                     \
  "        tonumber(redis.call('GET', KEYS[3]) or '0') + bytes > maxbytes do\n"                    \
  "    local o = redis.call('ZRANGE', KEYS[2], 0, 0)\n"                                            \
  "    if #o == 0 then return false end\n"                                                         \
  "    drop(o[1])\n"                                                                               \
  "  end\n"                                                                                        \
  "  return true\n"                                                                                \
  "end\n"

/* KEYS: index, finished, bytes, sizes, queue. ARGV: now, retention, max jobs, max bytes, id,
 * bytes, kind, request. 1 stored and queued, 0 full of unfinished jobs. */
static const char lua_submit[] = LUA_COMMON
    "prune(tonumber(ARGV[1]), tonumber(ARGV[2]))\n"
    "if not room(1, tonumber(ARGV[6]), tonumber(ARGV[3]), tonumber(ARGV[4])) then return 0 end\n"
    "local id = ARGV[5]\n"
    "redis.call('HSET', P .. id, 'kind', ARGV[7], 'request', ARGV[8], 'status', 'queued',\n"
    "  'created_at', ARGV[1], 'v', 1, 'attempts', 0, 'phase', 0, 'done', 0, 'total', 1,\n"
    "  'sweep_done', 0, 'sweep_total', 0, 'fraction', 0, 'owner', '')\n"
    "redis.call('ZADD', KEYS[1], ARGV[1], id)\n"
    "redis.call('HSET', KEYS[4], id, ARGV[6])\n"
    "redis.call('INCRBY', KEYS[3], ARGV[6])\n"
    "redis.call('XADD', KEYS[5], '*', 'id', id)\n"
    "return 1\n";

/* KEYS: index, finished, bytes, sizes. ARGV: now, retention. The jobs in the index. */
static const char lua_prune[] = LUA_COMMON "prune(tonumber(ARGV[1]), tonumber(ARGV[2]))\n"
                                           "return redis.call('ZCARD', KEYS[1])\n";

/* KEYS: job, finished, bytes, sizes. ARGV: owner, now, max attempts, problem when exhausted,
 * retention ms, id, channel. {'gone'} | {'finished'} | {'exhausted', n} | {'run', n, kind,
 * request}. */
static const char lua_start[] =
    "local st = redis.call('HGET', KEYS[1], 'status')\n"
    "if not st then return {'gone'} end\n"
    "if st ~= 'queued' and st ~= 'running' then return {'finished'} end\n"
    "local n = redis.call('HINCRBY', KEYS[1], 'attempts', 1)\n"
    "redis.call('HINCRBY', KEYS[1], 'v', 1)\n"
    "if n > tonumber(ARGV[3]) then\n"
    "  redis.call('HSET', KEYS[1], 'status', 'failed', 'problem', ARGV[4], 'finished_at', "
    "ARGV[2], 'owner', '')\n"
    "  redis.call('ZADD', KEYS[2], ARGV[2], ARGV[6])\n"
    "  redis.call('HINCRBY', KEYS[4], ARGV[6], #ARGV[4])\n"
    "  redis.call('INCRBY', KEYS[3], #ARGV[4])\n"
    "  redis.call('PEXPIRE', KEYS[1], ARGV[5])\n"
    "  redis.call('PUBLISH', ARGV[7], ARGV[6])\n"
    "  return {'exhausted', tostring(n)}\n"
    "end\n"
    "redis.call('HSET', KEYS[1], 'status', 'running', 'owner', ARGV[1], 'started_at', ARGV[2])\n"
    "redis.call('PUBLISH', ARGV[7], ARGV[6])\n"
    "local h = redis.call('HMGET', KEYS[1], 'kind', 'request')\n"
    "return {'run', tostring(n), h[1], h[2]}\n";

/* KEYS: job. ARGV: owner, phase, done, total, sweep done, sweep total, fraction, eta ('' none),
 * write ('1', published) or only look ('0'), channel, id. The status ('running' while the claim is
 * ours), 'lost' (another replica runs it) or 'gone'. The fraction stored never falls (a rerun
 * starts again from 0). */
static const char lua_progress[] =
    "local h = redis.call('HMGET', KEYS[1], 'status', 'owner', 'fraction')\n"
    "if not h[1] then return 'gone' end\n"
    "if h[1] ~= 'running' then return h[1] end\n"
    "if h[2] ~= ARGV[1] then return 'lost' end\n"
    "if ARGV[9] == '1' then\n"
    "  local f = tonumber(ARGV[7])\n"
    "  local old = tonumber(h[3] or '0') or 0\n"
    "  if old > f then f = old end\n"
    "  redis.call('HSET', KEYS[1], 'phase', ARGV[2], 'done', ARGV[3], 'total', ARGV[4],\n"
    "    'sweep_done', ARGV[5], 'sweep_total', ARGV[6], 'fraction', string.format('%.17g', f),\n"
    "    'eta_s', ARGV[8])\n"
    "  redis.call('HINCRBY', KEYS[1], 'v', 1)\n"
    "  redis.call('PUBLISH', ARGV[10], ARGV[11])\n"
    "end\n"
    "return 'running'\n";

/* KEYS: index, finished, bytes, sizes, job. ARGV: now, retention, max jobs, max bytes, id, owner,
 * status, 'result' | 'problem', text, retention ms, complete ('1': fraction 1), bytes charged,
 * channel. 'ok', 'full' (the text does not fit), 'lost', 'gone' or the status found. */
static const char lua_finish[] = LUA_COMMON
    "local h = redis.call('HMGET', KEYS[5], 'status', 'owner')\n"
    "if not h[1] then return 'gone' end\n"
    "if h[1] ~= 'running' then return h[1] end\n"
    "if h[2] ~= ARGV[6] then return 'lost' end\n"
    "local n = tonumber(ARGV[12])\n"
    "prune(tonumber(ARGV[1]), tonumber(ARGV[2]))\n"
    "if not room(0, n, tonumber(ARGV[3]), tonumber(ARGV[4])) then return 'full' end\n"
    "redis.call('HSET', KEYS[5], 'status', ARGV[7], ARGV[8], ARGV[9], 'finished_at', ARGV[1],\n"
    "  'owner', '', 'eta_s', '')\n"
    "if ARGV[11] == '1' then\n"
    "  redis.call('HSET', KEYS[5], 'fraction', 1, 'sweep_done',\n"
    "    redis.call('HGET', KEYS[5], 'sweep_total') or 0)\n"
    "end\n"
    "redis.call('HINCRBY', KEYS[5], 'v', 1)\n"
    "redis.call('ZADD', KEYS[2], ARGV[1], ARGV[5])\n"
    "redis.call('HINCRBY', KEYS[4], ARGV[5], n)\n"
    "redis.call('INCRBY', KEYS[3], n)\n"
    "redis.call('PEXPIRE', KEYS[5], ARGV[10])\n"
    "redis.call('PUBLISH', ARGV[13], ARGV[5])\n"
    "return 'ok'\n";

/* KEYS: job, finished. ARGV: now, id, retention ms, channel. 'ok', 'gone' or the finished
 * status. */
static const char lua_cancel[] =
    "local st = redis.call('HGET', KEYS[1], 'status')\n"
    "if not st then return 'gone' end\n"
    "if st ~= 'queued' and st ~= 'running' then return st end\n"
    "redis.call('HSET', KEYS[1], 'status', 'cancelled', 'finished_at', ARGV[1], 'owner', '',\n"
    "  'eta_s', '')\n"
    "redis.call('HINCRBY', KEYS[1], 'v', 1)\n"
    "redis.call('ZADD', KEYS[2], ARGV[1], ARGV[2])\n"
    "redis.call('PEXPIRE', KEYS[1], ARGV[3])\n"
    "redis.call('PUBLISH', ARGV[4], ARGV[2])\n"
    "return 'ok'\n";

/* KEYS: job, queue. ARGV: owner, id, channel. 1 when the job, still ours, is queued again. */
static const char lua_handback[] = "local h = redis.call('HMGET', KEYS[1], 'status', 'owner')\n"
                                   "if h[1] ~= 'running' or h[2] ~= ARGV[1] then return 0 end\n"
                                   "redis.call('HSET', KEYS[1], 'status', 'queued', 'owner', '')\n"
                                   "redis.call('HINCRBY', KEYS[1], 'attempts', -1)\n"
                                   "redis.call('HINCRBY', KEYS[1], 'v', 1)\n"
                                   "redis.call('XADD', KEYS[2], '*', 'id', ARGV[2])\n"
                                   "redis.call('PUBLISH', ARGV[3], ARGV[2])\n"
                                   "return 1\n";

/* The fields a job is read with (HMGET), in this order. */
enum {
  F_STATUS,
  F_KIND,
  F_CREATED,
  F_STARTED,
  F_FINISHED,
  F_PHASE,
  F_DONE,
  F_TOTAL,
  F_SWEEP_DONE,
  F_SWEEP_TOTAL,
  F_FRACTION,
  F_ETA,
  F_VERSION,
  F_RESULT,
  F_PROBLEM,
  F_COUNT
};
static const char *const job_fields[F_COUNT] = {
    "status",   "kind",  "created_at", "started_at", "finished_at",
    "phase",    "done",  "total",      "sweep_done", "sweep_total",
    "fraction", "eta_s", "v",          "result",     "problem"};
#define SUMMARY_FIELDS F_RESULT /* a list's jobs: without result and problem */

typedef struct consumer {
  struct ng_jobs_redis *store;
  char name[160]; /* unique per replica and thread */
  ng_redis conn;
  pthread_t thread;
  bool started;
  atomic_bool exited;
} consumer;

struct ng_jobs_redis {
  ng_jobs_config cfg;
  ng_api_config api;
  ng_pool *pool;
  ng_redis_url url;
  pthread_mutex_t front_lock; /* the connection of the HTTP side */
  ng_redis front;
  pthread_mutex_t lock; /* waiters, counters */
  pthread_cond_t tick;
  /* Under lock: the waiting streams by bucket_of(id), chained through their next; each
   * bucket's count of wake-ups and the count of wake-ups of every stream, which a stream reads
   * before it looks at its job, so that a notification during the look is not missed. */
  ng_job_waiter *watch[WATCH_BUCKETS];
  unsigned long woken[WATCH_BUCKETS];
  unsigned long woken_all;
  atomic_bool stopping;
  pthread_t ticker;
  bool ticker_started;
  atomic_bool ticker_exited;
  char channel[48]; /* CHANNEL_PREFIX and the database */
  ng_redis sub;     /* the subscriber's connection */
  pthread_t subscriber;
  bool subscriber_started;
  atomic_bool subscriber_exited;
  atomic_bool subscribed;
  unsigned nconsumers;
  consumer *consumers;
  /* Under lock: what this replica did since it started. */
  unsigned long by_status[NG_JOB_STATUS_COUNT];
  double duration_sum_s[NG_JOB_STATUS_COUNT];
  unsigned long reclaims, refused, handed_back, exhausted;
  unsigned long notifications; /* messages the subscriber received */
};

static double wall_s(void) {
  struct timespec t;
  clock_gettime(CLOCK_REALTIME, &t);
  return (double)t.tv_sec + (double)t.tv_nsec * 1e-9;
}

static void nap(double s) {
  struct timespec t = {(time_t)s, (long)((s - (double)(time_t)s) * 1e9)};
  nanosleep(&t, NULL);
}

static void count_status(ng_jobs_redis *r, ng_job_status s, double run_s) {
  pthread_mutex_lock(&r->lock);
  r->by_status[s]++;
  r->duration_sum_s[s] += run_s;
  pthread_mutex_unlock(&r->lock);
}

/* One log line per state change this replica makes. */
static void log_state(const char *id, const char *kind, const char *status, json_t *extra) {
  json_t *fields =
      json_pack("{s:s, s:s, s:s}", "id", id, "kind", kind ? kind : "", "status", status);
  if (fields && extra)
    json_object_update(fields, extra);
  json_decref(extra);
  ng_log_event(NG_LOG_INFO, "job", fields);
}

/* EVAL script with nkeys keys and nargs arguments (lens NULL: NUL-terminated). NULL when the
 * server cannot be reached or out of memory. */
static redisReply *eval(ng_redis *c, const char *script, int nkeys, const char *const *keys,
                        int nargs, const char *const *args, const size_t *lens) {
  int argc = 3 + nkeys + nargs;
  const char *argv[40];
  size_t argl[40];
  if (argc > 40)
    return NULL;
  char nk[16];
  snprintf(nk, sizeof nk, "%d", nkeys);
  argv[0] = "EVAL";
  argv[1] = script;
  argv[2] = nk;
  for (int i = 0; i < nkeys; i++)
    argv[3 + i] = keys[i];
  for (int i = 0; i < nargs; i++)
    argv[3 + nkeys + i] = args[i];
  for (int i = 0; i < argc; i++) {
    int a = i - 3 - nkeys;
    argl[i] = a >= 0 && lens ? lens[a] : strlen(argv[i]);
  }
  return ng_redis_command(c, argc, argv, argl);
}

static const char *reply_text(const redisReply *reply) {
  const char *s = ng_redis_text(reply);
  return s ? s : "";
}

static void unreachable(ng_redis *c, ng_api_response *out) {
  char detail[300];
  snprintf(detail, sizeof detail, "the job store cannot be reached (%.200s); retry later",
           c->err[0] ? c->err : "no connection");
  ng_wire_problem(503, detail, out);
}

static void format_double(char *buf, size_t size, double v) {
  snprintf(buf, size, "%.6f", v);
}

static void wake_job(ng_jobs_redis *r, const char *id);

/* --- the HTTP side --------------------------------------------------------------------------- */

/* A job's view from an HMGET of job_fields (n of them); result parsed into *result (a new
 * reference or NULL). False when the job is missing or its status unreadable. */
static bool view_of(const redisReply *h, size_t n, const char *id, ng_job_view *v,
                    ng_job_progress *p, char *kind, size_t kind_size, json_t **result) {
  *result = NULL;
  if (!ng_job_status_parse(ng_redis_text(ng_redis_element(h, F_STATUS)), &v->status))
    return false;
  snprintf(kind, kind_size, "%s", reply_text(ng_redis_element(h, F_KIND)));
  ng_job_progress_init(p);
  double phase = ng_redis_number(ng_redis_element(h, F_PHASE), 0);
  if (phase >= 0 && phase < NG_PHASE_COUNT)
    p->phase = (ng_phase)phase;
  p->done = (size_t)ng_redis_number(ng_redis_element(h, F_DONE), 0);
  p->total = (size_t)ng_redis_number(ng_redis_element(h, F_TOTAL), 1);
  if (p->total < 1)
    p->total = 1;
  p->sweep_done = (size_t)ng_redis_number(ng_redis_element(h, F_SWEEP_DONE), 0);
  p->sweep_total = (size_t)ng_redis_number(ng_redis_element(h, F_SWEEP_TOTAL), 0);
  p->fraction = ng_redis_number(ng_redis_element(h, F_FRACTION), 0);
  v->id = id;
  v->kind = kind;
  v->progress = p;
  v->eta_s = ng_redis_number(ng_redis_element(h, F_ETA), NAN);
  v->created_at = ng_redis_number(ng_redis_element(h, F_CREATED), 0);
  v->started_at = ng_redis_number(ng_redis_element(h, F_STARTED), 0);
  v->finished_at = ng_redis_number(ng_redis_element(h, F_FINISHED), 0);
  v->result = NULL;
  if (n > F_PROBLEM) {
    const char *text =
        ng_redis_text(ng_redis_element(h, v->status == NG_JOB_SUCCEEDED ? F_RESULT : F_PROBLEM));
    if (text && *text)
      *result = json_loads(text, JSON_DECODE_ANY, NULL);
    v->result = *result;
  }
  return true;
}

/* HMGET of the first n job_fields of id on the front connection (its lock held). */
static redisReply *read_job(ng_jobs_redis *r, const char *id, size_t n) {
  char key[64];
  snprintf(key, sizeof key, K_JOB "%s", id);
  const char *argv[2 + F_COUNT] = {"HMGET", key};
  for (size_t i = 0; i < n; i++)
    argv[2 + i] = job_fields[i];
  return ng_redis_command(&r->front, (int)(2 + n), argv, NULL);
}

/* The job id as JSON (full or a summary) into out: 200, 404 or 503. *version its v. */
static void answer_job(ng_jobs_redis *r, const char *id, bool full, int ok_status,
                       ng_api_response *out, unsigned long *version, ng_job_status *status) {
  pthread_mutex_lock(&r->front_lock);
  redisReply *h = read_job(r, id, full ? F_COUNT : SUMMARY_FIELDS);
  if (!h || h->type == REDIS_REPLY_ERROR) {
    if (h)
      snprintf(r->front.err, sizeof r->front.err, "%s", h->str);
    unreachable(&r->front, out);
    pthread_mutex_unlock(&r->front_lock);
    freeReplyObject(h);
    return;
  }
  pthread_mutex_unlock(&r->front_lock);
  ng_job_view v;
  ng_job_progress p;
  char kind[32];
  json_t *result = NULL;
  if (!view_of(h, full ? F_COUNT : SUMMARY_FIELDS, id, &v, &p, kind, sizeof kind, &result)) {
    freeReplyObject(h);
    ng_wire_problem(404, "no job with this id (unknown, or dropped after its retention)", out);
    return;
  }
  if (version)
    *version = (unsigned long)ng_redis_number(ng_redis_element(h, F_VERSION), 0);
  if (status)
    *status = v.status;
  freeReplyObject(h);
  json_t *o = ng_job_view_json(&v, full);
  json_decref(result);
  out->status = o ? ok_status : 500;
  out->problem = false;
  out->body = o;
}

static bool random_hex(char *out, size_t nbytes) {
  unsigned char b[16];
  if (nbytes > sizeof b || getrandom(b, nbytes, 0) != (ssize_t)nbytes)
    return false;
  for (size_t i = 0; i < nbytes; i++)
    snprintf(out + 2 * i, 3, "%02x", b[i]);
  return true;
}

void ng_jobs_redis_submit(ng_jobs_redis *r, const char *id, const char *kind,
                          ng_api_job_request *req, ng_api_response *out, bool *retry_after) {
  *retry_after = false;
  char now[32], retention[32], max_jobs[32], max_bytes[32], bytes[32];
  double created = wall_s();
  format_double(now, sizeof now, created);
  format_double(retention, sizeof retention, r->cfg.retention_s);
  snprintf(max_jobs, sizeof max_jobs, "%u", r->cfg.max_jobs);
  snprintf(max_bytes, sizeof max_bytes, "%zu", r->cfg.max_bytes);
  snprintf(bytes, sizeof bytes, "%zu", req->request_len);
  const char *keys[] = {K_INDEX, K_FINISHED, K_BYTES, K_SIZES, K_QUEUE};
  const char *args[] = {now, retention, max_jobs, max_bytes, id, bytes, kind, req->request};
  size_t lens[8];
  for (int i = 0; i < 8; i++)
    lens[i] = i == 7 ? req->request_len : strlen(args[i]);
  pthread_mutex_lock(&r->front_lock);
  redisReply *reply = eval(&r->front, lua_submit, 5, keys, 8, args, lens);
  if (!reply || reply->type != REDIS_REPLY_INTEGER) {
    if (reply && reply->str)
      snprintf(r->front.err, sizeof r->front.err, "%s", reply->str);
    unreachable(&r->front, out);
    pthread_mutex_unlock(&r->front_lock);
    freeReplyObject(reply);
    ng_api_job_request_free(req);
    *retry_after = true;
    pthread_mutex_lock(&r->lock);
    r->refused++;
    pthread_mutex_unlock(&r->lock);
    return;
  }
  pthread_mutex_unlock(&r->front_lock);
  bool stored = reply->integer == 1;
  freeReplyObject(reply);
  ng_api_job_request_free(req);
  if (!stored) {
    pthread_mutex_lock(&r->lock);
    r->refused++;
    pthread_mutex_unlock(&r->lock);
    *retry_after = true;
    ng_wire_problem(503, "the job store is full of unfinished jobs; retry later", out);
    return;
  }
  count_status(r, NG_JOB_QUEUED, 0.0);
  log_state(id, kind, "queued", NULL);
  ng_job_progress p;
  ng_job_progress_init(&p);
  ng_job_view v = {id, kind, NG_JOB_QUEUED, &p, NAN, created, 0, 0, NULL};
  json_t *o = ng_job_view_json(&v, true);
  out->status = o ? 202 : 500;
  out->problem = false;
  out->body = o;
}

void ng_jobs_redis_get(ng_jobs_redis *r, const char *id, ng_api_response *out) {
  answer_job(r, id, true, 200, out, NULL, NULL);
}

void ng_jobs_redis_list(ng_jobs_redis *r, long limit, ng_api_response *out) {
  char now[32], retention[32], stop[32];
  format_double(now, sizeof now, wall_s());
  format_double(retention, sizeof retention, r->cfg.retention_s);
  snprintf(stop, sizeof stop, "%ld", limit - 1);
  const char *keys[] = {K_INDEX, K_FINISHED, K_BYTES, K_SIZES};
  const char *args[] = {now, retention};
  pthread_mutex_lock(&r->front_lock);
  redisReply *count = eval(&r->front, lua_prune, 4, keys, 2, args, NULL);
  redisReply *ids =
      count && count->type == REDIS_REPLY_INTEGER
          ? ng_redis_command(&r->front, 4, (const char *[]){"ZREVRANGE", K_INDEX, "0", stop}, NULL)
          : NULL;
  if (!ids || ids->type != REDIS_REPLY_ARRAY) {
    unreachable(&r->front, out);
    pthread_mutex_unlock(&r->front_lock);
    freeReplyObject(count);
    freeReplyObject(ids);
    return;
  }
  size_t n = ids->elements;
  redisReply **replies = n ? calloc(n, sizeof *replies) : NULL;
  int *argcs = n ? calloc(n, sizeof *argcs) : NULL;
  const char ***argvs = n ? calloc(n, sizeof *argvs) : NULL;
  char(*keybuf)[64] = n ? calloc(n, sizeof *keybuf) : NULL;
  const char **flat = n ? calloc(n * (2 + SUMMARY_FIELDS), sizeof *flat) : NULL;
  bool ok = !n || (replies && argcs && argvs && keybuf && flat);
  for (size_t i = 0; ok && i < n; i++) {
    snprintf(keybuf[i], sizeof keybuf[i], K_JOB "%s", reply_text(ids->element[i]));
    const char **a = flat + i * (2 + SUMMARY_FIELDS);
    a[0] = "HMGET";
    a[1] = keybuf[i];
    for (size_t f = 0; f < SUMMARY_FIELDS; f++)
      a[2 + f] = job_fields[f];
    argvs[i] = a;
    argcs[i] = 2 + SUMMARY_FIELDS;
  }
  if (ok && n)
    ok = ng_redis_pipeline(&r->front, n, argcs, (const char *const *const *)argvs, NULL, replies);
  json_t *list = ok ? json_array() : NULL;
  long long total = count->integer;
  for (size_t i = 0; list && i < n; i++) {
    ng_job_view v;
    ng_job_progress p;
    char kind[32];
    json_t *result;
    const char *id = reply_text(ids->element[i]);
    if (!view_of(replies[i], SUMMARY_FIELDS, id, &v, &p, kind, sizeof kind, &result)) {
      /* Expired before the index was pruned: it goes from the index now. */
      redisReply *z = ng_redis_command(&r->front, 3, (const char *[]){"ZREM", K_INDEX, id}, NULL);
      freeReplyObject(z);
      total--;
      continue;
    }
    json_array_append_new(list, ng_job_view_json(&v, false));
  }
  if (!ok)
    unreachable(&r->front, out);
  pthread_mutex_unlock(&r->front_lock);
  for (size_t i = 0; replies && i < n; i++)
    freeReplyObject(replies[i]);
  free(replies);
  free(argcs);
  free(argvs);
  free(keybuf);
  free(flat);
  freeReplyObject(ids);
  freeReplyObject(count);
  if (!ok)
    return;
  json_t *o = list ? json_pack("{s:o, s:I, s:i}", "jobs", list, "count",
                               (json_int_t)(total < 0 ? 0 : total), "limit", (int)limit)
                   : NULL;
  out->status = o ? 200 : 500;
  out->problem = false;
  out->body = o;
}

void ng_jobs_redis_cancel(ng_jobs_redis *r, const char *id, ng_api_response *out) {
  char key[64], now[32], ttl[32];
  snprintf(key, sizeof key, K_JOB "%s", id);
  format_double(now, sizeof now, wall_s());
  snprintf(ttl, sizeof ttl, "%.0f", ceil(r->cfg.retention_s * 1e3));
  const char *keys[] = {key, K_FINISHED};
  const char *args[] = {now, id, ttl, r->channel};
  pthread_mutex_lock(&r->front_lock);
  redisReply *reply = eval(&r->front, lua_cancel, 2, keys, 4, args, NULL);
  const char *st = ng_redis_text(reply);
  if (!st) {
    unreachable(&r->front, out);
    pthread_mutex_unlock(&r->front_lock);
    freeReplyObject(reply);
    return;
  }
  pthread_mutex_unlock(&r->front_lock);
  if (strcmp(st, "gone") == 0) {
    ng_wire_problem(404, "no job with this id (unknown, or dropped after its retention)", out);
  } else if (strcmp(st, "ok") != 0) {
    char detail[120];
    snprintf(detail, sizeof detail, "the job has already %s; there is nothing to cancel", st);
    ng_wire_problem(409, detail, out);
  } else {
    count_status(r, NG_JOB_CANCELLED, 0.0);
    log_state(id, NULL, "cancelled", NULL);
    wake_job(r, id);
    answer_job(r, id, true, 200, out, NULL, NULL);
  }
  freeReplyObject(reply);
}

int ng_jobs_redis_exists(ng_jobs_redis *r, const char *id) {
  char key[64];
  snprintf(key, sizeof key, K_JOB "%s", id);
  pthread_mutex_lock(&r->front_lock);
  redisReply *reply = ng_redis_command(&r->front, 2, (const char *[]){"EXISTS", key}, NULL);
  pthread_mutex_unlock(&r->front_lock);
  int found = reply && reply->type == REDIS_REPLY_INTEGER ? reply->integer > 0 : -1;
  freeReplyObject(reply);
  return found;
}

bool ng_jobs_redis_ready(ng_jobs_redis *r) {
  pthread_mutex_lock(&r->front_lock);
  redisReply *reply = ng_redis_command(&r->front, 1, (const char *[]){"PING"}, NULL);
  pthread_mutex_unlock(&r->front_lock);
  bool ok = reply && reply->type == REDIS_REPLY_STATUS;
  freeReplyObject(reply);
  return ok;
}

bool ng_jobs_redis_metrics(ng_jobs_redis *r, char **buf, size_t *len) {
  static const char *const xlen[] = {"XLEN", K_QUEUE};
  static const char *const xpending[] = {"XPENDING", K_QUEUE, GROUP};
  static const char *const zindex[] = {"ZCARD", K_INDEX};
  static const char *const zfinished[] = {"ZCARD", K_FINISHED};
  static const char *const bytes[] = {"GET", K_BYTES};
  const char *const *argvs[] = {xlen, xpending, zindex, zfinished, bytes};
  const int argcs[] = {2, 3, 2, 2, 2};
  redisReply *replies[5];
  pthread_mutex_lock(&r->front_lock);
  bool up = ng_redis_pipeline(&r->front, 5, argcs, argvs, NULL, replies);
  pthread_mutex_unlock(&r->front_lock);
  long long in_stream = up && replies[0]->type == REDIS_REPLY_INTEGER ? replies[0]->integer : 0;
  const redisReply *pc = ng_redis_element(replies[1], 0);
  long long claimed = pc && pc->type == REDIS_REPLY_INTEGER ? pc->integer : 0;
  long long stored = up && replies[2]->type == REDIS_REPLY_INTEGER ? replies[2]->integer : 0;
  long long finished = up && replies[3]->type == REDIS_REPLY_INTEGER ? replies[3]->integer : 0;
  double store_bytes = up ? ng_redis_number(replies[4], 0) : 0;
  for (int i = 0; i < 5; i++)
    freeReplyObject(replies[i]);
  long long queued = in_stream > claimed ? in_stream - claimed : 0;
  pthread_mutex_lock(&r->lock);
  bool ok =
      ng_job_appendf(buf, len,
                     "# HELP nashgrid_job_store_up Whether the shared job store (Redis) answered.\n"
                     "# TYPE nashgrid_job_store_up gauge\n"
                     "nashgrid_job_store_up %d\n"
                     "# HELP nashgrid_jobs Jobs in the shared store by status, as far as the queue "
                     "tells them apart (claimed jobs count as running).\n"
                     "# TYPE nashgrid_jobs gauge\n"
                     "nashgrid_jobs{status=\"queued\"} %lld\n"
                     "nashgrid_jobs{status=\"running\"} %lld\n"
                     "nashgrid_jobs{status=\"finished\"} %lld\n"
                     "# HELP nashgrid_job_queue_depth Jobs in the shared queue not claimed by a "
                     "replica.\n"
                     "# TYPE nashgrid_job_queue_depth gauge\n"
                     "nashgrid_job_queue_depth %lld\n"
                     "# HELP nashgrid_job_store_jobs Jobs the shared store holds.\n"
                     "# TYPE nashgrid_job_store_jobs gauge\n"
                     "nashgrid_job_store_jobs %lld\n"
                     "# HELP nashgrid_job_store_bytes Requests and answers the store holds.\n"
                     "# TYPE nashgrid_job_store_bytes gauge\n"
                     "nashgrid_job_store_bytes %.0f\n",
                     up ? 1 : 0, queued, claimed, finished, queued, stored, store_bytes);
  ok = ok && ng_job_appendf(buf, len,
                            "# HELP nashgrid_jobs_total Jobs that reached each status through this "
                            "replica since start.\n"
                            "# TYPE nashgrid_jobs_total counter\n");
  for (int s = 0; ok && s < NG_JOB_STATUS_COUNT; s++)
    ok = ng_job_appendf(buf, len, "nashgrid_jobs_total{status=\"%s\"} %lu\n",
                        ng_job_status_names[s], r->by_status[s]);
  ok = ok &&
       ng_job_appendf(buf, len,
                      "# HELP nashgrid_job_duration_seconds Running time of the jobs this replica "
                      "finished.\n"
                      "# TYPE nashgrid_job_duration_seconds summary\n");
  for (int s = NG_JOB_SUCCEEDED; ok && s < NG_JOB_FAILED + 1; s++)
    ok = ng_job_appendf(buf, len,
                        "nashgrid_job_duration_seconds_sum{status=\"%s\"} %.6f\n"
                        "nashgrid_job_duration_seconds_count{status=\"%s\"} %lu\n",
                        ng_job_status_names[s], r->duration_sum_s[s], ng_job_status_names[s],
                        r->by_status[s]);
  ok = ok &&
       ng_job_appendf(buf, len,
                      "# HELP nashgrid_job_reclaims_total Jobs this replica took over from a "
                      "replica that stopped refreshing its claim.\n"
                      "# TYPE nashgrid_job_reclaims_total counter\n"
                      "nashgrid_job_reclaims_total %lu\n"
                      "# HELP nashgrid_job_handbacks_total Running jobs this replica queued again "
                      "when it shut down.\n"
                      "# TYPE nashgrid_job_handbacks_total counter\n"
                      "nashgrid_job_handbacks_total %lu\n"
                      "# HELP nashgrid_jobs_exhausted_total Jobs failed here because they were "
                      "reclaimed too often.\n"
                      "# TYPE nashgrid_jobs_exhausted_total counter\n"
                      "nashgrid_jobs_exhausted_total %lu\n"
                      "# HELP nashgrid_jobs_refused_total Jobs refused with 503 (store full or "
                      "unreachable).\n"
                      "# TYPE nashgrid_jobs_refused_total counter\n"
                      "nashgrid_jobs_refused_total %lu\n",
                      r->reclaims, r->handed_back, r->exhausted, r->refused);
  ok = ok && ng_job_appendf(buf, len,
                            "# HELP nashgrid_job_events_subscribed Whether this replica hears the "
                            "notifications of job changes (else its streams look every 0.15 s).\n"
                            "# TYPE nashgrid_job_events_subscribed gauge\n"
                            "nashgrid_job_events_subscribed %d\n"
                            "# HELP nashgrid_job_notifications_total Notifications of job changes "
                            "this replica heard.\n"
                            "# TYPE nashgrid_job_notifications_total counter\n"
                            "nashgrid_job_notifications_total %lu\n",
                            atomic_load(&r->subscribed) ? 1 : 0, r->notifications);
  pthread_mutex_unlock(&r->lock);
  return ok;
}

/* --- event streams --------------------------------------------------------------------------- */

/* The watch bucket of a job id (FNV-1a: ids are random, but a message need not be one). */
static size_t bucket_of(const char *id, size_t len) {
  uint32_t h = 2166136261u;
  for (size_t i = 0; i < len; i++)
    h = (h ^ (unsigned char)id[i]) * 16777619u;
  return h & (WATCH_BUCKETS - 1);
}

char *ng_jobs_redis_next_event(ng_jobs_redis *r, const char *id, unsigned long *seen, bool *final,
                               ng_job_waiter *w, size_t *len) {
  *final = false;
  *len = 0;
  if (atomic_load(&r->stopping)) {
    *len = 1;
    return NULL;
  }
  size_t b = bucket_of(id, strlen(id));
  pthread_mutex_lock(&r->lock);
  unsigned long before = r->woken[b] + r->woken_all;
  pthread_mutex_unlock(&r->lock);
  pthread_mutex_lock(&r->front_lock);
  redisReply *h = read_job(r, id, F_COUNT);
  pthread_mutex_unlock(&r->front_lock);
  unsigned long version = (unsigned long)ng_redis_number(ng_redis_element(h, F_VERSION), 0);
  ng_job_status status = NG_JOB_QUEUED;
  bool known = ng_job_status_parse(ng_redis_text(ng_redis_element(h, F_STATUS)), &status);
  if (h && h->type == REDIS_REPLY_ARRAY && !known) {
    freeReplyObject(h); /* gone (expired or the store was emptied): the stream ends */
    *len = 1;
    return NULL;
  }
  if (!h || h->type != REDIS_REPLY_ARRAY || (version == *seen && !ng_job_finished(status))) {
    /* Nothing new, or the store cannot be reached now: wait for the job's next notification
     * (or the next tick). */
    freeReplyObject(h);
    pthread_mutex_lock(&r->lock);
    if (!w->waiting) {
      w->waiting = true;
      w->next = r->watch[b];
      r->watch[b] = w;
      w->suspend(w->arg);
      if (r->woken[b] + r->woken_all != before) {
        /* Notified while it looked: what it read may be older than the notification. */
        r->watch[b] = w->next;
        w->waiting = false;
        w->next = NULL;
        w->resume(w->arg);
      }
    }
    pthread_mutex_unlock(&r->lock);
    return NULL;
  }
  ng_job_view v;
  ng_job_progress p;
  char kind[32];
  json_t *result = NULL;
  view_of(h, F_COUNT, id, &v, &p, kind, sizeof kind, &result);
  freeReplyObject(h);
  *final = ng_job_finished(status);
  json_t *o = ng_job_view_json(&v, *final);
  json_decref(result);
  char *text = ng_job_event_text(o, version, *final, len);
  if (text)
    *seen = version;
  return text;
}

void ng_jobs_redis_unwatch(ng_jobs_redis *r, const char *id, ng_job_waiter *w) {
  pthread_mutex_lock(&r->lock);
  for (ng_job_waiter **pp = &r->watch[bucket_of(id, strlen(id))]; *pp; pp = &(*pp)->next)
    if (*pp == w) {
      *pp = w->next;
      break;
    }
  w->waiting = false;
  w->next = NULL;
  pthread_mutex_unlock(&r->lock);
}

/* Resumes the waiting streams of bucket b (under lock). */
static void wake_bucket_locked(ng_jobs_redis *r, size_t b) {
  r->woken[b]++;
  for (ng_job_waiter *w = r->watch[b], *next; w; w = next) {
    next = w->next;
    w->waiting = false;
    w->next = NULL;
    w->resume(w->arg);
  }
  r->watch[b] = NULL;
}

/* Resumes every waiting stream (under lock). */
static void wake_all_locked(ng_jobs_redis *r) {
  r->woken_all++;
  for (size_t b = 0; b < WATCH_BUCKETS; b++)
    if (r->watch[b])
      wake_bucket_locked(r, b);
}

/* Resumes the waiting streams of job id (and of the jobs sharing its bucket) now: this replica
 * changed it, so its own streams need not wait for the notification to come back. */
static void wake_job(ng_jobs_redis *r, const char *id) {
  pthread_mutex_lock(&r->lock);
  wake_bucket_locked(r, bucket_of(id, strlen(id)));
  pthread_mutex_unlock(&r->lock);
}

/* The fallback: every stream looks again every FALLBACK_S while subscribed (a notification lost
 * between a reconnection and the resubscription costs at most that), every TICK_S while not. */
static void *ticker_main(void *arg) {
  ng_jobs_redis *r = arg;
  pthread_mutex_lock(&r->lock);
  while (!atomic_load(&r->stopping)) {
    double period_s = atomic_load(&r->subscribed) ? FALLBACK_S : TICK_S;
    struct timespec until;
    clock_gettime(CLOCK_REALTIME, &until);
    long ns = until.tv_nsec + (long)(period_s * 1e9);
    until.tv_sec += ns / 1000000000L;
    until.tv_nsec = ns % 1000000000L;
    pthread_cond_timedwait(&r->tick, &r->lock, &until);
    wake_all_locked(r);
  }
  wake_all_locked(r);
  pthread_mutex_unlock(&r->lock);
  atomic_store(&r->ticker_exited, true);
  return NULL;
}

/* Records whether the subscription is up, with a log line when that changes (and for the first
 * failure). A subscription (re)established wakes every stream: notifications published while it
 * was down are lost. The ticker is told, so its period follows. */
static void set_subscribed(ng_jobs_redis *r, bool on, bool *told) {
  bool was = atomic_exchange(&r->subscribed, on);
  if (was != on || (!on && !*told)) {
    json_t *f = json_pack("{s:s, s:b}", "channel", r->channel, "subscribed", on);
    if (f && !on)
      json_object_set_new(f, "reason", json_string(r->sub.err[0] ? r->sub.err : "stopping"));
    ng_log_event(on ? NG_LOG_INFO : NG_LOG_WARN, "job_events", f);
    *told = true;
  }
  pthread_mutex_lock(&r->lock);
  if (on && !was)
    wake_all_locked(r);
  if (on != was)
    pthread_cond_broadcast(&r->tick);
  pthread_mutex_unlock(&r->lock);
}

/* Reads the subscription until it fails or the store stops: each message (a job id) wakes that
 * job's streams; a subscription silent for SUB_PING_S is PINGed and dropped when the answer does
 * not come within the connection's timeout. */
static void listen_subscription(ng_jobs_redis *r) {
  double heard = ng_clock_s(), pinged = 0.0;
  while (!atomic_load(&r->stopping)) {
    redisReply *m = NULL;
    int got = ng_redis_receive(&r->sub, SUB_WAIT_S, &m);
    if (got < 0)
      return;
    double t = ng_clock_s();
    if (got > 0) {
      heard = t;
      pinged = 0.0;
      const char *data = NULL;
      size_t n = 0;
      if (ng_redis_push_decode(m, NULL, &data, &n) == NG_REDIS_PUSH_MESSAGE && n == NG_JOB_ID_LEN) {
        pthread_mutex_lock(&r->lock);
        r->notifications++;
        wake_bucket_locked(r, bucket_of(data, n));
        pthread_mutex_unlock(&r->lock);
      }
      freeReplyObject(m);
    } else if (pinged == 0.0 && t - heard >= SUB_PING_S) {
      if (!ng_redis_send(&r->sub, 1, (const char *[]){"PING"}))
        return;
      pinged = t;
    } else if (pinged > 0.0 && t - pinged > r->sub.timeout_s) {
      ng_redis_fail(&r->sub, "the subscription did not answer PING");
      return;
    }
  }
}

/* The subscriber thread: subscribes (reconnecting with the connection's backoff) and listens. */
static void *subscriber_main(void *arg) {
  ng_jobs_redis *r = arg;
  bool told = false;
  while (!atomic_load(&r->stopping)) {
    if (!ng_redis_subscribe(&r->sub, r->channel)) {
      set_subscribed(r, false, &told);
      nap(DOWN_NAP_S);
      continue;
    }
    set_subscribed(r, true, &told);
    listen_subscription(r);
    if (!atomic_load(&r->stopping))
      set_subscribed(r, false, &told);
  }
  ng_redis_close(&r->sub);
  atomic_store(&r->subscribed, false);
  atomic_store(&r->subscriber_exited, true);
  return NULL;
}

/* --- consumers ------------------------------------------------------------------------------- */

/* A job running here: the worker writes progress and the answer, the consumer reads them. */
typedef struct run {
  const ng_wire_endpoint *endpoint;
  const char *request;
  size_t request_len;
  const ng_api_config *api;
  pthread_mutex_t mu;
  pthread_cond_t cond;
  ng_job_progress progress;
  bool changed, finished;
  atomic_bool cancel;
  ng_api_response resp;
} run;

static void run_progress(void *user, ng_phase phase, size_t done, size_t total) {
  run *j = user;
  pthread_mutex_lock(&j->mu);
  ng_job_progress_update(&j->progress, phase, done, total, ng_clock_s());
  j->changed = true;
  pthread_mutex_unlock(&j->mu);
}

static void run_work(void *arg) {
  run *j = arg;
  ng_progress ctx = {0};
  ctx.report = run_progress;
  ctx.user = j;
  ctx.cancel = &j->cancel;
  ng_progress_bind(&ctx);
  ng_wire_handle(j->endpoint, j->request, j->request_len, j->api, &j->resp);
  ng_progress_bind(NULL);
}

static void run_done(void *arg) {
  run *j = arg;
  pthread_mutex_lock(&j->mu);
  j->finished = true;
  pthread_cond_signal(&j->cond);
  pthread_mutex_unlock(&j->mu);
}

/* XACK and XDEL of a finished entry: it leaves the queue for good. */
static void ack(consumer *c, const char *entry) {
  redisReply *a =
      ng_redis_command(&c->conn, 4, (const char *[]){"XACK", K_QUEUE, GROUP, entry}, NULL);
  freeReplyObject(a);
  a = ng_redis_command(&c->conn, 3, (const char *[]){"XDEL", K_QUEUE, entry}, NULL);
  freeReplyObject(a);
}

/* Resets the idle time of our claim on entry, so no replica takes it over. */
static void heartbeat(consumer *c, const char *entry) {
  redisReply *a = ng_redis_command(
      &c->conn, 7, (const char *[]){"XCLAIM", K_QUEUE, GROUP, c->name, "0", entry, "JUSTID"}, NULL);
  freeReplyObject(a);
}

/* Writes (write, and publishes) or only reads the progress of job id; sets stop when the job
 * was cancelled or another replica runs it (*lost then). */
static void report(consumer *c, const char *id, const char *key, run *j, double started_mono,
                   bool write, bool *cancelled, bool *lost) {
  ng_job_progress p;
  pthread_mutex_lock(&j->mu);
  p = j->progress;
  j->changed = false;
  pthread_mutex_unlock(&j->mu);
  char phase[8], done[24], total[24], sd[24], st[24], fraction[40], eta[40] = "";
  snprintf(phase, sizeof phase, "%d", (int)p.phase);
  snprintf(done, sizeof done, "%zu", p.done);
  snprintf(total, sizeof total, "%zu", p.total);
  snprintf(sd, sizeof sd, "%zu", p.sweep_done);
  snprintf(st, sizeof st, "%zu", p.sweep_total);
  snprintf(fraction, sizeof fraction, "%.17g", p.fraction);
  double e = ng_job_progress_eta(&p, started_mono, ng_clock_s());
  if (isfinite(e))
    snprintf(eta, sizeof eta, "%.3f", e);
  const char *keys[] = {key};
  const char *args[] = {
      c->name, phase, done, total, sd, st, fraction, eta, write ? "1" : "0", c->store->channel, id};
  redisReply *reply = eval(&c->conn, lua_progress, 1, keys, 11, args, NULL);
  const char *s = ng_redis_text(reply);
  if (s && write && strcmp(s, "running") == 0)
    wake_job(c->store, id);
  if (s && strcmp(s, "running") != 0) {
    atomic_store(&j->cancel, true);
    if (strcmp(s, "cancelled") == 0)
      *cancelled = true;
    else
      *lost = true;
  }
  freeReplyObject(reply);
}

/* Writes the end of the job: retried while the server cannot be reached, for at most a claim
 * timeout (then the entry stays pending and is run again after the server is back). The status
 * of the script, or NULL. */
static char *finish(consumer *c, const char *id, const char *key, const char *status,
                    const char *field, const char *text, size_t text_len, bool complete,
                    size_t charged) {
  ng_jobs_redis *r = c->store;
  double t0 = ng_clock_s();
  for (;;) {
    char now[32], retention[32], max_jobs[32], max_bytes[32], ttl[32], bytes[32];
    format_double(now, sizeof now, wall_s());
    format_double(retention, sizeof retention, r->cfg.retention_s);
    snprintf(max_jobs, sizeof max_jobs, "%u", r->cfg.max_jobs);
    snprintf(max_bytes, sizeof max_bytes, "%zu", r->cfg.max_bytes);
    snprintf(ttl, sizeof ttl, "%.0f", ceil(r->cfg.retention_s * 1e3));
    snprintf(bytes, sizeof bytes, "%zu", charged);
    const char *keys[] = {K_INDEX, K_FINISHED, K_BYTES, K_SIZES, key};
    const char *args[] = {now,
                          retention,
                          max_jobs,
                          max_bytes,
                          id,
                          c->name,
                          status,
                          field,
                          text,
                          ttl,
                          complete ? "1" : "0",
                          bytes,
                          r->channel};
    size_t lens[13];
    for (int i = 0; i < 13; i++)
      lens[i] = i == 8 ? text_len : strlen(args[i]);
    redisReply *reply = eval(&c->conn, lua_finish, 5, keys, 13, args, lens);
    const char *s = ng_redis_text(reply);
    char *copy = s ? strdup(s) : NULL;
    freeReplyObject(reply);
    if (copy || ng_clock_s() - t0 > r->cfg.claim_timeout_s)
      return copy;
    nap(DOWN_NAP_S);
  }
}

/* Runs the job id of queue entry (taken by reading or by reclaiming) to its end. */
static void run_entry(consumer *c, const char *entry, const char *id, bool reclaimed) {
  ng_jobs_redis *r = c->store;
  char key[64], now[32], attempts[8], ttl[32], problem[400];
  snprintf(key, sizeof key, K_JOB "%s", id);
  format_double(now, sizeof now, wall_s());
  snprintf(attempts, sizeof attempts, "%d", NG_JOB_MAX_ATTEMPTS);
  snprintf(ttl, sizeof ttl, "%.0f", ceil(r->cfg.retention_s * 1e3));
  snprintf(problem, sizeof problem,
           "{\"type\":\"about:blank\",\"title\":\"Internal Server Error\",\"status\":500,"
           "\"detail\":\"the job was started %d times and each time its replica stopped before "
           "it finished (crashed, killed, or out of memory); it is not run again\"}",
           NG_JOB_MAX_ATTEMPTS);
  const char *keys[] = {key, K_FINISHED, K_BYTES, K_SIZES};
  const char *args[] = {c->name, now, attempts, problem, ttl, id, r->channel};
  redisReply *start = eval(&c->conn, lua_start, 4, keys, 7, args, NULL);
  const char *what = ng_redis_text(ng_redis_element(start, 0));
  if (!what) {
    /* Not reachable: the entry stays ours and pending; it is reclaimed after the timeout. */
    freeReplyObject(start);
    return;
  }
  if (strcmp(what, "run") != 0) {
    if (strcmp(what, "exhausted") == 0) {
      wake_job(r, id);
      pthread_mutex_lock(&r->lock);
      r->exhausted++;
      pthread_mutex_unlock(&r->lock);
      count_status(r, NG_JOB_FAILED, 0.0);
      log_state(id, NULL, "failed", json_pack("{s:s}", "reason", "reclaimed too often"));
    }
    freeReplyObject(start);
    ack(c, entry);
    return;
  }
  int attempt = (int)ng_redis_number(ng_redis_element(start, 1), 1);
  const char *kind = reply_text(ng_redis_element(start, 2));
  const redisReply *request = ng_redis_element(start, 3);
  run j;
  memset(&j, 0, sizeof j);
  j.endpoint = ng_api_job_endpoint(kind);
  j.request = request && request->type == REDIS_REPLY_STRING ? request->str : "";
  j.request_len = request && request->type == REDIS_REPLY_STRING ? request->len : 0;
  j.api = &r->api;
  ng_job_progress_init(&j.progress);
  atomic_init(&j.cancel, false);
  pthread_mutex_init(&j.mu, NULL);
  pthread_cond_init(&j.cond, NULL);
  if (reclaimed) {
    pthread_mutex_lock(&r->lock);
    r->reclaims++;
    pthread_mutex_unlock(&r->lock);
  }
  count_status(r, NG_JOB_RUNNING, 0.0);
  wake_job(r, id);
  log_state(
      id, kind, "running",
      json_pack("{s:i, s:b, s:s}", "attempt", attempt, "reclaimed", reclaimed, "replica", c->name));
  double started = ng_clock_s();
  bool cancelled = false, lost = false, handback = false, submitted = false;
  if (!j.endpoint) {
    ng_wire_problem(500, "the job's kind is unknown to this replica", &j.resp);
    j.finished = true;
  } else {
    double beat = started;
    while (!(submitted = ng_pool_submit(r->pool, run_work, run_done, &j))) {
      if (atomic_load(&r->stopping)) {
        handback = true;
        break;
      }
      nap(IDLE_NAP_S);
      if (ng_clock_s() - beat > r->cfg.claim_timeout_s / 3) {
        heartbeat(c, entry);
        beat = ng_clock_s();
      }
    }
    double flushed = started, beat_at = started;
    pthread_mutex_lock(&j.mu);
    while (submitted && !j.finished) {
      struct timespec until;
      clock_gettime(CLOCK_REALTIME, &until);
      long ns = until.tv_nsec + 100L * 1000 * 1000;
      until.tv_sec += ns / 1000000000L;
      until.tv_nsec = ns % 1000000000L;
      pthread_cond_timedwait(&j.cond, &j.mu, &until);
      if (j.finished)
        break;
      bool changed = j.changed;
      pthread_mutex_unlock(&j.mu);
      double t = ng_clock_s();
      if (atomic_load(&r->stopping) && !handback) {
        handback = true;
        atomic_store(&j.cancel, true);
      }
      if (!handback && !cancelled && !lost && t - flushed >= PROGRESS_INTERVAL_S) {
        report(c, id, key, &j, started, changed, &cancelled, &lost);
        flushed = t;
      }
      if (t - beat_at >= r->cfg.claim_timeout_s / 3) {
        heartbeat(c, entry);
        beat_at = t;
      }
      pthread_mutex_lock(&j.mu);
    }
    pthread_mutex_unlock(&j.mu);
  }
  double run_s = ng_clock_s() - started;
  /* Work that finished before the shutdown's cancellation reached it is kept, not run again. */
  if (handback && submitted && j.resp.status >= 200 && j.resp.status < 300)
    handback = false;
  if (submitted && !handback && !cancelled && !lost)
    report(c, id, key, &j, started, true, &cancelled, &lost); /* the last units done */
  if (handback) {
    const char *hkeys[] = {key, K_QUEUE};
    const char *hargs[] = {c->name, id, r->channel};
    redisReply *h = eval(&c->conn, lua_handback, 2, hkeys, 3, hargs, NULL);
    if (h && h->type == REDIS_REPLY_INTEGER) {
      if (h->integer == 1) {
        pthread_mutex_lock(&r->lock);
        r->handed_back++;
        pthread_mutex_unlock(&r->lock);
        log_state(id, kind, "queued", json_pack("{s:s}", "reason", "replica shutting down"));
      }
      ack(c, entry);
    }
    freeReplyObject(h);
  } else if (cancelled) {
    ack(c, entry);
  } else if (!lost) {
    bool ok = j.resp.status >= 200 && j.resp.status < 300;
    if (!ok && j.resp.body)
      ng_api_prefix_pointers(j.resp.body, "/request");
    size_t n = 0;
    char *text = j.resp.body ? ng_wire_dump(j.resp.body, &n) : NULL;
    char *s = NULL;
    if (text)
      s = finish(c, id, key, ok ? "succeeded" : "failed", ok ? "result" : "problem", text, n, ok,
                 n);
    if (!text || (s && strcmp(s, "full") == 0)) {
      char detail[200];
      snprintf(detail, sizeof detail,
               "the job's answer of %zu bytes does not fit the job store (at most %zu bytes); "
               "run it synchronously or ask for less",
               n, r->cfg.max_bytes);
      ng_api_response p;
      ng_wire_problem(507, detail, &p);
      free(text);
      text = ng_wire_dump(p.body, &n);
      ng_api_response_clear(&p);
      free(s);
      s = text ? finish(c, id, key, "failed", "problem", text, n, false, 0) : NULL;
      ok = false;
    }
    free(text);
    if (s && strcmp(s, "ok") == 0) {
      wake_job(r, id);
      count_status(r, ok ? NG_JOB_SUCCEEDED : NG_JOB_FAILED, run_s);
      log_state(id, kind, ok ? "succeeded" : "failed", json_pack("{s:f}", "run_ms", run_s * 1e3));
    }
    /* Ours no more when another replica runs it ('lost'); otherwise it is done. */
    if (s && strcmp(s, "lost") != 0)
      ack(c, entry);
    free(s);
  }
  ng_api_response_clear(&j.resp);
  freeReplyObject(start);
  pthread_mutex_destroy(&j.mu);
  pthread_cond_destroy(&j.cond);
}

/* The first entry [id, [field, value...]] of a list of entries, or NULL (deleted entries are
 * nil in Redis 6.2). */
static bool entry_of(const redisReply *entries, const char **entry, const char **id) {
  for (size_t i = 0; entries && entries->type == REDIS_REPLY_ARRAY && i < entries->elements; i++) {
    const redisReply *e = entries->element[i];
    const char *eid = ng_redis_text(ng_redis_element(e, 0));
    const redisReply *fields = ng_redis_element(e, 1);
    const char *f = ng_redis_text(ng_redis_element(fields, 0));
    const char *v = ng_redis_text(ng_redis_element(fields, 1));
    if (eid && f && v && strcmp(f, "id") == 0) {
      *entry = eid;
      *id = v;
      return true;
    }
  }
  return false;
}

/* KEYS: queue. ARGV: group, idle ms. Deletes the consumers holding no entry unseen that long, in
 * one step (no entry can be delivered to one between the look and the deletion). How many. */
static const char lua_forget[] =
    "local n = 0\n"
    "for _, c in ipairs(redis.call('XINFO', 'CONSUMERS', KEYS[1], ARGV[1])) do\n"
    "  local f = {}\n"
    "  for i = 1, #c, 2 do f[c[i]] = c[i + 1] end\n"
    "  if f.name and f.pending == 0 and tonumber(f.idle) > tonumber(ARGV[2]) then\n"
    "    redis.call('XGROUP', 'DELCONSUMER', KEYS[1], ARGV[1], f.name)\n"
    "    n = n + 1\n"
    "  end\n"
    "end\n"
    "return n\n";

/* Drops the consumer names of replicas that stopped (every start makes new names): those that
 * hold no entry and were not seen for DEAD_CONSUMER_S. One deleted while alive and idle is made
 * again by its next read. */
static void forget_dead_consumers(consumer *c) {
  char idle[32];
  snprintf(idle, sizeof idle, "%.0f", DEAD_CONSUMER_S * 1e3);
  const char *keys[] = {K_QUEUE};
  const char *args[] = {GROUP, idle};
  redisReply *reply = eval(&c->conn, lua_forget, 1, keys, 2, args, NULL);
  if (reply && reply->type == REDIS_REPLY_INTEGER && reply->integer > 0)
    ng_log_event(NG_LOG_INFO, "job_consumers_forgotten",
                 json_pack("{s:I}", "count", (json_int_t)reply->integer));
  freeReplyObject(reply);
}

static void *consumer_main(void *arg) {
  consumer *c = arg;
  ng_jobs_redis *r = c->store;
  bool group = false;
  char idle_ms[32];
  snprintf(idle_ms, sizeof idle_ms, "%.0f", ceil(r->cfg.claim_timeout_s * 1e3));
  double forgot = 0.0;
  while (!atomic_load(&r->stopping)) {
    if (c == &r->consumers[0] && group && ng_clock_s() - forgot > FORGET_INTERVAL_S) {
      forget_dead_consumers(c);
      forgot = ng_clock_s();
    }
    /* Take a job only when a worker is free for it, so that idle replicas take the rest. */
    if (ng_pool_running(r->pool) + ng_pool_waiting(r->pool) >= r->nconsumers) {
      nap(IDLE_NAP_S);
      continue;
    }
    if (!group) {
      redisReply *g = ng_redis_command(
          &c->conn, 6, (const char *[]){"XGROUP", "CREATE", K_QUEUE, GROUP, "0", "MKSTREAM"}, NULL);
      group = g && (g->type == REDIS_REPLY_STATUS || ng_redis_error_is(g, "BUSYGROUP"));
      freeReplyObject(g);
      if (!group) {
        nap(DOWN_NAP_S);
        continue;
      }
    }
    /* Entries of replicas that stopped refreshing their claims first. */
    redisReply *reply = ng_redis_command(
        &c->conn, 8,
        (const char *[]){"XAUTOCLAIM", K_QUEUE, GROUP, c->name, idle_ms, "0-0", "COUNT", "1"},
        NULL);
    const char *entry = NULL, *id = NULL;
    bool reclaimed = reply && entry_of(ng_redis_element(reply, 1), &entry, &id);
    if (!reclaimed) {
      bool nogroup = ng_redis_error_is(reply, "NOGROUP");
      freeReplyObject(reply);
      reply = NULL;
      if (nogroup) {
        group = false;
        continue;
      }
      if (!ng_redis_connected(&c->conn)) {
        nap(DOWN_NAP_S);
        continue;
      }
      reply = ng_redis_command(&c->conn, 11,
                               (const char *[]){"XREADGROUP", "GROUP", GROUP, c->name, "COUNT", "1",
                                                "BLOCK", BLOCK_MS, "STREAMS", K_QUEUE, ">"},
                               NULL);
      if (ng_redis_error_is(reply, "NOGROUP"))
        group = false;
      else if (reply && reply->type == REDIS_REPLY_ERROR)
        nap(DOWN_NAP_S); /* a server that refuses the command (too old): do not spin */
      const redisReply *stream = ng_redis_element(reply, 0);
      if (!entry_of(ng_redis_element(stream, 1), &entry, &id)) {
        freeReplyObject(reply);
        if (!ng_redis_connected(&c->conn))
          nap(DOWN_NAP_S);
        continue;
      }
    }
    char entry_copy[64] = "", id_copy[NG_JOB_ID_LEN + 1] = "";
    bool sane = strlen(id) == NG_JOB_ID_LEN;
    if (strlen(entry) < sizeof entry_copy)
      memcpy(entry_copy, entry, strlen(entry) + 1);
    if (sane)
      memcpy(id_copy, id, NG_JOB_ID_LEN + 1);
    freeReplyObject(reply);
    if (sane && entry_copy[0])
      run_entry(c, entry_copy, id_copy, reclaimed);
    else if (entry_copy[0])
      ack(c, entry_copy); /* not an entry of ours: it would be reclaimed forever */
  }
  ng_redis_close(&c->conn);
  atomic_store(&c->exited, true);
  return NULL;
}

/* --- life ------------------------------------------------------------------------------------ */

ng_jobs_redis *ng_jobs_redis_create(const ng_jobs_config *cfg, const ng_api_config *api,
                                    ng_pool *pool) {
  ng_redis_url url;
  char err[200];
  if (!ng_redis_url_parse(cfg->store, &url, err, sizeof err))
    return NULL;
  ng_jobs_redis *r = calloc(1, sizeof *r);
  unsigned n = cfg->consumers ? cfg->consumers : 1;
  consumer *cs = calloc(n, sizeof *cs);
  if (!r || !cs) {
    free(r);
    free(cs);
    return NULL;
  }
  r->cfg = *cfg;
  r->api = *api;
  r->pool = pool;
  r->url = url;
  r->consumers = cs;
  r->nconsumers = n;
  pthread_mutex_init(&r->front_lock, NULL);
  pthread_mutex_init(&r->lock, NULL);
  pthread_cond_init(&r->tick, NULL);
  atomic_init(&r->stopping, false);
  atomic_init(&r->ticker_exited, false);
  atomic_init(&r->subscriber_exited, false);
  atomic_init(&r->subscribed, false);
  snprintf(r->channel, sizeof r->channel, CHANNEL_PREFIX "%u", url.db);
  ng_redis_init(&r->front, &url, FRONT_TIMEOUT_S);
  ng_redis_init(&r->sub, &url, FRONT_TIMEOUT_S);
  char host[64] = "host", tag[9] = "00000000";
  gethostname(host, sizeof host - 1);
  host[sizeof host - 1] = '\0';
  random_hex(tag, 4);
  for (unsigned i = 0; i < n; i++) {
    cs[i].store = r;
    snprintf(cs[i].name, sizeof cs[i].name, "%s-%ld-%s-%u", host, (long)getpid(), tag, i);
    ng_redis_init(&cs[i].conn, &url, COMMAND_TIMEOUT_S);
    atomic_init(&cs[i].exited, false);
  }
  if (pthread_create(&r->ticker, NULL, ticker_main, r) != 0)
    goto fail;
  r->ticker_started = true;
  if (pthread_create(&r->subscriber, NULL, subscriber_main, r) != 0)
    goto fail;
  r->subscriber_started = true;
  for (unsigned i = 0; i < n; i++) {
    if (pthread_create(&cs[i].thread, NULL, consumer_main, &cs[i]) != 0)
      goto fail;
    cs[i].started = true;
  }
  ng_log_event(NG_LOG_INFO, "job_store",
               json_pack("{s:s, s:s, s:i, s:i, s:i, s:f}", "store", "redis", "host", url.host,
                         "port", (int)url.port, "db", (int)url.db, "consumers", (int)n,
                         "claim_timeout_s", cfg->claim_timeout_s));
  return r;
fail:
  ng_jobs_redis_stop(r, 5.0);
  ng_jobs_redis_destroy(r);
  return NULL;
}

bool ng_jobs_redis_stop(ng_jobs_redis *r, double timeout_s) {
  pthread_mutex_lock(&r->lock);
  atomic_store(&r->stopping, true);
  pthread_cond_broadcast(&r->tick);
  pthread_mutex_unlock(&r->lock);
  double t0 = ng_clock_s();
  for (;;) {
    bool all = (!r->ticker_started || atomic_load(&r->ticker_exited)) &&
               (!r->subscriber_started || atomic_load(&r->subscriber_exited));
    for (unsigned i = 0; i < r->nconsumers; i++)
      all = all && (!r->consumers[i].started || atomic_load(&r->consumers[i].exited));
    if (all)
      break;
    if (ng_clock_s() - t0 >= timeout_s)
      return false;
    nap(0.01);
  }
  if (r->ticker_started) {
    pthread_join(r->ticker, NULL);
    r->ticker_started = false;
  }
  if (r->subscriber_started) {
    pthread_join(r->subscriber, NULL);
    r->subscriber_started = false;
  }
  for (unsigned i = 0; i < r->nconsumers; i++)
    if (r->consumers[i].started) {
      pthread_join(r->consumers[i].thread, NULL);
      r->consumers[i].started = false;
    }
  return true;
}

void ng_jobs_redis_destroy(ng_jobs_redis *r) {
  if (!r)
    return;
  ng_redis_close(&r->front);
  ng_redis_close(&r->sub);
  for (unsigned i = 0; i < r->nconsumers; i++)
    ng_redis_close(&r->consumers[i].conn);
  pthread_mutex_destroy(&r->front_lock);
  pthread_mutex_destroy(&r->lock);
  pthread_cond_destroy(&r->tick);
  free(r->consumers);
  free(r);
}
