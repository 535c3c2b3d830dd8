/* assemble.c: POST /v1/models/assemble, a network to its descriptor model with diagnostics. */
#include "api/assemble.h"

#include <string.h>

#include "api/model_json.h"
#include "api/problem.h"
#include "model/model.h"

/* {name, infrastructure} of each subsystem, a new reference or NULL. */
static json_t *encode_subsystems(const ng_descriptor *d) {
  json_t *list = json_array();
  for (size_t s = 0; list && s < d->n_subsystems; s++) {
    json_t *e = json_pack("{s:s, s:s}", "name", d->subsystems[s].name, "infrastructure",
                          ng_infra_name(d->subsystems[s].infra));
    if (!e || json_array_append_new(list, e) != 0) {
      json_decref(list);
      return NULL;
    }
  }
  return list;
}

/* Answers {states, E, A, subsystems, model, diagnostics}; model is the index-1 analysis
 * (spectral abscissa, stability); "matrices": "triplets" answers E and A as sparse triplets.
 * Errors are problems with pointers into the request. */
void ng_api_assemble(json_t *request, const ng_api_config *cfg, ng_api_response *out) {
  static const char *const allowed[] = {"network", "matrices", NULL};
  static const char *const formats[] = {"dense", "triplets", NULL};
  int format = 0;
  ng_problem p;
  ng_problem_init(&p);
  ng_descriptor d;
  memset(&d, 0, sizeof d);
  ng_network_info info;
  memset(&info, 0, sizeof info);
  /* No time limit of its own: the server's cap on any request, from its arrival, bounds the
   * import, the assembly and the analysis. */
  info.deadline_s = ng_api_deadline(cfg, cfg->max_time_limit_s);
  ng_model m;
  memset(&m, 0, sizeof m);
  json_t *network = NULL;
  if (!ng_dec_object(&p, request, "", allowed))
    goto fail;
  network = json_object_get(request, "network");
  if (!network) {
    ng_problem_add(&p, 400, "/network", "missing required member \"network\"");
    goto fail;
  }
  if (!ng_api_decode_network(&p, network, "/network", &d, &info))
    goto fail;
  if (!ng_dec_enum(&p, request, "", "matrices", false, formats, 0, &format))
    goto fail;
  /* E and A dense are 2 n^2 numbers (at 8192 states about 2.7 GB of text): bounded before the
   * analysis, pointing at the sparse form. */
  if (format == 0 && d.n > 0 && d.n > NG_ASSEMBLE_MAX_DENSE_VALUES / 2 / d.n) {
    ng_problem_add_typed(&p, 422, "limit-exceeded", "/matrices",
                         "E and A of %zu states dense would be %zu numbers, more than the %d an "
                         "answer may hold: ask for \"matrices\": \"triplets\" (the nonzeros only)",
                         d.n, 2 * d.n * d.n, NG_ASSEMBLE_MAX_DENSE_VALUES);
    goto fail;
  }
  if (!ng_api_analyse_network(&p, &d, &info, &m))
    goto fail;
  json_t *body = ng_api_encode_descriptor_as(&d, format == 1);
  json_t *subs = encode_subsystems(&d);
  json_t *summary = ng_api_encode_model_summary(&m);
  if (!body || !subs || !summary) {
    json_decref(body);
    json_decref(subs);
    json_decref(summary);
    ng_problem_add(&p, 500, "", "out of memory encoding the model");
    goto fail;
  }
  /* json_object_set_new steals its value even when it fails */
  if (json_object_set_new(body, "subsystems", subs) != 0 ||
      json_object_set_new(body, "model", summary) != 0 ||
      (info.diagnostics &&
       json_object_set_new(body, "diagnostics", json_incref(info.diagnostics)) != 0)) {
    json_decref(body);
    ng_problem_add(&p, 500, "", "out of memory encoding the model");
    goto fail;
  }
  if (info.nominal_cost > 0)
    json_object_set_new(body, "nominal_cost", json_real(info.nominal_cost));
  out->status = 200;
  out->problem = false;
  out->body = body;
  ng_model_free(&m);
  ng_descriptor_free(&d);
  json_decref(info.diagnostics);
  return;
fail:
  ng_model_free(&m);
  ng_descriptor_free(&d);
  json_decref(info.diagnostics);
  ng_problem_respond(&p, out);
}
