/* batch.c: decoding, running and answering one NDJSON line of a batch. */
#include "api/batch.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "api/jobs.h"
#include "api/problem.h"

#define ID_MAX 128

bool ng_api_batch_next(const char *buf, size_t len, size_t *pos, size_t *line_no, const char **line,
                       size_t *line_len) {
  while (*pos < len) {
    const char *start = buf + *pos;
    const char *nl = memchr(start, '\n', len - *pos);
    size_t n = nl ? (size_t)(nl - start) : len - *pos;
    *pos += nl ? n + 1 : n;
    (*line_no)++;
    size_t trimmed = n;
    if (trimmed && start[trimmed - 1] == '\r')
      trimmed--;
    bool blank = true;
    for (size_t i = 0; i < trimmed && blank; i++)
      blank = start[i] == ' ' || start[i] == '\t';
    if (blank)
      continue;
    *line = start;
    *line_len = trimmed;
    return true;
  }
  return false;
}

void ng_api_batch_item_free(ng_api_batch_item *item) {
  json_decref(item->doc);
  memset(item, 0, sizeof *item);
}

bool ng_api_batch_decode(const char *line, size_t len, ng_api_batch_item *item,
                         ng_api_response *out) {
  static const char *const allowed[] = {"id", "endpoint", "kind", "request", NULL};
  memset(item, 0, sizeof *item);
  memset(out, 0, sizeof *out);
  ng_problem p;
  ng_problem_init(&p);
  json_error_t jerr;
  item->doc = json_loadb(line, len, JSON_REJECT_DUPLICATES, &jerr);
  if (!item->doc) {
    ng_problem_add(&p, 400, "", "malformed JSON at column %d: %s", jerr.column, jerr.text);
    goto fail;
  }
  if (!ng_dec_object(&p, item->doc, "", allowed))
    goto fail;
  json_t *id = json_object_get(item->doc, "id");
  if (!id)
    ng_problem_add(&p, 400, "/id", "missing required member \"id\" (a string or an integer)");
  else if (json_is_integer(id) ||
           (json_is_string(id) && json_string_length(id) >= 1 && json_string_length(id) <= ID_MAX))
    item->id = id;
  else
    ng_problem_add(&p, 400, "/id", "expected a string of 1 to %d bytes or an integer, got %s",
                   ID_MAX, ng_json_type_name(id));
  json_t *endpoint = json_object_get(item->doc, "endpoint"),
         *kind = json_object_get(item->doc, "kind");
  const char *name = NULL;
  if (endpoint && kind)
    ng_problem_add(&p, 400, "/kind", "give \"endpoint\" or \"kind\", not both");
  else if (!endpoint && !kind)
    ng_problem_add(&p, 400, "/endpoint",
                   "missing required member \"endpoint\" (solve, matrix, assemble, simulate, "
                   "sweeps, import) or \"kind\"");
  else if (!json_is_string(endpoint ? endpoint : kind))
    ng_problem_add(&p, 400, endpoint ? "/endpoint" : "/kind", "expected a string, got %s",
                   ng_json_type_name(endpoint ? endpoint : kind));
  else
    name = json_string_value(endpoint ? endpoint : kind);
  if (name) {
    const ng_wire_endpoint *e = endpoint ? ng_wire_find(name) : ng_api_job_endpoint(name);
    char q[80];
    if (!e || strcmp(e->method, "POST") != 0)
      ng_problem_add(&p, 422, endpoint ? "/endpoint" : "/kind", "unknown %s \"%s\"; expected %s",
                     endpoint ? "endpoint" : "kind", ng_quote_name(q, sizeof q, name),
                     endpoint ? "solve, matrix, assemble, simulate, sweeps or import"
                              : "solve, sweep, simulate or import");
    else
      item->endpoint = e;
  }
  item->request = json_object_get(item->doc, "request");
  if (!item->request)
    ng_problem_add(&p, 400, "/request", "missing required member \"request\"");
  else if (!json_is_object(item->request) && !json_is_array(item->request))
    ng_problem_add(&p, 400, "/request", "expected an object, got %s",
                   ng_json_type_name(item->request));
  if (ng_problem_failed(&p))
    goto fail;
  return true;
fail:
  item->endpoint = NULL;
  ng_problem_respond(&p, out);
  return false;
}

char *ng_api_batch_run(const char *line, size_t len, size_t line_no, const ng_api_config *cfg,
                       int *status, size_t *out_len) {
  ng_api_batch_item item;
  ng_api_response resp;
  bool from_request = false;
  if (ng_api_batch_decode(line, len, &item, &resp)) {
    item.endpoint->handler(item.request, cfg, &resp);
    from_request = true;
  }
  *status = resp.status ? resp.status : 500;
  bool ok = *status >= 200 && *status < 300;
  if (!ok && from_request && resp.body)
    ng_api_prefix_pointers(resp.body, "/request");
  char *text = ng_api_batch_line(item.id, line_no, *status, resp.body, out_len);
  ng_api_batch_item_free(&item);
  ng_api_response_clear(&resp);
  return text;
}

char *ng_api_batch_line(const json_t *id, size_t line_no, int status, json_t *body,
                        size_t *out_len) {
  bool ok = status >= 200 && status < 300;
  json_t *o = json_pack("{s:O?, s:I, s:i}", "id", (json_t *)id, "line", (json_int_t)line_no,
                        "status", status);
  if (o && body)
    json_object_set(o, ok ? "result" : "problem", body);
  size_t n = 0;
  char *text = o ? ng_wire_dump(o, &n) : NULL;
  json_decref(o);
  if (!text)
    return NULL;
  char *grown = realloc(text, n + 2);
  if (!grown) {
    free(text);
    return NULL;
  }
  grown[n] = '\n';
  grown[n + 1] = '\0';
  *out_len = n + 1;
  return grown;
}
