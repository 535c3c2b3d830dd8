/* wire.h: the endpoint table and the one serialisation of API answers, shared by nashgridd and
 * the nashgrid CLI so both print byte-identical bodies. */
#ifndef NG_WIRE_H
#define NG_WIRE_H

#include <stdbool.h>
#include <stddef.h>

#include "api/api.h"

/* A POST endpoint: its CLI command, its HTTP path and its api/ handler (never NULL). */
typedef struct ng_wire_endpoint {
  const char *command; /* "matrix" */
  const char *path;    /* "/v1/matrix-games/solve" */
  ng_api_handler handler;
} ng_wire_endpoint;

/* The POST endpoints, in a fixed order; *count receives their number. */
const ng_wire_endpoint *ng_wire_endpoints(size_t *count);

/* The endpoint whose CLI command is command, or NULL. */
const ng_wire_endpoint *ng_wire_find_command(const char *command);

/* The endpoint whose HTTP path is path, or NULL. */
const ng_wire_endpoint *ng_wire_find_path(const char *path);

/* GET /v1/examples (name NULL) or GET /v1/examples/{name} (404 problem+json for an unknown
 * name). */
void ng_wire_examples(const char *name, ng_api_response *out);

/* Runs endpoint e on a request body (strict parsing, then its handler); out always gets a body. */
void ng_wire_handle(const ng_wire_endpoint *e, const char *body, size_t len,
                    const ng_api_config *cfg, ng_api_response *out);

/* Serialises a response body (compact, keys in insertion order, reals with 17 significant
 * digits so they round-trip). Returns a malloc'ed NUL-terminated string and its length in *len,
 * or NULL when out of memory. A NULL body serialises as "null". */
char *ng_wire_dump(const json_t *body, size_t *len);

/* The Content-Type of a response: application/problem+json or application/json. */
const char *ng_wire_content_type(const ng_api_response *r);

/* Fills out with an RFC 9457 problem built by api/problem.h, so that it has the shape of every
 * api/ problem: {type: "tag:nashgrid,2026:problem/<slug>", title, status, detail, errors:
 * [{pointer: "", message: detail}]}. For answers the server gives without an api/ handler (401,
 * 404, 405, 413, 415, 503, ...); the slug and title follow the status. detail need not be valid
 * UTF-8 (it is repaired). On allocation failure out->body is NULL with the status set. */
void ng_wire_problem(int status, const char *detail, ng_api_response *out);

#endif
