/* jobs.h: the job store of nashgridd: long work (solve, sweep, simulate, import) run on the
 * worker pool in the background, with progress, cancellation, bounded retention and the events a
 * Server-Sent Events stream reads (server/sse.h). In memory by default; with a store URL
 * (redis://) the jobs, their queue, progress and results live in Redis, shared by every replica
 * that names the same store (server/jobs_redis.h), behind the same calls. */
#ifndef NG_SERVER_JOBS_H
#define NG_SERVER_JOBS_H

#include <stdbool.h>
#include <stddef.h>

#include "api/api.h"
#include "pool.h"

/* Longest store URL, terminating NUL included. */
#define NG_JOB_STORE_URL_MAX 1024

/* Length of a job id: 32 lowercase hex digits (128 bits from getrandom). */
#define NG_JOB_ID_LEN 32

/* Limits of the store; fill with ng_jobs_config_init() and override. */
typedef struct ng_jobs_config {
  double max_job_time_s; /* time limit of one job (its own, not the synchronous one) */
  double retention_s;    /* finished jobs are dropped this long after they finished */
  unsigned max_jobs;     /* jobs kept at once, finished or not */
  size_t max_bytes;      /* requests and results kept at once, serialised */
  /* The shared store: "" keeps the jobs in memory; "redis://HOST:PORT/DB" (server/redis.h). */
  char store[NG_JOB_STORE_URL_MAX];
  double claim_timeout_s; /* Redis: a claimed job idle this long is run again elsewhere */
  unsigned consumers;     /* Redis: threads taking jobs from the queue (the pool's workers) */
} ng_jobs_config;

/* Defaults: 600 s per job, 3600 s retention, 1000 jobs, 256 MiB, in memory, a claim timeout of
 * 30 s, 1 consumer. */
void ng_jobs_config_init(ng_jobs_config *cfg);

typedef struct ng_jobs ng_jobs;
typedef struct ng_job ng_job;

/* A store running its jobs on pool (borrowed, must outlive the store) with the request limits
 * of api (copied; its time limits are replaced by cfg->max_job_time_s for jobs). NULL when out of
 * memory. */
ng_jobs *ng_jobs_create(const ng_jobs_config *cfg, const ng_api_config *api, ng_pool *pool);
/* (With cfg->store a redis:// URL, which the configuration has checked, the store connects
 * lazily and starts cfg->consumers threads taking jobs from the shared queue; an unreachable
 * server does not fail the creation: the calls answer 503 until it is back.) */

/* Whether the store can take and answer jobs now: always for the memory store; for Redis, when
 * the server answers a PING (within the connection's timeout, and not while a reconnection
 * backs off). For /readyz. */
bool ng_jobs_ready(ng_jobs *jobs);

/* Cancels every job not yet finished (they stop at their next deadline check) and waits up to
 * timeout_s seconds for the running ones to end. True when none runs any more. With Redis, the
 * jobs are not cancelled in the store: the ones this replica runs are stopped and handed back
 * to the queue for another replica, and the consumers stop taking jobs. */
bool ng_jobs_stop(ng_jobs *jobs, double timeout_s);

/* Frees the store and every job in it. Call after ng_jobs_stop returned true, or after the pool
 * stopped: no job may run any more. */
void ng_jobs_destroy(ng_jobs *jobs);

/* POST /v1/jobs: decodes and validates body (api/jobs.h), stores the job and queues it on the
 * pool. 202 with the job and location filled ("/v1/jobs/<id>", size >= 48); a problem otherwise:
 * the request's own (400/422, pointers under /request), or 503 when the store or the pool is full,
 * or a shared store cannot be reached (*retry_after then true). With a shared store the pool's
 * fullness does not refuse a job: whichever replica has a free worker takes it. */
void ng_jobs_submit(ng_jobs *jobs, const char *body, size_t len, ng_api_response *out,
                    char *location, size_t location_size, bool *retry_after);

/* GET /v1/jobs/{id}: {id, kind, status, progress, created_at, started_at, finished_at, result |
 * problem}; 404 for an unknown (or expired) id; 503 while a shared store cannot be reached. id is
 * the path segment as received. */
void ng_jobs_get(ng_jobs *jobs, const char *id, ng_api_response *out);

/* GET /v1/jobs: {jobs: [summaries, newest first, at most limit], count, limit} (summaries have no
 * result or problem). limit_text is the ?limit= argument (NULL: 50); over 1000 or not a positive
 * integer answers 400. */
void ng_jobs_list(ng_jobs *jobs, const char *limit_text, ng_api_response *out);

/* DELETE /v1/jobs/{id}: a queued or running job becomes cancelled at once (its work stops at its
 * next deadline check, freeing its worker) and the job is answered (200); 409 for a finished job,
 * 404 for an unknown id. */
void ng_jobs_cancel(ng_jobs *jobs, const char *id, ng_api_response *out);

/* Gauges and counters for /metrics, appended as Prometheus text 0.0.4 to buf (malloc'ed,
 * realloc'ed; *len its length). False when out of memory (buf stays valid). */
bool ng_jobs_metrics(ng_jobs *jobs, char **buf, size_t *len);

/* Streams. A waiter is told (resume) once the job changed after the reader found nothing new
 * (suspend is called under the store's lock just before; resume also under it). */
typedef struct ng_job_waiter {
  void (*suspend)(void *arg);
  void (*resume)(void *arg);
  void *arg;
  struct ng_job_waiter *next; /* the store's */
  bool waiting;               /* the store's */
} ng_job_waiter;

/* The job id (a new reference: release with ng_job_release), or NULL when unknown. */
ng_job *ng_jobs_find(ng_jobs *jobs, const char *id);
void ng_job_release(ng_jobs *jobs, ng_job *job);

/* The next event of a stream that has seen version *seen of job: "event: progress" with the
 * job's summary while it is queued or running, "event: result" with the whole job once it
 * finished (*final true). Returns it malloc'ed (length in *len) and advances *seen; NULL when
 * nothing changed (w is then registered and w->suspend called) or out of memory (*len 1). */
char *ng_jobs_next_event(ng_jobs *jobs, ng_job *job, unsigned long *seen, bool *final,
                         ng_job_waiter *w, size_t *len);

/* Unregisters w (a stream that ends); harmless when it is not registered. */
void ng_jobs_unwatch(ng_jobs *jobs, ng_job *job, ng_job_waiter *w);

#endif
