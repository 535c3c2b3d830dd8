/* api.c: configuration defaults, strict body parsing and response ownership for all endpoints. */
#include "api.h"

#include "problem.h"

void ng_api_config_init(ng_api_config *cfg) {
  cfg->matrix_limit_bytes = (size_t)256 << 20;
  cfg->default_time_limit_s = 10.0;
  cfg->max_time_limit_s = 60.0;
  cfg->max_sweep_values = 64;
}

void ng_api_handle_body(ng_api_handler handler, const char *body, size_t len,
                        const ng_api_config *cfg, ng_api_response *out) {
  out->status = 0;
  out->problem = false;
  out->body = NULL;
  json_error_t jerr;
  json_t *request = json_loadb(body ? body : "", len, JSON_REJECT_DUPLICATES, &jerr);
  if (!request) {
    ng_problem p;
    ng_problem_init(&p);
    ng_problem_add(&p, 400, "", "malformed JSON at line %d, column %d: %s", jerr.line, jerr.column,
                   jerr.text);
    ng_problem_respond(&p, out);
    return;
  }
  handler(request, cfg, out);
  json_decref(request);
}

void ng_api_response_clear(ng_api_response *out) {
  json_decref(out->body);
  out->body = NULL;
  out->status = 0;
  out->problem = false;
}
