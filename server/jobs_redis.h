/* jobs_redis.h: the job store in Redis, behind server/jobs.h (which calls these when its store
 * URL is redis://). Replicas naming the same server share one queue and one result store:
 *
 *   nashgrid:job:<id>   a hash: kind, request, status, progress fields, timestamps, owner,
 *                       attempts, version v, and result or problem once finished
 *   nashgrid:queue      a stream of {id} entries read by the consumer group "nashgrid"
 *   nashgrid:jobs       a sorted set of ids by creation time (the list, newest first)
 *   nashgrid:finished   a sorted set of finished ids by finishing time (retention, eviction)
 *   nashgrid:sizes      a hash id -> bytes the job holds; nashgrid:bytes their sum
 *   nashgrid:events:<db> the channel on which every change of a job publishes its id (one
 *                       subscriber thread per replica wakes that job's event streams)
 *
 * Admission, claims, progress and the end of a job are Lua scripts, so the store bounds hold
 * across replicas and a replica that lost its claim cannot overwrite another's work. Each
 * consumer thread takes a job when the pool has an idle worker, runs it there, writes its
 * progress at most every 200 ms (and learns of a cancellation then), refreshes its claim every
 * third of the claim timeout, and before reading new entries reclaims (XAUTOCLAIM) entries idle
 * longer than the claim timeout: their replica died. A job is run at most NG_JOB_MAX_ATTEMPTS
 * times. Consumer names of replicas gone for an hour, holding nothing, are dropped from the group
 * (every start of a replica makes new names). */
#ifndef NG_SERVER_JOBS_REDIS_H
#define NG_SERVER_JOBS_REDIS_H

#include <stdbool.h>
#include <stddef.h>

#include "api/api.h"
#include "api/jobs.h"
#include "jobs.h"
#include "pool.h"

/* Runs of one job (the first and its reclaims) before it fails saying so. */
#define NG_JOB_MAX_ATTEMPTS 3

typedef struct ng_jobs_redis ng_jobs_redis;

/* A store on cfg->store (a redis:// URL that parses), running jobs on pool with the jobs'
 * request limits api (copied) and cfg->consumers consumer threads. Connects lazily. NULL when
 * out of memory or a thread cannot start. */
ng_jobs_redis *ng_jobs_redis_create(const ng_jobs_config *cfg, const ng_api_config *api,
                                    ng_pool *pool);

/* Stops taking jobs, hands the running ones back to the queue (they stop at their next deadline
 * check), ends the event streams and joins the threads, waiting at most timeout_s seconds for
 * them. True when no thread of the store runs any more. */
bool ng_jobs_redis_stop(ng_jobs_redis *r, double timeout_s);

/* Frees the store after ng_jobs_redis_stop returned true. */
void ng_jobs_redis_destroy(ng_jobs_redis *r);

/* As ng_jobs_submit, for a request already decoded and validated (req is taken over) under the
 * new id: 202; 503 with *retry_after when the store is full of unfinished jobs or unreachable. */
void ng_jobs_redis_submit(ng_jobs_redis *r, const char *id, const char *kind,
                          ng_api_job_request *req, ng_api_response *out, bool *retry_after);

/* As ng_jobs_get, ng_jobs_list, ng_jobs_cancel and ng_jobs_metrics; 503 when the server cannot
 * be reached (metrics then say nashgrid_job_store_up 0). id has been checked to be an id. */
void ng_jobs_redis_get(ng_jobs_redis *r, const char *id, ng_api_response *out);
void ng_jobs_redis_list(ng_jobs_redis *r, long limit, ng_api_response *out);
void ng_jobs_redis_cancel(ng_jobs_redis *r, const char *id, ng_api_response *out);
bool ng_jobs_redis_metrics(ng_jobs_redis *r, char **buf, size_t *len);
bool ng_jobs_redis_ready(ng_jobs_redis *r);

/* Whether job id exists: 1 yes, 0 no, -1 the server cannot be reached. */
int ng_jobs_redis_exists(ng_jobs_redis *r, const char *id);

/* The next event of a stream of job id that has seen version *seen, as ng_jobs_next_event. When
 * nothing changed, w is registered under id and w->suspend called; the store resumes it when a
 * replica publishes a change of the job (the stream then looks again; this replica's own changes
 * resume it before the notification comes back), and every waiter every second all the same
 * (every 0.15 s while the subscription is down), so a lost notification delays a stream by at
 * most that. NULL with *len 1 when the stream must end without a result (out of memory, the job
 * is gone, the store stops). */
char *ng_jobs_redis_next_event(ng_jobs_redis *r, const char *id, unsigned long *seen, bool *final,
                               ng_job_waiter *w, size_t *len);

/* Unregisters w, registered under id; harmless when it is not registered. */
void ng_jobs_redis_unwatch(ng_jobs_redis *r, const char *id, ng_job_waiter *w);

#endif
