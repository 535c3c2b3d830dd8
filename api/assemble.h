/* assemble.h: POST /v1/models/assemble, a network to its descriptor model. */
#ifndef NG_API_ASSEMBLE_H
#define NG_API_ASSEMBLE_H

#include <jansson.h>

#include "api/api.h"

/* POST /v1/models/assemble: {states, E, A, subsystems, model, diagnostics, [nominal_cost]}; model
 * is the index-1 analysis (spectral abscissa, stability). Errors are problems with pointers into
 * the request. */
void ng_api_assemble(json_t *request, const ng_api_config *cfg, ng_api_response *out);

#endif
