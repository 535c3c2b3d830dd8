/* assemble.h: POST /v1/models/assemble, a network to its descriptor model. */
#ifndef NG_API_ASSEMBLE_H
#define NG_API_ASSEMBLE_H

#include <jansson.h>

#include "api/api.h"

/* Most numbers of E and A written dense (2 n^2): models of up to 1024 states. Larger ones are
 * answered with "matrices": "triplets" only. */
#define NG_ASSEMBLE_MAX_DENSE_VALUES 2097152

/* POST /v1/models/assemble: {states, E, A, subsystems, model, diagnostics, [nominal_cost]}; model
 * is the index-1 analysis (spectral abscissa, stability). Errors are problems with pointers into
 * the request: 422 limit-exceeded at /matrices for a dense answer over
 * NG_ASSEMBLE_MAX_DENSE_VALUES numbers. */
void ng_api_assemble(json_t *request, const ng_api_config *cfg, ng_api_response *out);

#endif
