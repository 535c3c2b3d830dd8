/* jobview.c: job statuses, progress fractions and the job's JSON, shared by both stores. */
#include "jobview.h"

#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "api/wire.h"

const char *const ng_job_status_names[NG_JOB_STATUS_COUNT] = {"queued", "running", "succeeded",
                                                              "failed", "cancelled"};

/* The share of a job's fraction each phase fills, in phase order: analysis, damage table,
 * payoffs, solve (sweep values and samples are handled apart). */
static const double band_lo[NG_PHASE_COUNT] = {0.0, 0.05, 0.5, 0.9, 0.0, 0.05};
static const double band_hi[NG_PHASE_COUNT] = {0.05, 0.5, 0.9, 1.0, 1.0, 1.0};

bool ng_job_status_parse(const char *name, ng_job_status *out) {
  for (int s = 0; name && s < NG_JOB_STATUS_COUNT; s++)
    if (strcmp(name, ng_job_status_names[s]) == 0) {
      *out = (ng_job_status)s;
      return true;
    }
  return false;
}

bool ng_job_finished(ng_job_status s) {
  return s == NG_JOB_SUCCEEDED || s == NG_JOB_FAILED || s == NG_JOB_CANCELLED;
}

void ng_job_progress_init(ng_job_progress *p) {
  memset(p, 0, sizeof *p);
  p->phase = NG_PHASE_ANALYSIS;
  p->total = 1;
}

bool ng_job_progress_update(ng_job_progress *p, ng_phase phase, size_t done, size_t total,
                            double now_mono) {
  if ((int)phase < 0 || phase >= NG_PHASE_COUNT)
    return false;
  if (total == 0)
    total = 1;
  if (done > total)
    done = total;
  bool new_phase = phase != p->phase;
  if (phase == NG_PHASE_SWEEP) {
    p->sweep_done = done;
    p->sweep_total = total;
  } else {
    if (new_phase || done < p->done)
      p->phase_mono = now_mono;
    p->phase = phase;
    p->done = done;
    p->total = total;
  }
  double inner = band_lo[p->phase] +
                 (band_hi[p->phase] - band_lo[p->phase]) * (double)p->done / (double)p->total;
  if (phase == NG_PHASE_SWEEP)
    inner = 0.0;
  double f = p->sweep_total ? ((double)p->sweep_done + inner) / (double)p->sweep_total : inner;
  if (f > 1.0)
    f = 1.0;
  if (f > p->fraction)
    p->fraction = f;
  return new_phase || phase == NG_PHASE_SWEEP;
}

void ng_job_progress_complete(ng_job_progress *p) {
  p->fraction = 1.0;
  p->sweep_done = p->sweep_total;
}

double ng_job_progress_eta(const ng_job_progress *p, double started_mono, double now_mono) {
  /* The rate of the phase running (its units are alike: states, rows, rounds) is the honest
   * one; a sweep's values are alike too, so there it is the whole job's. The phases after the
   * current one are not counted: they are short next to the damage table and the payoffs. */
  if (p->sweep_total && p->fraction > 0.0 && p->fraction < 1.0)
    return (now_mono - started_mono) * (1.0 - p->fraction) / p->fraction;
  if (p->done > 0 && p->done < p->total)
    return (now_mono - p->phase_mono) * (double)(p->total - p->done) / (double)p->done;
  return NAN;
}

static json_t *timestamp(double unix_s) {
  if (unix_s <= 0.0)
    return json_null();
  time_t t = (time_t)unix_s;
  struct tm tm;
  gmtime_r(&t, &tm);
  char buf[80];
  int ms = (int)((unix_s - (double)t) * 1e3);
  if (ms > 999)
    ms = 999;
  snprintf(buf, sizeof buf, "%04d-%02d-%02dT%02d:%02d:%02d.%03dZ", tm.tm_year + 1900, tm.tm_mon + 1,
           tm.tm_mday, tm.tm_hour, tm.tm_min, tm.tm_sec, ms);
  return json_string(buf);
}

json_t *ng_job_view_json(const ng_job_view *v, bool full) {
  const ng_job_progress *p = v->progress;
  json_t *eta = json_null();
  if (ng_job_finished(v->status))
    eta = json_real(0.0);
  else if (v->status == NG_JOB_RUNNING && isfinite(v->eta_s))
    eta = json_real(v->eta_s > 0.0 ? v->eta_s : 0.0);
  json_t *progress = json_pack("{s:s?, s:I, s:I, s:f, s:o}", "phase",
                               v->status == NG_JOB_QUEUED ? NULL : ng_phase_name(p->phase), "done",
                               (json_int_t)p->done, "total", (json_int_t)p->total, "fraction",
                               p->fraction, "eta_s", eta);
  if (progress && p->sweep_total)
    json_object_set_new(progress, "values",
                        json_pack("{s:I, s:I}", "done", (json_int_t)p->sweep_done, "total",
                                  (json_int_t)p->sweep_total));
  char location[64];
  snprintf(location, sizeof location, "/v1/jobs/%s", v->id);
  json_t *o = json_pack("{s:s, s:s, s:s, s:s, s:o, s:o, s:o, s:o}", "id", v->id, "kind", v->kind,
                        "status", ng_job_status_names[v->status], "href", location, "progress",
                        progress, "created_at", timestamp(v->created_at), "started_at",
                        timestamp(v->started_at), "finished_at", timestamp(v->finished_at));
  if (!o)
    return NULL;
  if (full && v->result && v->status != NG_JOB_CANCELLED)
    json_object_set(o, v->status == NG_JOB_SUCCEEDED ? "result" : "problem", (json_t *)v->result);
  if (full && v->status == NG_JOB_CANCELLED)
    json_object_set_new(o, "problem",
                        json_pack("{s:s, s:s, s:i, s:s}", "type",
                                  "tag:nashgrid,2026:problem/cancelled", "title", "Job cancelled",
                                  "status", 409, "detail",
                                  "the job was cancelled (DELETE) before it finished"));
  return o;
}

bool ng_job_appendf(char **buf, size_t *len, const char *fmt, ...) {
  char line[2048];
  va_list ap;
  va_start(ap, fmt);
  int n = vsnprintf(line, sizeof line, fmt, ap);
  va_end(ap);
  if (n < 0 || (size_t)n >= sizeof line)
    return false;
  char *grown = realloc(*buf, *len + (size_t)n + 1);
  if (!grown)
    return false;
  memcpy(grown + *len, line, (size_t)n + 1);
  *buf = grown;
  *len += (size_t)n;
  return true;
}

char *ng_job_event_text(json_t *o, unsigned long version, bool final, size_t *len) {
  size_t n = 0;
  char *data = o ? ng_wire_dump(o, &n) : NULL;
  json_decref(o);
  char *text = NULL;
  if (data) {
    size_t size = n + 64;
    text = malloc(size);
    if (text)
      *len = (size_t)snprintf(text, size, "id: %lu\nevent: %s\ndata: %s\n\n", version,
                              final ? "result" : "progress", data);
  }
  free(data);
  if (!text)
    *len = 1;
  return text;
}
