/* jobs.c: the in-memory job store: jobs newest first in one list under one lock, run on the
 * worker pool with a progress context (base/progress.h) bound to the worker. */
#include "jobs.h"

#include <errno.h>
#include <math.h>
#include <pthread.h>
#include <stdatomic.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/random.h>
#include <time.h>

#include <jansson.h>

#include "api/jobs.h"
#include "api/wire.h"
#include "base/clock.h"
#include "base/progress.h"
#include "jobs_redis.h"
#include "jobview.h"
#include "log.h"

#define LIST_DEFAULT 50
#define LIST_MAX 1000
/* Progress reaches streams at most this often (a fictitious play reports every round). */
#define NOTIFY_INTERVAL_S 0.1

typedef ng_job_status job_status;
#define J_QUEUED NG_JOB_QUEUED
#define J_RUNNING NG_JOB_RUNNING
#define J_SUCCEEDED NG_JOB_SUCCEEDED
#define J_FAILED NG_JOB_FAILED
#define J_CANCELLED NG_JOB_CANCELLED
#define J_STATUS_COUNT NG_JOB_STATUS_COUNT
#define status_names ng_job_status_names

struct ng_job {
  char id[NG_JOB_ID_LEN + 1];
  char kind[16];
  const ng_wire_endpoint *endpoint;
  char *request; /* serialised request member */
  size_t request_len;
  ng_jobs *jobs;
  atomic_bool cancel;
  int refs; /* under the store lock: the list's, the pool's, each stream's */
  bool listed;
  /* Under the store lock. */
  job_status status;
  ng_job_progress progress;
  double created_at, started_at, finished_at; /* Unix seconds; 0 not yet */
  double started_mono, finished_mono;         /* ng_clock_s */
  json_t *result;                             /* succeeded: the answer; failed: the problem */
  size_t bytes;                               /* request_len + serialised result */
  unsigned long version;                      /* bumped on every change streams should see */
  double notified_mono;
  ng_job_waiter *waiters;
  struct ng_job *next; /* newer to older */
};

struct ng_jobs {
  ng_jobs_config cfg;
  ng_jobs_redis *redis; /* --job-store redis://: every call goes there; NULL: in memory */
  ng_api_config api;    /* with the jobs' time limits */
  ng_api_config validate_api;
  ng_pool *pool;
  pthread_mutex_t lock;
  ng_job *head; /* newest first */
  size_t count, bytes;
  unsigned long by_status[J_STATUS_COUNT]; /* jobs that reached each status, since start */
  size_t live[J_STATUS_COUNT];             /* jobs in the store now, by status */
  double duration_sum_s[J_STATUS_COUNT];   /* finished: running time summed */
  unsigned long refused_full;
};

void ng_jobs_config_init(ng_jobs_config *cfg) {
  cfg->max_job_time_s = 600.0;
  cfg->retention_s = 3600.0;
  cfg->max_jobs = 1000;
  cfg->max_bytes = (size_t)256 << 20;
  cfg->store[0] = '\0';
  cfg->claim_timeout_s = 30.0;
  cfg->consumers = 1;
}

static double wall_s(void) {
  struct timespec t;
  clock_gettime(CLOCK_REALTIME, &t);
  return (double)t.tv_sec + (double)t.tv_nsec * 1e-9;
}

/* 128 random bits as hex: ids nobody can guess from others. False when the kernel has none. */
static bool random_id(char out[NG_JOB_ID_LEN + 1]) {
  unsigned char b[NG_JOB_ID_LEN / 2];
  size_t got = 0;
  while (got < sizeof b) {
    ssize_t n = getrandom(b + got, sizeof b - got, 0);
    if (n < 0 && errno == EINTR)
      continue;
    if (n <= 0)
      return false;
    got += (size_t)n;
  }
  for (size_t i = 0; i < sizeof b; i++)
    snprintf(out + 2 * i, 3, "%02x", b[i]);
  return true;
}

