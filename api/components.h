/* components.h: decoding of a component network (network.components) into core/network structs
 * and a descriptor model, and its encoding back into JSON. */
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

/* Decodes the components object at pointer ptr into *net (overwritten; its arrays are new, free
 * them with ng_api_network_free), checking JSON types, lengths and required members only (ranges
 * and references are ng_network_validate's). On failure adds problems, returns false and leaves
 * *net empty. */
bool ng_api_decode_network_components(ng_problem *p, json_t *components, const char *ptr,
                                      ng_network *net);

/* Frees the arrays ng_api_decode_network_components allocated and zeroes *net. */
void ng_api_network_free(ng_network *net);

/* The components object of net, a new reference: the exact inverse of
 * ng_api_decode_network_components (decoding it gives back every list and member of net; numbers
 * are written as reals, which jansson prints to 17 significant digits, so the text round trip is
 * exact too). Optional members are written when the struct holds them (head, capacity, gas and
 * water of a generator, a compressor's power_per_flow, a pump's bus), optional lists when they
 * are not empty, gas and water when they hold any component, nominal_cost when it is not 0.
 * NULL when out of memory, a number is not finite or an id is not UTF-8. */
json_t *ng_api_encode_components(const ng_network *net);

#endif
