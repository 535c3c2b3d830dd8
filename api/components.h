/* components.h: decoding of a component network (network.components) into a descriptor model. */
#ifndef NG_COMPONENTS_H
#define NG_COMPONENTS_H

#include <stdbool.h>

#include <jansson.h>

#include "api/problem.h"
#include "model/descriptor.h"
#include "model/network.h"

/* Decodes the components object at pointer ptr (for example "/network/components"), assembles it
 * (core/network: linearisation, steady state when junction heads are missing) into out. On success
 * *diagnostics (when not NULL) is a new JSON object (imbalances, steady-state iterations, ...) and
 * *nominal_cost is the given nominal_cost or 0 when absent. On failure adds problems with pointers
 * into the components object, returns false and leaves out empty. */
bool ng_api_decode_components(ng_problem *p, json_t *components, const char *ptr,
                              ng_descriptor *out, json_t **diagnostics, double *nominal_cost);

/* The most states the network can assemble to (2 per generator, 1 per bus and node): the bound
 * checked against NG_API_MAX_STATES before assembly. */
size_t ng_api_network_states(const ng_network *net);

/* Assembles an already decoded network (core/model/assemble.c) into out, refusing one over
 * NG_API_MAX_STATES at ptr; core errors are added under ptr (the network's components in the
 * request). *diagnostics as for ng_api_decode_components. False on error, out empty. */
bool ng_api_assemble_components(ng_problem *p, const ng_network *net, const char *ptr,
                                ng_descriptor *out, json_t **diagnostics);

/* The component network as the decoder reads it ({power, gas, water, nominal_cost}, the lists and
 * members of ng_api_decode_components), so that decoding the answer gives net back. Empty gas and
 * water parts are left out; the power part is always there. New reference, NULL when out of
 * memory. */
json_t *ng_api_encode_components(const ng_network *net);

#endif