ng_jobs *ng_jobs_create(const ng_jobs_config *cfg, const ng_api_config *api, ng_pool *pool) {
  ng_jobs *jobs = calloc(1, sizeof *jobs);
  if (!jobs)
    return NULL;
  if (pthread_mutex_init(&jobs->lock, NULL) != 0) {
    free(jobs);
    return NULL;
  }
  jobs->cfg = *cfg;
  jobs->api = *api;
  jobs->api.max_time_limit_s = cfg->max_job_time_s;
  jobs->api.default_time_limit_s = cfg->max_job_time_s;
  jobs->validate_api = jobs->api;
  jobs->pool = pool;
  if (cfg->store[0]) {
    jobs->redis = ng_jobs_redis_create(cfg, &jobs->api, pool);
    if (!jobs->redis) {
      pthread_mutex_destroy(&jobs->lock);
      free(jobs);
      return NULL;
    }
  }
  return jobs;
}

static void job_free(ng_job *j) {
  json_decref(j->result);
  free(j->request);
  free(j);
}

/* Drops one reference (under the lock); the last frees the job. */
static void unref_locked(ng_job *j) {
  if (--j->refs == 0)
    job_free(j);
}

/* Wakes every waiter of j and bumps its version (under the lock). */
static void changed_locked(ng_job *j) {
  j->version++;
  j->notified_mono = ng_clock_s();
  for (ng_job_waiter *w = j->waiters, *next; w; w = next) {
    next = w->next;
    w->waiting = false;
    w->next = NULL;
    w->resume(w->arg);
  }
  j->waiters = NULL;
}

static bool finished(job_status s) {
  return s == J_SUCCEEDED || s == J_FAILED || s == J_CANCELLED;
}

/* Moves j to status s (under the lock), with its counts and one log line. */
static void set_status_locked(ng_jobs *jobs, ng_job *j, job_status s) {
  if (j->listed) {
    jobs->live[j->status]--;
    jobs->live[s]++;
  }
  j->status = s;
  jobs->by_status[s]++;
  double now = wall_s(), mono = ng_clock_s();
  if (s == J_RUNNING) {
    j->started_at = now;
    j->started_mono = mono;
  }
  double run_s = 0.0;
  if (finished(s)) {
    j->finished_at = now;
    j->finished_mono = mono;
    run_s = j->started_mono > 0.0 ? mono - j->started_mono : 0.0;
    jobs->duration_sum_s[s] += run_s;
  }
  changed_locked(j);
  json_t *fields =
      json_pack("{s:s, s:s, s:s}", "id", j->id, "kind", j->kind, "status", status_names[s]);
  if (fields && finished(s))
    json_object_set_new(fields, "run_ms", json_real(run_s * 1e3));
  ng_log_event(NG_LOG_INFO, "job", fields);
}

/* Unlinks j from the list (under the lock); its list reference goes. */
static void unlink_locked(ng_jobs *jobs, ng_job *j) {
  ng_job **pp = &jobs->head;
  while (*pp && *pp != j)
    pp = &(*pp)->next;
  if (!*pp)
    return;
  *pp = j->next;
  j->next = NULL;
  j->listed = false;
  jobs->count--;
  jobs->bytes -= j->bytes;
  jobs->live[j->status]--;
  unref_locked(j);
}

/* Drops finished jobs past their retention (under the lock). */
static void expire_locked(ng_jobs *jobs) {
  double now = wall_s();
  for (ng_job *j = jobs->head, *next; j; j = next) {
    next = j->next;
    if (finished(j->status) && now - j->finished_at > jobs->cfg.retention_s)
      unlink_locked(jobs, j);
  }
}

/* Makes room for jobs more jobs and bytes more bytes (under the lock): drops the oldest finished
 * jobs while the count or the bytes would pass their bounds. False when the unfinished jobs alone
 * fill it. */
static bool make_room_locked(ng_jobs *jobs, size_t more, size_t bytes) {
  expire_locked(jobs);
  while (jobs->count + more > jobs->cfg.max_jobs || jobs->bytes + bytes > jobs->cfg.max_bytes) {
    ng_job *oldest = NULL;
    for (ng_job *j = jobs->head; j; j = j->next)
      if (finished(j->status))
        oldest = j;
    if (!oldest)
      return false;
    unlink_locked(jobs, oldest);
  }
  return true;
}

