/* log.c: JSON log lines on stderr. */
#include "log.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

static ng_log_level current_level = NG_LOG_INFO;
static const char *const level_names[] = {"debug", "info", "warn", "error", "off"};

bool ng_log_level_parse(const char *name, ng_log_level *out) {
  for (int i = 0; i <= NG_LOG_OFF; i++) {
    if (strcmp(name, level_names[i]) == 0) {
      *out = (ng_log_level)i;
      return true;
    }
  }
  return false;
}

void ng_log_set_level(ng_log_level level) {
  current_level = level;
}

bool ng_log_enabled(ng_log_level level) {
  return level >= current_level && level != NG_LOG_OFF;
}

void ng_log_event(ng_log_level level, const char *event, json_t *fields) {
  if (!ng_log_enabled(level)) {
    json_decref(fields);
    return;
  }
  struct timespec now;
  clock_gettime(CLOCK_REALTIME, &now);
  struct tm tm;
  gmtime_r(&now.tv_sec, &tm);
  char ts[40];
  size_t n = strftime(ts, sizeof ts, "%Y-%m-%dT%H:%M:%S", &tm);
  snprintf(ts + n, sizeof ts - n, ".%03ldZ", now.tv_nsec / 1000000L);

  json_t *line = json_object();
  if (line) {
    json_object_set_new(line, "ts", json_string(ts));
    json_object_set_new(line, "level", json_string(level_names[level]));
    json_object_set_new(line, "event", json_string(event));
    if (fields)
      json_object_update(line, fields);
  }
  json_decref(fields);
  char *s = line ? json_dumps(line, JSON_COMPACT | JSON_REAL_PRECISION(6)) : NULL;
  json_decref(line);
  if (!s)
    return;
  size_t len = strlen(s);
  /* One write per line: lines from concurrent threads never interleave (stderr is unbuffered,
   * and a single write of a pipe-sized line is atomic). */
  s[len] = '\n';
  ssize_t w = write(STDERR_FILENO, s, len + 1);
  (void)w;
  free(s);
}

void ng_log_request(const char *id, const char *method, const char *route, int status,
                    double duration_ms) {
  if (!ng_log_enabled(NG_LOG_INFO))
    return;
  ng_log_event(NG_LOG_INFO, "request",
               json_pack("{s:s, s:s, s:s, s:i, s:f}", "id", id, "method", method, "route", route,
                         "status", status, "duration_ms", duration_ms));
}
