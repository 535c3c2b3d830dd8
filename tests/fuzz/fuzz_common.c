/* fuzz_common.c: endpoint dispatch, fuzzing limits and response checks for the fuzz harnesses. */
#include "fuzz_common.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <jansson.h>

#include "api/examples.h"
#include "api/matrix.h"
#include "api/wire.h"

void ng_fuzz_config_init(ng_api_config *cfg) {
  ng_api_config_init(cfg);
  cfg->matrix_limit_bytes = (size_t)1 << 20;
  cfg->default_time_limit_s = 0.05;
  cfg->max_time_limit_s = 0.05;
  cfg->max_sweep_values = 4;
}

/* The harnesses' own endpoint beside those of the table (api/wire.h): .nfg text for the matrix
 * endpoint. */
#define NFG "nfg"

/* POST /v1/matrix-games/solve with {"nfg": text}: the .nfg reader on raw text. Text that is not
 * UTF-8 cannot be a JSON string and is not run (false); false also when memory runs out. */
static bool call_nfg(const uint8_t *data, size_t size, const ng_api_config *cfg,
                     ng_api_response *out) {
  json_t *text = json_stringn((const char *)data, size);
  if (!text)
    return false;
  json_t *request = json_pack("{s:o}", "nfg", text);
  if (!request)
    return false;
  ng_api_matrix_solve(request, cfg, out);
  json_decref(request);
  return true;
}

bool ng_fuzz_endpoint_known(const char *endpoint) {
  return ng_wire_find(endpoint) || (endpoint && strcmp(endpoint, NFG) == 0);
}

bool ng_fuzz_call(const char *endpoint, const uint8_t *data, size_t size, const ng_api_config *cfg,
                  ng_api_response *out) {
  out->status = 0;
  out->problem = false;
  out->body = NULL;
  if (endpoint && strcmp(endpoint, NFG) == 0)
    return call_nfg(data, size, cfg, out);
  const ng_wire_endpoint *e = ng_wire_find(endpoint);
  if (!e)
    return false;
  if (strcmp(e->method, "POST") == 0) {
    ng_api_handle_body(e->handler, (const char *)data, size, cfg, out);
    return true;
  }
  if (size == 0) {
    ng_api_examples_list(out);
    return true;
  }
  /* the daemon hands the handler a NUL-terminated path segment */
  const uint8_t *nul = memchr(data, 0, size);
  size_t len = nul ? (size_t)(nul - data) : size;
  char *name = malloc(len + 1);
  if (!name)
    return false;
  memcpy(name, data, len);
  name[len] = '\0';
  ng_api_example_get(name, out);
  free(name);
  return true;
}

static bool fail(char *why, size_t n, const char *msg, int status) {
  snprintf(why, n, "%s (status %d)", msg, status);
  return false;
}

bool ng_fuzz_check(const ng_api_response *resp, char *why, size_t n) {
  int status = resp->status;
  if (status < 200 || status > 599)
    return fail(why, n, "status outside 200-599", status);
  if (!json_is_object(resp->body))
    return fail(why, n, "body is not a JSON object", status);
  char *text = json_dumps(resp->body, JSON_COMPACT);
  if (!text)
    return fail(why, n, "body does not serialise (a non-finite number or bad UTF-8?)", status);
  free(text);
  if (resp->problem != (status >= 400))
    return fail(why, n,
                resp->problem ? "problem body with a success status"
                              : "error status without a problem body",
                status);
  if (!resp->problem)
    return true;
  json_t *body = resp->body;
  if (!json_is_string(json_object_get(body, "type")))
    return fail(why, n, "problem body without a string \"type\"", status);
  if (!json_is_string(json_object_get(body, "title")))
    return fail(why, n, "problem body without a string \"title\"", status);
  json_t *st = json_object_get(body, "status");
  if (!json_is_integer(st) || json_integer_value(st) != status)
    return fail(why, n, "problem body whose \"status\" is not the response status", status);
  return true;
}