/* The progress callback of a running job (on its worker). */
static void on_progress(void *user, ng_phase phase, size_t done, size_t total) {
  ng_job *j = user;
  ng_jobs *jobs = j->jobs;
  pthread_mutex_lock(&jobs->lock);
  bool now = ng_job_progress_update(&j->progress, phase, done, total, ng_clock_s());
  if (now || ng_clock_s() - j->notified_mono >= NOTIFY_INTERVAL_S)
    changed_locked(j);
  pthread_mutex_unlock(&jobs->lock);
}

/* The worker side of a job: runs its endpoint with the job's limits and keeps the answer. */
static void job_run(void *arg) {
  ng_job *j = arg;
  ng_jobs *jobs = j->jobs;
  pthread_mutex_lock(&jobs->lock);
  bool go = j->status == J_QUEUED;
  if (go)
    set_status_locked(jobs, j, J_RUNNING);
  pthread_mutex_unlock(&jobs->lock);
  if (!go)
    return;
  ng_progress ctx = {0};
  ctx.report = on_progress;
  ctx.user = j;
  ctx.cancel = &j->cancel;
  ng_progress_bind(&ctx);
  ng_api_response resp;
  ng_wire_handle(j->endpoint, j->request, j->request_len, &jobs->api, &resp);
  ng_progress_bind(NULL);
  size_t n = 0;
  char *text = ng_wire_dump(resp.body, &n);
  bool dumped = text != NULL;
  free(text);
  bool ok = resp.status >= 200 && resp.status < 300;
  if (!ok && resp.body)
    ng_api_prefix_pointers(resp.body, "/request");
  pthread_mutex_lock(&jobs->lock);
  if (j->status == J_RUNNING) {
    /* The answer must fit the store's bound too: older finished jobs make room, else the job
     * fails with a problem that says so. */
    if (j->listed) {
      if (!dumped || !make_room_locked(jobs, 0, n)) {
        char detail[200];
        snprintf(detail, sizeof detail,
                 "the job's answer of %zu bytes does not fit the job store (at most %zu bytes); "
                 "run it synchronously or ask for less",
                 n, jobs->cfg.max_bytes);
        ng_api_response_clear(&resp);
        ng_wire_problem(507, detail, &resp);
        ok = false;
        n = 0;
      }
      j->bytes += n;
      jobs->bytes += n;
    }
    j->result = resp.body;
    resp.body = NULL;
    if (ok)
      ng_job_progress_complete(&j->progress);
    set_status_locked(jobs, j, ok ? J_SUCCEEDED : J_FAILED);
  }
  pthread_mutex_unlock(&jobs->lock);
  ng_api_response_clear(&resp);
}

/* After the pool let go of the job: its reference goes. */
static void job_done(void *arg) {
  ng_job *j = arg;
  ng_jobs *jobs = j->jobs;
  pthread_mutex_lock(&jobs->lock);
  unref_locked(j);
  pthread_mutex_unlock(&jobs->lock);
}

/* The job as JSON (under the lock): with its result or problem when full. NULL when out of
 * memory. */
static json_t *job_json_locked(const ng_job *j, bool full) {
  ng_job_view v = {j->id,         j->kind,       j->status,      &j->progress, NAN,
                   j->created_at, j->started_at, j->finished_at, j->result};
  if (j->status == J_RUNNING)
    v.eta_s = ng_job_progress_eta(&j->progress, j->started_mono, ng_clock_s());
  return ng_job_view_json(&v, full);
}

static bool id_safe(const char *id) {
  size_t n = 0;
  for (; id && id[n]; n++)
    if (n >= NG_JOB_ID_LEN || !((id[n] >= '0' && id[n] <= '9') || (id[n] >= 'a' && id[n] <= 'f')))
      return false;
  return n == NG_JOB_ID_LEN;
}

/* The job of id (under the lock), or NULL. */
static ng_job *find_locked(ng_jobs *jobs, const char *id) {
  if (!id_safe(id))
    return NULL;
  expire_locked(jobs);
  for (ng_job *j = jobs->head; j; j = j->next)
    if (strcmp(j->id, id) == 0)
      return j;
  return NULL;
}

static void not_found(const char *id, ng_api_response *out) {
  (void)id;
  ng_wire_problem(404, "no job with this id (unknown, or dropped after its retention)", out);
}

