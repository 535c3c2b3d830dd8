/* jobview.h: what both job stores (server/jobs.c in memory, server/jobs_redis.c in Redis) share:
 * the statuses, the progress of a running job as core reports it turned into a monotone fraction,
 * and the job as the API shows it. */
#ifndef NG_SERVER_JOBVIEW_H
#define NG_SERVER_JOBVIEW_H

#include <stdbool.h>
#include <stddef.h>

#include <jansson.h>

#include "base/progress.h"

typedef enum {
  NG_JOB_QUEUED,
  NG_JOB_RUNNING,
  NG_JOB_SUCCEEDED,
  NG_JOB_FAILED,
  NG_JOB_CANCELLED,
  NG_JOB_STATUS_COUNT
} ng_job_status;

/* "queued", "running", "succeeded", "failed", "cancelled". */
extern const char *const ng_job_status_names[NG_JOB_STATUS_COUNT];

/* The status named name; false for any other text. */
bool ng_job_status_parse(const char *name, ng_job_status *out);

/* True for succeeded, failed and cancelled. */
bool ng_job_finished(ng_job_status s);

/* How far a job has come. */
typedef struct ng_job_progress {
  ng_phase phase;
  size_t done, total;             /* of the current phase; total >= 1 */
  size_t sweep_done, sweep_total; /* a sweep's values; 0 of 0 for other kinds */
  double fraction;                /* monotone in [0, 1] */
  double phase_mono;              /* ng_clock_s when the current phase began */
} ng_job_progress;

/* Nothing done: phase analysis, 0 of 1. */
void ng_job_progress_init(ng_job_progress *p);

/* Takes one report of core (base/progress.h) at now_mono: the phase's units and the fraction
 * (the phases fill fixed shares of it; a sweep's values divide it), which never falls. True when
 * the report is worth telling at once (a new phase or a sweep value); others may be throttled. */
bool ng_job_progress_update(ng_job_progress *p, ng_phase phase, size_t done, size_t total,
                            double now_mono);

/* The progress of a finished successful job: fraction 1, every sweep value done. */
void ng_job_progress_complete(ng_job_progress *p);

/* Seconds left, estimated at now_mono for a job running since started_mono: from the rate of the
 * whole job for a sweep, else from the rate of the current phase; NAN when unknown. */
double ng_job_progress_eta(const ng_job_progress *p, double started_mono, double now_mono);

/* A job as shown. */
typedef struct ng_job_view {
  const char *id, *kind;
  ng_job_status status;
  const ng_job_progress *progress;
  double eta_s;                               /* NAN: null; ignored (0) once finished */
  double created_at, started_at, finished_at; /* Unix seconds; <= 0: null */
  const json_t *result;                       /* succeeded: answer; failed: problem; or NULL */
} ng_job_view;

/* {id, kind, status, href, progress, created_at, started_at, finished_at} and, when full, the
 * result (succeeded), the problem (failed) or the cancellation problem (cancelled). A new
 * reference, NULL when out of memory. */
json_t *ng_job_view_json(const ng_job_view *v, bool full);

/* The Server-Sent Event of a job's view o (taken over; NULL gives NULL): "id: <version>", "event:
 * result" when final else "event: progress", and o as data, ending with a blank line. Malloc'ed,
 * length in *len; NULL when out of memory (*len then 1, as ng_jobs_next_event says). */
char *ng_job_event_text(json_t *o, unsigned long version, bool final, size_t *len);

/* Appends printf text (one line of metrics, at most 2047 bytes) to the malloc'ed *buf of *len
 * bytes, reallocating it. False when the text is longer or out of memory (*buf stays valid). */
#if defined(__GNUC__)
__attribute__((format(printf, 3, 4)))
#endif
bool ng_job_appendf(char **buf, size_t *len, const char *fmt, ...);

#endif
