/* wire.c: the endpoint table, the shared JSON serialisation and server-made problems. */
#include "api/wire.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "api/assemble.h"
#include "api/examples.h"
#include "api/import.h"
#include "api/json_write.h"
#include "api/matrix.h"
#include "api/problem.h"
#include "api/simulate.h"
#include "api/solve.h"
#include "api/sweeps.h"

/* Every handler is an ordinary reference: a build that lacks one fails to link. */
static const ng_wire_endpoint endpoints[] = {
    [NG_WIRE_SOLVE] = {"solve", NULL, "POST", "/v1/solve", NULL, ng_api_solve},
    [NG_WIRE_MATRIX] = {"matrix", NULL, "POST", "/v1/matrix-games/solve", NULL,
                        ng_api_matrix_solve},
    [NG_WIRE_ASSEMBLE] = {"assemble", NULL, "POST", "/v1/models/assemble", NULL, ng_api_assemble},
    [NG_WIRE_SIMULATE] = {"simulate", NULL, "POST", "/v1/simulate", NULL, ng_api_simulate},
    [NG_WIRE_SWEEPS] = {"sweeps", "sweep", "POST", "/v1/sweeps", NULL, ng_api_sweeps},
    [NG_WIRE_EXAMPLES] = {"examples", "example", "GET", "/v1/examples", "/v1/examples/{name}",
                          ng_api_examples},
    [NG_WIRE_IMPORT] = {"import", NULL, "POST", "/v1/models/import", NULL, ng_api_models_import},
};
_Static_assert(sizeof endpoints / sizeof endpoints[0] == NG_WIRE_COUNT,
               "one table entry per ng_wire_id");

const ng_wire_endpoint *ng_wire_endpoints(size_t *count) {
  *count = NG_WIRE_COUNT;
  return endpoints;
}

const ng_wire_endpoint *ng_wire_find(const char *name) {
  for (size_t i = 0; name && i < NG_WIRE_COUNT; i++)
    if (strcmp(endpoints[i].name, name) == 0)
      return &endpoints[i];
  return NULL;
}

const ng_wire_endpoint *ng_wire_find_command(const char *command) {
  const ng_wire_endpoint *e = ng_wire_find(command);
  for (size_t i = 0; !e && command && i < NG_WIRE_COUNT; i++)
    if (endpoints[i].alias && strcmp(endpoints[i].alias, command) == 0)
      e = &endpoints[i];
  return e;
}

/* The length of item_path's fixed prefix: up to and including the '/' before its "{". */
static size_t item_prefix_len(const char *item_path) {
  const char *brace = strchr(item_path, '{');
  return brace ? (size_t)(brace - item_path) : strlen(item_path);
}

const ng_wire_endpoint *ng_wire_find_path(const char *path, const char **item) {
  *item = NULL;
  for (size_t i = 0; i < NG_WIRE_COUNT; i++)
    if (strcmp(endpoints[i].path, path) == 0)
      return &endpoints[i];
  for (size_t i = 0; i < NG_WIRE_COUNT; i++) {
    const char *ip = endpoints[i].item_path;
    if (!ip)
      continue;
    size_t plen = item_prefix_len(ip);
    if (strncmp(path, ip, plen) == 0 && path[plen] && !strchr(path + plen, '/')) {
      *item = path + plen;
      return &endpoints[i];
    }
  }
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
  if (!(out->status == 200 && cfg->stream && *cfg->stream))
    ensure_body(out);
}

void ng_wire_examples(const char *name, ng_api_response *out) {
  if (name)
    ng_api_example_get(name, out);
  else
    ng_api_examples_list(out);
  ensure_body(out);
}

void ng_wire_table(ng_api_response *out) {
  json_t *list = json_array();
  for (size_t i = 0; list && i < NG_WIRE_COUNT; i++) {
    const ng_wire_endpoint *e = &endpoints[i];
    json_t *entry = json_pack("{s:s, s:s?, s:s, s:s, s:s?}", "name", e->name, "alias", e->alias,
                              "method", e->method, "path", e->path, "item_path", e->item_path);
    if (!entry || json_array_append_new(list, entry) != 0) {
      json_decref(list);
      list = NULL;
    }
  }
  out->body = list ? json_pack("{s:o}", "endpoints", list) : NULL;
  out->status = out->body ? 200 : 500;
  out->problem = false;
  ensure_body(out);
}

char *ng_wire_dump(const json_t *body, size_t *len) {
  return ng_json_write(body, len);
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
  case 406:
    *title = "Not acceptable";
    return "not-acceptable";
  case 408:
    *title = "Request timeout";
    return "request-timeout";
  case 414:
    *title = "Request target too long";
    return "target-too-long";
  case 415:
    *title = "Unsupported media type";
    return "unsupported-media-type";
  case 431:
    *title = "Request head too large";
    return "head-too-large";
  case 501:
    *title = "Not implemented";
    return "not-implemented";
  case 505:
    *title = "HTTP version not supported";
    return "http-version-not-supported";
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