void ng_jobs_submit(ng_jobs *jobs, const char *body, size_t len, ng_api_response *out,
                    char *location, size_t location_size, bool *retry_after) {
  *retry_after = false;
  location[0] = '\0';
  ng_api_job_request req;
  char kind[16];
  if (!ng_api_job_decode(body, len, &jobs->validate_api, &req, kind, sizeof kind, out))
    return;
  if (jobs->redis) {
    char id[NG_JOB_ID_LEN + 1];
    if (!random_id(id)) {
      ng_api_job_request_free(&req);
      ng_wire_problem(500, "cannot create a job (no randomness)", out);
      return;
    }
    ng_jobs_redis_submit(jobs->redis, id, kind, &req, out, retry_after);
    if (out->status == 202)
      snprintf(location, location_size, "/v1/jobs/%s", id);
    return;
  }
  ng_job *j = calloc(1, sizeof *j);
  if (!j || !random_id(j->id)) {
    free(j);
    ng_api_job_request_free(&req);
    ng_wire_problem(500, "cannot create a job (out of memory or randomness)", out);
    return;
  }
  snprintf(j->kind, sizeof j->kind, "%s", kind);
  j->endpoint = req.endpoint;
  j->request = req.request;
  j->request_len = req.request_len;
  j->bytes = req.request_len;
  j->jobs = jobs;
  j->created_at = wall_s();
  ng_job_progress_init(&j->progress);
  j->version = 1; /* a stream that has read nothing has seen version 0 */
  atomic_init(&j->cancel, false);
  pthread_mutex_lock(&jobs->lock);
  if (!make_room_locked(jobs, 1, j->bytes)) {
    jobs->refused_full++;
    pthread_mutex_unlock(&jobs->lock);
    job_free(j);
    *retry_after = true;
    ng_wire_problem(503, "the job store is full of unfinished jobs; retry later", out);
    return;
  }
  j->refs = 2; /* the list's and the pool's */
  j->listed = true;
  j->next = jobs->head;
  jobs->head = j;
  jobs->count++;
  jobs->bytes += j->bytes;
  jobs->live[J_QUEUED]++;
  jobs->by_status[J_QUEUED]++;
  ng_log_event(NG_LOG_INFO, "job",
               json_pack("{s:s, s:s, s:s}", "id", j->id, "kind", j->kind, "status", "queued"));
  pthread_mutex_unlock(&jobs->lock);
  /* Outside the lock: a worker may start the job at once. */
  if (!ng_pool_submit(jobs->pool, job_run, job_done, j)) {
    pthread_mutex_lock(&jobs->lock);
    jobs->refused_full++;
    ng_log_event(NG_LOG_INFO, "job",
                 json_pack("{s:s, s:s, s:s}", "id", j->id, "kind", j->kind, "status", "refused"));
    unlink_locked(jobs, j);
    unref_locked(j);
    pthread_mutex_unlock(&jobs->lock);
    *retry_after = true;
    ng_wire_problem(503, "every worker is busy and the queue is full; retry later", out);
    return;
  }
  pthread_mutex_lock(&jobs->lock);
  json_t *o = job_json_locked(j, true);
  snprintf(location, location_size, "/v1/jobs/%s", j->id);
  pthread_mutex_unlock(&jobs->lock);
  out->status = o ? 202 : 500;
  out->problem = false;
  out->body = o;
}

void ng_jobs_get(ng_jobs *jobs, const char *id, ng_api_response *out) {
  if (jobs->redis) {
    if (id_safe(id))
      ng_jobs_redis_get(jobs->redis, id, out);
    else
      not_found(id, out);
    return;
  }
  pthread_mutex_lock(&jobs->lock);
  ng_job *j = find_locked(jobs, id);
  json_t *o = j ? job_json_locked(j, true) : NULL;
  pthread_mutex_unlock(&jobs->lock);
  if (!j) {
    not_found(id, out);
    return;
  }
  out->status = o ? 200 : 500;
  out->problem = false;
  out->body = o;
}

