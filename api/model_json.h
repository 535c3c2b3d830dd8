/* model_json.h: the request's "network" member to a descriptor model, and models back to JSON. */
#ifndef NG_MODEL_JSON_H
#define NG_MODEL_JSON_H

#include <stdbool.h>

#include <jansson.h>

#include "descriptor.h"
#include "model.h"
#include "problem.h"

/* What came with a decoded network besides the model. */
typedef struct ng_network_info {
  double nominal_cost; /* 0 when not given */
  json_t *diagnostics; /* new reference or NULL (components: imbalances, steady state, ...) */
} ng_network_info;

/* Decodes the network object at pointer ptr ("/network"): exactly one of {"descriptor": {...}},
 * {"components": {...}} (ng_api_decode_components) or {"example": "city"}. On success out holds
 * the model and info its extras (release info->diagnostics with json_decref); on failure adds
 * problems (pointers into the request) and returns false, out empty. */
bool ng_api_decode_network(ng_problem *p, json_t *network, const char *ptr, ng_descriptor *out,
                           ng_network_info *info);

/* Looks a state up by name; returns its index or -1. */
long ng_api_state_index(const ng_descriptor *d, const char *name);

/* {states: [{name, subsystem, infrastructure, cost_weight, attackable}], E: [...], A: [[...]]}. */
json_t *ng_api_encode_descriptor(const ng_descriptor *d);

/* {states, differential, algebraic, spectral_abscissa, stable} of an analysed model. */
json_t *ng_api_encode_model_summary(const ng_model *m);

#endif
