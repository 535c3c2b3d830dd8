/* wire.c: the POST endpoint table, the shared JSON serialisation and server-made problems. */
#include "wire.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "api/assemble.h"
#include "api/examples.h"
#include "api/matrix.h"
#include "api/problem.h"
#include "api/simulate.h"
#include "api/solve.h"
#include "api/sweeps.h"

/* Every handler is an ordinary reference: a build that lacks one fails to link. */
static const ng_wire_endpoint endpoints[] = {
    {"solve", "/v1/solve", ng_api_solve},
    {"matrix", "/v1/matrix-games/solve", ng_api_matrix_solve},
    {"assemble", "/v1/models/assemble", ng_api_assemble},
    {"simulate", "/v1/simulate", ng_api_simulate},
    {"sweep", "/v1/sweeps", ng_api_sweeps},
};
#define ENDPOINT_COUNT (sizeof endpoints / sizeof endpoints[0])

const ng_wire_endpoint *ng_wire_endpoints(size_t *count) {
  *count = ENDPOINT_COUNT;
  return endpoints;
}

const ng_wire_endpoint *ng_wire_find_command(const char *command) {
  for (size_t i = 0; i < ENDPOINT_COUNT; i++)
    if (strcmp(endpoints[i].command, command) == 0)
      return &endpoints[i];
  return NULL;
}

const ng_wire_endpoint *ng_wire_find_path(const char *path) {
  for (size_t i = 0; i < ENDPOINT_COUNT; i++)
    if (strcmp(endpoints[i].path, path) == 0)
      return &endpoints[i];
  return NULL;
}

/* Every answer has a body: a handler that produced none (its encoding failed) answers a problem
 * with its error status, or 500 when it claimed success. */
static void ensure_body(ng_api_response *out) {
  if (out->body)
    return;
  int status = out->status >= 400 && out->status <= 599 ? out->status : 500;
  ng_wire_problem(status, "the answer could not be encoded", out);
}

void ng_wire_handle(const ng_wire_endpoint *e, const char *body, size_t len,
                    const ng_api_config *cfg, ng_api_response *out) {
  ng_api_handle_body(e->handler, body, len, cfg, out);
  ensure_body(out);
}

void ng_wire_examples(const char *name, ng_api_response *out) {
  if (name)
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

/* The problem type slug and title of the statuses only the server gives, which api/problem.c
 * does not name itself; NULL for the ones it does. */
static const char *server_slug(int status, const char **title) {
  switch (status) {
  case 401:
    *title = "Unauthorized";
    return "unauthorized";
  case 415:
    *title = "Unsupported media type";
    return "unsupported-media-type";
  default:
    *title = NULL;
    return NULL;
  }
}

void ng_wire_problem(int status, const char *detail, ng_api_response *out) {
  ng_problem p;
  ng_problem_init(&p);
  const char *title = NULL;
  const char *slug = server_slug(status, &title);
  ng_problem_add_typed(&p, status, slug, "", "%s", detail);
  if (title)
    snprintf(p.title, sizeof p.title, "%s", title);
  ng_problem_respond(&p, out);
}