void ng_jobs_list(ng_jobs *jobs, const char *limit_text, ng_api_response *out) {
  long limit = LIST_DEFAULT;
  if (limit_text) {
    char *end;
    errno = 0;
    limit = strtol(limit_text, &end, 10);
    if (errno || !*limit_text || *end || limit < 1 || limit > LIST_MAX) {
      char detail[120];
      snprintf(detail, sizeof detail, "limit must be an integer in [1, %d]", LIST_MAX);
      ng_wire_problem(400, detail, out);
      return;
    }
  }
  if (jobs->redis) {
    ng_jobs_redis_list(jobs->redis, limit, out);
    return;
  }
  json_t *list = json_array();
  pthread_mutex_lock(&jobs->lock);
  expire_locked(jobs);
  long n = 0;
  for (ng_job *j = jobs->head; j && n < limit && list; j = j->next, n++)
    json_array_append_new(list, job_json_locked(j, false));
  json_t *o = list ? json_pack("{s:o, s:I, s:i}", "jobs", list, "count", (json_int_t)jobs->count,
                               "limit", (int)limit)
                   : NULL;
  pthread_mutex_unlock(&jobs->lock);
  out->status = o ? 200 : 500;
  out->problem = false;
  out->body = o;
}

void ng_jobs_cancel(ng_jobs *jobs, const char *id, ng_api_response *out) {
  if (jobs->redis) {
    if (id_safe(id))
      ng_jobs_redis_cancel(jobs->redis, id, out);
    else
      not_found(id, out);
    return;
  }
  pthread_mutex_lock(&jobs->lock);
  ng_job *j = find_locked(jobs, id);
  json_t *o = NULL;
  job_status before = j ? j->status : J_QUEUED;
  if (j && !finished(j->status)) {
    atomic_store(&j->cancel, true);
    set_status_locked(jobs, j, J_CANCELLED);
    o = job_json_locked(j, true);
  }
  pthread_mutex_unlock(&jobs->lock);
  if (!j) {
    not_found(id, out);
    return;
  }
  if (finished(before)) {
    char detail[120];
    snprintf(detail, sizeof detail, "the job has already %s; there is nothing to cancel",
             status_names[before]);
    ng_wire_problem(409, detail, out);
    return;
  }
  out->status = o ? 200 : 500;
  out->problem = false;
  out->body = o;
}

bool ng_jobs_ready(ng_jobs *jobs) {
  return !jobs->redis || ng_jobs_redis_ready(jobs->redis);
}

bool ng_jobs_stop(ng_jobs *jobs, double timeout_s) {
  if (jobs->redis)
    return ng_jobs_redis_stop(jobs->redis, timeout_s);
  pthread_mutex_lock(&jobs->lock);
  for (ng_job *j = jobs->head; j; j = j->next)
    if (!finished(j->status)) {
      atomic_store(&j->cancel, true);
      set_status_locked(jobs, j, J_CANCELLED);
    }
  pthread_mutex_unlock(&jobs->lock);
  double t0 = ng_clock_s();
  while (ng_pool_running(jobs->pool) + ng_pool_waiting(jobs->pool) > 0) {
    if (ng_clock_s() - t0 >= timeout_s)
      return false;
    struct timespec nap = {0, 10 * 1000 * 1000};
    nanosleep(&nap, NULL);
  }
  return true;
}

void ng_jobs_destroy(ng_jobs *jobs) {
  if (!jobs)
    return;
  ng_jobs_redis_destroy(jobs->redis);
  for (ng_job *j = jobs->head, *next; j; j = next) {
    next = j->next;
    job_free(j);
  }
  pthread_mutex_destroy(&jobs->lock);
  free(jobs);
}

