/* batch.h: one line of a batch (POST /v1/batch, `nashgrid batch`): an NDJSON request
 * {id, endpoint | kind, request} run through the endpoint table, answered by one NDJSON line
 * {id, line, status, result | problem}. */
#ifndef NG_API_BATCH_H
#define NG_API_BATCH_H

#include <stdbool.h>
#include <stddef.h>

#include "api/api.h"
#include "api/wire.h"

/* The next non-blank line of buf (len bytes) from *pos: *line and *line_len (without its "\n" or
 * "\r\n"), *line_no its 1-based number; *pos moves past it. False at the end. */
bool ng_api_batch_next(const char *buf, size_t len, size_t *pos, size_t *line_no, const char **line,
                       size_t *line_len);

/* A decoded batch line. */
typedef struct ng_api_batch_item {
  json_t *doc;                      /* the parsed line (owned), NULL when it did not parse */
  json_t *id;                       /* borrowed from doc: a string or an integer; NULL if bad */
  const ng_wire_endpoint *endpoint; /* the POST endpoint it names; NULL if bad */
  json_t *request;                  /* borrowed from doc */
} ng_api_batch_item;

/* Decodes one line: {"id": string (1..128 bytes) | integer, "endpoint": a POST endpoint name
 * ("solve", "matrix", "assemble", "simulate", "sweeps", "import") or "kind" (a job kind: "solve",
 * "sweep", "simulate", "import"), "request": object}. False with the problem in out (400 malformed
 * JSON or a missing or mistyped member, 422 an unknown endpoint; pointers into the line); the
 * item then still holds the id when one could be read. Free with ng_api_batch_item_free. */
bool ng_api_batch_decode(const char *line, size_t len, ng_api_batch_item *item,
                         ng_api_response *out);
void ng_api_batch_item_free(ng_api_batch_item *item);

/* Runs one line (decode, then its endpoint's handler with cfg) and returns its answer line,
 * malloc'ed, NUL-terminated, ending with "\n", length in *out_len: {"id", "line", "status",
 * "result"} or {"id", "line", "status", "problem"} (id null when the line has none). *status
 * receives the HTTP status. NULL when out of memory. */
char *ng_api_batch_run(const char *line, size_t len, size_t line_no, const ng_api_config *cfg,
                       int *status, size_t *out_len);

/* The answer line of a batch line: {"id", "line", "status", "result"} when status is 2xx, else
 * {"id", "line", "status", "problem"}, with body (borrowed; none when NULL) as the result or the
 * problem and id (borrowed; null when NULL) as given, numbers in their shortest round-trip form
 * (ng_wire_dump). Malloc'ed, NUL-terminated, ending with "\n", length in *out_len; NULL when out
 * of memory. */
char *ng_api_batch_line(const json_t *id, size_t line_no, int status, json_t *body,
                        size_t *out_len);

#endif
