/* api.h: what every JSON endpoint of nashgrid shares (limits, the response, the handler type and
 * strict body parsing), for the daemon (server/) and the CLI (cli/). Each endpoint has its own
 * header: api/solve.h, api/sweeps.h, api/matrix.h, api/assemble.h, api/simulate.h,
 * api/examples.h; api/wire.h is the table of them all. */
#ifndef NG_API_H
#define NG_API_H

#include <stdbool.h>
#include <stddef.h>

#include <jansson.h>

/* Limits and defaults applied to every request; fill with ng_api_config_init() and override. */
typedef struct ng_api_config {
  size_t matrix_limit_bytes;   /* largest payoff matrix the matrix LP may build */
  double default_time_limit_s; /* solver.time_limit_s when a request gives none */
  double max_time_limit_s;     /* cap on solver.time_limit_s (the server's deadline) */
  size_t max_sweep_values;     /* most values one /v1/sweeps request may list */
  double arrival_s; /* when the request arrived (base/clock.h); its time limit counts from here, so
                       that reading and decoding it count too. 0: from the handler's call */
  /* Analysed networks and damage tables shared between requests (api/cache.h,
   * api/network_cache.h), borrowed; NULL: every request computes its own. */
  struct ng_cache *cache;
  /* Where an endpoint whose answer can be large may put it as a stream (api/stream.h) instead of
   * a body: it then answers 200 with out->body NULL and *stream set (owned by the caller).
   * NULL: the caller takes bodies only. */
  struct ng_api_stream **stream;
} ng_api_config;

/* The absolute deadline (base/clock.h) of a request with a time limit of limit_s seconds: from
 * cfg->arrival_s, or from now when that is 0. */
double ng_api_deadline(const ng_api_config *cfg, double limit_s);

/* Defaults: 256 MiB matrices, 10 s default and 60 s maximum time limit, 64 sweep values, no
 * cache, arrival 0, no streams. */
void ng_api_config_init(ng_api_config *cfg);

/* The answer to one request: an HTTP status and a JSON body. When problem is true the body is an
 * RFC 9457 application/problem+json object {type, title, status, detail, errors: [{pointer,
 * message}]}. body is a new reference owned by the caller (json_decref). */
typedef struct ng_api_response {
  int status;
  bool problem;
  json_t *body;
} ng_api_response;

/* An endpoint: takes the parsed request (borrowed) and fills out. Never fails silently: every
 * outcome, including internal errors (500), is a response. */
typedef void (*ng_api_handler)(json_t *request, const ng_api_config *cfg, ng_api_response *out);

/* Parses body (len bytes, not necessarily NUL-terminated) strictly (duplicate keys rejected, one
 * JSON object or array, nothing after it) and calls handler; malformed JSON answers 400 with the
 * line and column in the detail, and a repeated key also with the pointer of that member. */
void ng_api_handle_body(ng_api_handler handler, const char *body, size_t len,
                        const ng_api_config *cfg, ng_api_response *out);

/* Frees what the calling thread's requests left in the thread-local state of the solver libraries
 * (GLPK's environment), through core/ (ng_lp_thread_release). Safe when the thread never solved.
 * Call as a worker thread ends. */
void ng_api_thread_release(void);

/* Frees out->body and empties out. */
void ng_api_response_clear(ng_api_response *out);

#endif