bool ng_jobs_metrics(ng_jobs *jobs, char **buf, size_t *len) {
  if (jobs->redis)
    return ng_jobs_redis_metrics(jobs->redis, buf, len);
  pthread_mutex_lock(&jobs->lock);
  expire_locked(jobs);
  bool ok = ng_job_appendf(buf, len,
                           "# HELP nashgrid_jobs Jobs in the store by status.\n"
                           "# TYPE nashgrid_jobs gauge\n");
  for (int s = 0; ok && s < J_STATUS_COUNT; s++)
    ok = ng_job_appendf(buf, len, "nashgrid_jobs{status=\"%s\"} %zu\n", status_names[s],
                        jobs->live[s]);
  ok =
      ok && ng_job_appendf(buf, len,
                           "# HELP nashgrid_jobs_total Jobs that reached each status since start.\n"
                           "# TYPE nashgrid_jobs_total counter\n");
  for (int s = 0; ok && s < J_STATUS_COUNT; s++)
    ok = ng_job_appendf(buf, len, "nashgrid_jobs_total{status=\"%s\"} %lu\n", status_names[s],
                        jobs->by_status[s]);
  ok = ok && ng_job_appendf(buf, len,
                            "# HELP nashgrid_job_duration_seconds Running time of finished jobs.\n"
                            "# TYPE nashgrid_job_duration_seconds summary\n");
  for (int s = J_SUCCEEDED; ok && s < J_STATUS_COUNT; s++)
    ok = ng_job_appendf(buf, len,
                        "nashgrid_job_duration_seconds_sum{status=\"%s\"} %.6f\n"
                        "nashgrid_job_duration_seconds_count{status=\"%s\"} %lu\n",
                        status_names[s], jobs->duration_sum_s[s], status_names[s],
                        jobs->by_status[s]);
  ok = ok &&
       ng_job_appendf(buf, len,
                      "# HELP nashgrid_job_queue_depth Jobs waiting for a worker.\n"
                      "# TYPE nashgrid_job_queue_depth gauge\n"
                      "nashgrid_job_queue_depth %zu\n"
                      "# HELP nashgrid_job_store_bytes Requests and answers the store holds.\n"
                      "# TYPE nashgrid_job_store_bytes gauge\n"
                      "nashgrid_job_store_bytes %zu\n"
                      "# HELP nashgrid_jobs_refused_total Jobs refused with 503 (store or pool "
                      "full).\n"
                      "# TYPE nashgrid_jobs_refused_total counter\n"
                      "nashgrid_jobs_refused_total %lu\n",
                      jobs->live[J_QUEUED], jobs->bytes, jobs->refused_full);
  pthread_mutex_unlock(&jobs->lock);
  return ok;
}

ng_job *ng_jobs_find(ng_jobs *jobs, const char *id) {
  if (jobs->redis) {
    /* A handle of its id only: the stream reads the job from Redis at every event. */
    if (!id_safe(id) || ng_jobs_redis_exists(jobs->redis, id) != 1)
      return NULL;
    ng_job *j = calloc(1, sizeof *j);
    if (!j)
      return NULL;
    snprintf(j->id, sizeof j->id, "%s", id);
    j->jobs = jobs;
    j->refs = 1;
    return j;
  }
  pthread_mutex_lock(&jobs->lock);
  ng_job *j = find_locked(jobs, id);
  if (j)
    j->refs++;
  pthread_mutex_unlock(&jobs->lock);
  return j;
}

void ng_job_release(ng_jobs *jobs, ng_job *job) {
  if (!job)
    return;
  pthread_mutex_lock(&jobs->lock);
  unref_locked(job);
  pthread_mutex_unlock(&jobs->lock);
}

char *ng_jobs_next_event(ng_jobs *jobs, ng_job *job, unsigned long *seen, bool *final,
                         ng_job_waiter *w, size_t *len) {
  *final = false;
  *len = 0;
  if (jobs->redis)
    return ng_jobs_redis_next_event(jobs->redis, job->id, seen, final, w, len);
  char *text = NULL;
  pthread_mutex_lock(&jobs->lock);
  if (*seen == job->version && !finished(job->status)) {
    if (!w->waiting) {
      w->waiting = true;
      w->next = job->waiters;
      job->waiters = w;
      w->suspend(w->arg);
    }
    pthread_mutex_unlock(&jobs->lock);
    return NULL;
  }
  *final = finished(job->status);
  json_t *o = job_json_locked(job, *final);
  unsigned long version = job->version;
  pthread_mutex_unlock(&jobs->lock);
  text = ng_job_event_text(o, version, *final, len);
  if (text)
    *seen = version;
  return text;
}

void ng_jobs_unwatch(ng_jobs *jobs, ng_job *job, ng_job_waiter *w) {
  if (jobs->redis) {
    ng_jobs_redis_unwatch(jobs->redis, job->id, w);
    return;
  }
  pthread_mutex_lock(&jobs->lock);
  for (ng_job_waiter **pp = &job->waiters; *pp; pp = &(*pp)->next)
    if (*pp == w) {
      *pp = w->next;
      break;
    }
  w->waiting = false;
  w->next = NULL;
  pthread_mutex_unlock(&jobs->lock);
}
