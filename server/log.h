/* log.h: one JSON object per line on stderr, written atomically from any thread. */
#ifndef NG_SERVER_LOG_H
#define NG_SERVER_LOG_H

#include <stdbool.h>

#include <jansson.h>

typedef enum { NG_LOG_DEBUG, NG_LOG_INFO, NG_LOG_WARN, NG_LOG_ERROR, NG_LOG_OFF } ng_log_level;

/* Parses "debug", "info", "warn", "error" or "off"; false when name is none of them. */
bool ng_log_level_parse(const char *name, ng_log_level *out);

/* Lines below level are dropped. Not thread-safe: call before starting threads. */
void ng_log_set_level(ng_log_level level);

/* True when a line at level would be written. */
bool ng_log_enabled(ng_log_level level);

/* Writes {"ts", "level", "event", ...fields} as one line with one write(2). fields is stolen
 * (may be NULL). Out of memory drops the line. */
void ng_log_event(ng_log_level level, const char *event, json_t *fields);

/* The per-request line: {"event":"request", id, method, route, status, duration_ms}. */
void ng_log_request(const char *id, const char *method, const char *route, int status,
                    double duration_ms);

#endif
