/* wire.c: the POST endpoint table, the shared JSON serialisation and server-made problems. */
#include "wire.h"

#include <stdlib.h>
#include <string.h>

/* The handlers are referenced weakly: a build whose ng_api does not yet hold an endpoint still
 * links (ng_api is linked as a whole archive so present handlers are always found) and answers
 * that endpoint with 501 instead of failing to build. */
#pragma weak ng_api_solve
#pragma weak ng_api_matrix_solve
#pragma weak ng_api_assemble
#pragma weak ng_api_simulate
#pragma weak ng_api_sweeps
#pragma weak ng_api_examples_list
#pragma weak ng_api_example_get

static ng_wire_endpoint endpoints[5];
static size_t endpoint_count;

/* Fills the table on first use: the addresses of weak symbols are not constant expressions. */
static void endpoints_fill(void) {
  if (endpoint_count)
    return;
  endpoints[0] = (ng_wire_endpoint){"solve", "/v1/solve", ng_api_solve};
  endpoints[1] = (ng_wire_endpoint){"matrix", "/v1/matrix-games/solve", ng_api_matrix_solve};
  endpoints[2] = (ng_wire_endpoint){"assemble", "/v1/models/assemble", ng_api_assemble};
  endpoints[3] = (ng_wire_endpoint){"simulate", "/v1/simulate", ng_api_simulate};
  endpoints[4] = (ng_wire_endpoint){"sweep", "/v1/sweeps", ng_api_sweeps};
  endpoint_count = 5;
}

const ng_wire_endpoint *ng_wire_endpoints(size_t *count) {
  endpoints_fill();
  *count = endpoint_count;
  return endpoints;
}

const ng_wire_endpoint *ng_wire_find_command(const char *command) {
  endpoints_fill();
  for (size_t i = 0; i < endpoint_count; i++)
    if (strcmp(endpoints[i].command, command) == 0)
      return &endpoints[i];
  return NULL;
}

const ng_wire_endpoint *ng_wire_find_path(const char *path) {
  endpoints_fill();
  for (size_t i = 0; i < endpoint_count; i++)
    if (strcmp(endpoints[i].path, path) == 0)
      return &endpoints[i];
  return NULL;
}

/* The handler of an endpoint this build lacks: the body is still parsed first, so malformed JSON
 * answers 400 everywhere. */
static void not_implemented(json_t *request, const ng_api_config *cfg, ng_api_response *out) {
  ng_wire_problem(501, "Not Implemented", "this build of nashgrid does not implement this endpoint",
                  out);
}

/* Every answer has a body: a handler that produced none (its encoding failed) answers a problem
 * with its error status, or 500 when it claimed success. */
static void ensure_body(ng_api_response *out) {
  if (out->body)
    return;
  int status = out->status >= 400 && out->status <= 599 ? out->status : 500;
  ng_wire_problem(status, status == 500 ? "Internal Server Error" : "Error",
                  "the answer could not be encoded", out);
}

void ng_wire_handle(const ng_wire_endpoint *e, const char *body, size_t len,
                    const ng_api_config *cfg, ng_api_response *out) {
  ng_api_handle_body(e->handler ? e->handler : not_implemented, body, len, cfg, out);
  ensure_body(out);
}

void ng_wire_examples(const char *name, ng_api_response *out) {
  if (!ng_api_examples_list || !ng_api_example_get)
    ng_wire_problem(501, "Not Implemented", "this build of nashgrid does not hold the examples",
                    out);
  else if (name)
    ng_api_example_get(name, out);
  else
    ng_api_examples_list(out);
  ensure_body(out);
}

char *ng_wire_dump(const json_t *body, size_t *len) {
  char *s = body ? json_dumps(body, JSON_COMPACT | JSON_PRESERVE_ORDER | JSON_REAL_PRECISION(17) |
                                        JSON_ENCODE_ANY)
                 : strdup("null");
  if (s && len)
    *len = strlen(s);
  return s;
}

const char *ng_wire_content_type(const ng_api_response *r) {
  return r->problem ? "application/problem+json" : "application/json";
}

void ng_wire_problem(int status, const char *title, const char *detail, ng_api_response *out) {
  out->status = status;
  out->problem = true;
  out->body = json_pack("{s:s, s:s, s:i, s:s, s:[]}", "type", "about:blank", "title", title,
                        "status", status, "detail", detail, "errors");
  if (!out->body) /* detail was not valid UTF-8 (or memory ran out): answer without it */
    out->body = json_pack("{s:s, s:s, s:i, s:s, s:[]}", "type", "about:blank", "title", title,
                          "status", status, "detail", title, "errors");
}
