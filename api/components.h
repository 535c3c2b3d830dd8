/* components.h: decoding of a component network (network.components) into a descriptor model. */
#ifndef NG_COMPONENTS_H
#define NG_COMPONENTS_H

#include <stdbool.h>

#include <jansson.h>

#include "api/problem.h"
#include "model/descriptor.h"

/* Decodes the components object at pointer ptr (for example "/network/components"), assembles it
 * (core/network: linearisation, steady state when junction heads are missing) into out. On success
 * *diagnostics (when not NULL) is a new JSON object (imbalances, steady-state iterations, ...) and
 * *nominal_cost is the given nominal_cost or 0 when absent. On failure adds problems with pointers
 * into the components object, returns false and leaves out empty. */
bool ng_api_decode_components(ng_problem *p, json_t *components, const char *ptr,
                              ng_descriptor *out, json_t **diagnostics, double *nominal_cost);

#endif
